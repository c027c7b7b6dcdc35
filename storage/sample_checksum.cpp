#include "sample_checksum.hpp"

#include <xxhash.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace bridgemc::storage {

namespace {

// The bytes a sample is hashed as: a tag and eight bytes a value.
class Bytes {
 public:
  void Null() { Tag(0, 0); }
  void Integer(std::int64_t v) { Tag(1, static_cast<std::uint64_t>(v)); }
  void Real(double v) {
    if (std::isnan(v)) return Null();  // SQLite stores a NaN as NULL
    if (v == 0) v = 0.0;               // and -0.0 as the integer 0
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    Tag(2, bits);
  }
  void Text(const std::string& s) {
    Integer(static_cast<std::int64_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  void Reals(const std::vector<double>& v) {
    Integer(static_cast<std::int64_t>(v.size()));
    for (double x : v) Real(x);
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  void Tag(unsigned char tag, std::uint64_t v) {
    bytes_.push_back(tag);
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  std::vector<unsigned char> bytes_;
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
  thread_local Bytes b;
  b = Bytes();
  b.Text(config_digest);
  b.Integer(r.cell_index);
  b.Integer(r.sample_index);
  b.Real(r.A_r);
  b.Integer(r.ok ? 1 : 0);
  b.Text(r.error);
  b.Integer(r.lift_off_steps);
  b.Real(r.max_contact_N);
  b.Real(r.w_max_abs_deck);
  b.Integer(r.steps);
  b.Real(r.wall_s);
  b.Reals(r.parameters);
  if (r.ok) {  // a failed sample stores no results, whatever its record holds
    for (const auto* v : {&r.daf, &r.dyn_max, &r.dyn_min, &r.sta_max, &r.sta_min}) b.Reals(*v);
  }
  const auto& bytes = b.bytes();
  return static_cast<std::int64_t>(XXH3_64bits(bytes.data(), bytes.size()));
}

}  // namespace bridgemc::storage
