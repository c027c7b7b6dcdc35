#include "bridgemc/road_phases.hpp"

#include <Random123/philox.h>

#include <numbers>

namespace bridgemc {

double SampleRandom::Uniform(Purpose purpose, std::uint32_t index) const {
  using Philox = r123::Philox4x32;
  const Philox::key_type key = {
      {static_cast<std::uint32_t>(seed_), static_cast<std::uint32_t>(seed_ >> 32)}};
  // One Philox block gives 128 bits: two doubles, numbers 2j and 2j + 1 of the stream.
  const Philox::ctr_type ctr = {{index / 2, static_cast<std::uint32_t>(purpose), cell_, sample_}};
  const Philox::ctr_type r = Philox()(ctr, key);
  const int half = static_cast<int>(index % 2);
  const std::uint64_t bits =
      (static_cast<std::uint64_t>(r[2 * half]) << 32) | static_cast<std::uint64_t>(r[2 * half + 1]);
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

void SampleRandom::Phases(Purpose track, int count, double* out) const {
  for (int i = 0; i < count; ++i)
    out[i] = 2 * std::numbers::pi * Uniform(track, static_cast<std::uint32_t>(i));
}

std::vector<double> SampleRandom::Phases(Purpose track, int count) const {
  std::vector<double> p(count);
  Phases(track, count, p.data());
  return p;
}

}  // namespace bridgemc
