#include "validation.hpp"

#include <cstdio>

namespace bridgemc {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace bridgemc
