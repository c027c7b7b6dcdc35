// Strict reading of JSON configuration objects: every key must be known, every value of the right
// type, every required field present; each failure throws ConfigError naming the field's path.
//
// Parsing itself is checked too (ParseJsonText): a text larger than limits::kMaxJsonBytes, nested
// deeper than limits::kMaxJsonDepth, with a key given twice in one object, or with a number that
// overflows a double (1e999) is refused with the path of the offending value, never truncated,
// never the JSON library's raw message.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "bridgemc/config_error.hpp"

namespace bridgemc {

using Json = nlohmann::json;

class ObjectReader {
 public:
  // `path` is where this object stands, e.g. "deck" or "vehicle.axles[2]" ("" for the root).
  ObjectReader(const Json& json, std::string path);

  bool Has(std::string_view key) const;
  std::string Path(std::string_view key) const;

  // Required fields: throw "path.key: missing field" when absent.
  double Number(std::string_view key);
  int Integer(std::string_view key);
  std::string String(std::string_view key);
  std::vector<double> Numbers(std::string_view key);

  // Optional fields: leave *value as it is (its default) when absent.
  void Optional(std::string_view key, double* value);
  void Optional(std::string_view key, int* value);
  void Optional(std::string_view key, std::uint64_t* value);
  void Optional(std::string_view key, bool* value);
  void Optional(std::string_view key, std::string* value);
  void Optional(std::string_view key, std::vector<double>* value);

  // A nested object or array; marks the key as used.
  ObjectReader Object(std::string_view key);
  const Json& Array(std::string_view key);
  const Json& Raw(std::string_view key);

  // Throws for the first key that no call above has read.
  void Finish() const;

  const std::string& path() const { return path_; }

 private:
  const Json& Get(std::string_view key);
  const Json& json_;
  std::string path_;
  std::set<std::string, std::less<>> used_;
};

// Element path of an array: "path[index]".
std::string IndexPath(const std::string& path, std::size_t index);
// Type checks for values read outside ObjectReader (array elements).
double AsNumber(const Json& value, const std::string& path);
int AsInteger(const Json& value, const std::string& path);
std::string AsString(const Json& value, const std::string& path);

// Parses JSON text with the checks above; `source` names it in messages (a file name, or
// "config_json" for a study file's stored configuration).
Json ParseJsonText(const std::string& text, const std::string& source);
// Reads and parses a file; a missing file, one larger than the limit or a syntax error is a
// ConfigError naming the file.
Json ReadJsonFile(const std::string& filename);

}  // namespace bridgemc
