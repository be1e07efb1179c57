// printf-style text of up to three numbers, for the rotor package's validation messages (private to src/).
#pragma once

#include <cstdio>
#include <string>

namespace cyclo::rotor::detail {

/// `f` holds at most three double conversions (%g, %.3f, ...); arguments it does not name are ignored.
inline std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace cyclo::rotor::detail
