#pragma once
// Wall-clock timing of pipeline stages, reported in run summaries (docs/method.md §8: time_ms per
// stage).
#include <chrono>

namespace fdaqc {

using SteadyClock = std::chrono::steady_clock;

/// Milliseconds elapsed since `start` on the steady clock.
inline double ms_since(SteadyClock::time_point start) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

}  // namespace fdaqc
