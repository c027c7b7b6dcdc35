#include "sample_checksum.hpp"

#include <xxhash.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace bridgemc::storage {

namespace {

// The words a sample is hashed as: one 64-bit word a number (a double by its bits, NaN as one
// word of its own, -0.0 as 0.0), a length before each list, a text's bytes packed in words.
class Words {
 public:
  void Clear() { words_.clear(); }
  void Integer(std::int64_t v) { words_.push_back(static_cast<std::uint64_t>(v)); }
  void Real(double v) {
    // SQLite stores a NaN as NULL and -0.0 as the integer 0: hashed as they come back.
    if (std::isnan(v)) return words_.push_back(kNull);
    if (v == 0) v = 0.0;
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    words_.push_back(bits);
  }
  void Text(const std::string& s) {
    Integer(static_cast<std::int64_t>(s.size()));
    const std::size_t at = words_.size();
    words_.resize(at + (s.size() + 7) / 8, 0);
    if (!s.empty()) std::memcpy(words_.data() + at, s.data(), s.size());
  }
  void Reals(const std::vector<double>& v) {
    Integer(static_cast<std::int64_t>(v.size()));
    const std::size_t at = words_.size();
    words_.resize(at + v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      double x = v[i];
      if (std::isnan(x)) {
        words_[at + i] = kNull;
        continue;
      }
      if (x == 0) x = 0.0;
      std::memcpy(&words_[at + i], &x, sizeof x);
    }
  }
  const std::vector<std::uint64_t>& words() const { return words_; }

 private:
  // NULL: a NaN pattern no arithmetic makes (a signalling NaN with payload 1).
  static constexpr std::uint64_t kNull = 0x7ff0000000000001ull;
  std::vector<std::uint64_t> words_;
};

}  // namespace

std::string ConfigDigest(const std::string& config_json) {
  const XXH128_hash_t h = XXH3_128bits(config_json.data(), config_json.size());
  char hex[33];
  std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  return hex;
}

std::int64_t SampleChecksum(const std::string& config_digest, const SampleRecord& r) {
  thread_local Words w;
  w.Clear();
  w.Text(config_digest);
  w.Integer(r.cell_index);
  w.Integer(r.sample_index);
  w.Real(r.A_r);
  w.Integer(r.ok ? 1 : 0);
  w.Text(r.error);
  w.Integer(r.lift_off_steps);
  w.Real(r.max_contact_N);
  w.Real(r.w_max_abs_deck);
  w.Integer(r.steps);
  w.Real(r.wall_s);
  w.Reals(r.parameters);
  if (r.ok) {  // a failed sample stores no results, whatever its record holds
    for (const auto* v : {&r.daf, &r.dyn_max, &r.dyn_min, &r.sta_max, &r.sta_min}) w.Reals(*v);
  }
  const auto& words = w.words();
  return static_cast<std::int64_t>(XXH3_64bits(words.data(), words.size() * sizeof(std::uint64_t)));
}

}  // namespace bridgemc::storage
