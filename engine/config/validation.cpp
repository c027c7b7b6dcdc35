#include "bridgemc/validation.hpp"

#include <cstdio>

#include "bridgemc/limits.hpp"

namespace bridgemc {

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (unsigned char ch : text) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
    } else if (ch < 0x20 || ch == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", ch);
      out += hex;
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

bool LabelIsValid(const std::string& label, const std::string& field, std::string* error) {
  if (label.size() > limits::kMaxLabel)
    return Fail(error, field + ": must be at most " + std::to_string(limits::kMaxLabel) +
                           " characters, got " + std::to_string(label.size()));
  for (unsigned char ch : label) {
    // Labels name CSV columns and SQL values: no control characters, commas or quotes.
    if (ch < 0x20 || ch == 0x7f || ch == ',' || ch == '"')
      return Fail(error, field + ": must not hold control characters, commas or quotes, got " +
                             Quoted(label));
  }
  return true;
}

bool NameIsValid(const std::string& name, const std::string& field, std::string* error) {
  if (name.size() > limits::kMaxName)
    return Fail(error, field + ": must be at most " + std::to_string(limits::kMaxName) +
                           " characters, got " + std::to_string(name.size()));
  for (unsigned char ch : name) {
    // A name is printed on a line of a report: no control characters (a newline would break it).
    if (ch < 0x20 || ch == 0x7f)
      return Fail(error, field + ": must not hold control characters, got " + Quoted(name));
  }
  return true;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace bridgemc
