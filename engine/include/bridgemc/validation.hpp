// Helpers of the IsValid(std::string* error) methods: every configuration struct reports the
// first violated constraint as "field: reason" and returns false. A bound's message names the
// value and the bound: "deck.spans[0]: must be <= 500 m (got 1e+308)".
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

// A number as messages print it (%g, 6 significant digits).
std::string Num(double v);
// A text as messages print it: in quotes, control characters as \xNN.
std::string Quoted(const std::string& text);

// A label (of a point, an effect, a traffic): at most limits::kMaxLabel characters, no control
// characters, commas or quotes (labels name CSV columns and SQL values).
bool LabelIsValid(const std::string& label, const std::string& field, std::string* error);
// A name (a study's, a load path's, a vehicle's): at most limits::kMaxName characters, no
// control characters (it is printed on a line of a report).
bool NameIsValid(const std::string& name, const std::string& field, std::string* error);

// Upper and lower bounds with the value and the bound in the message; `unit` may be empty.
inline bool AtMost(std::string* error, const std::string& field, double v, double max,
                   const std::string& unit = "", const std::string& why = "") {
  if (v <= max) return true;
  return Fail(error, field + ": must be <= " + Num(max) + (unit.empty() ? "" : " " + unit) +
                         (why.empty() ? "" : " (" + why + ")") + ", got " + Num(v));
}
// A bound on |v|, with v as given in the message: "x: must be <= 50 m in magnitude, got -60".
inline bool InMagnitude(std::string* error, const std::string& field, double v, double max,
                        const std::string& unit = "", const std::string& why = "") {
  if (std::abs(v) <= max) return true;
  return Fail(error, field + ": must be <= " + Num(max) + (unit.empty() ? "" : " " + unit) +
                         " in magnitude" + (why.empty() ? "" : " (" + why + ")") + ", got " +
                         Num(v));
}
inline bool AtLeast(std::string* error, const std::string& field, double v, double min,
                    const std::string& unit = "", const std::string& why = "") {
  if (v >= min) return true;
  return Fail(error, field + ": must be >= " + Num(min) + (unit.empty() ? "" : " " + unit) +
                         (why.empty() ? "" : " (" + why + ")") + ", got " + Num(v));
}

}  // namespace bridgemc
