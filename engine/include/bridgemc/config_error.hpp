// The one error type of configuration input: it names the field (a JSON path such as
// "vehicle.axles[2].k_tyre") and the reason, and prints as "field: reason".
#pragma once

#include <stdexcept>
#include <string>

namespace bridgemc {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& field, const std::string& reason)
      : std::runtime_error(field.empty() ? reason : field + ": " + reason),
        field_(field),
        reason_(reason) {}
  // A message that is already "field: reason", as IsValid() writes them.
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}

  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

// Throws ConfigError with the IsValid() message of `config`, prefixed by `prefix` if given.
template <typename Config>
void RequireValid(const Config& config, const std::string& prefix = "") {
  std::string error;
  if (!config.IsValid(&error)) throw ConfigError(prefix + error);
}

// The same for a part whose IsValid() names its fields from `root` ("deck", "vehicle"), read at
// `path`: the fields re-rooted there (a deck at "grid.decks[2]" names "grid.decks[2].width").
template <typename Config>
void RequireValidAt(const Config& config, const std::string& root, const std::string& path) {
  std::string error;
  if (config.IsValid(&error)) return;
  if (path != root && error.rfind(root + ".", 0) == 0) error = path + error.substr(root.size());
  throw ConfigError(error);
}

}  // namespace bridgemc
