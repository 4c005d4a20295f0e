#pragma once
// Milliseconds on the steady clock, as stage timings, latencies and benchmarks report them.

#include <chrono>

namespace adit {

inline double ms_between(std::chrono::steady_clock::time_point a,
                         std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

inline double ms_since(std::chrono::steady_clock::time_point t) {
  return ms_between(t, std::chrono::steady_clock::now());
}

}  // namespace adit
