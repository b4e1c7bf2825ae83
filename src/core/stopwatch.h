#pragma once
// Wall-clock timing for stats and benchmarks: a monotonic clock, durations in seconds as
// double. Never part of any output that must be deterministic.

#include <chrono>

namespace adsx {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace adsx
