// Helpers of the IsValid(std::string* error) methods: every configuration struct reports the
// first violated constraint as "field: reason" and returns false.
#pragma once

#include <cmath>
#include <string>

namespace bridgemc {

inline bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}
inline bool Positive(double v) { return std::isfinite(v) && v > 0; }
inline bool NonNegative(double v) { return std::isfinite(v) && v >= 0; }

}  // namespace bridgemc
