#pragma once
// A number with a fixed count of decimals, as the tools print and the simulator writes them
// (never "-0.000").

#include <cstdio>
#include <string>

namespace adit {

inline std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v == 0.0 ? 0.0 : v);
  return buf;
}

}  // namespace adit
