#include "fdaqc/viz/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fdaqc/core/errors.h"

namespace fdaqc::viz {
namespace {

void widen_if_degenerate(double& lo, double& hi) {
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double w = std::max(std::abs(lo) * 0.1, 0.5);
    lo -= w;
    hi += w;
  }
}

int count_ticks(double lo, double hi, double step) {
  const double eps = 1e-9;
  return static_cast<int>(std::floor(hi / step + eps) - std::ceil(lo / step - eps)) + 1;
}

}  // namespace

double nice_tick_step(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw InputError("nice_ticks: axis range must be finite");
  if (max_ticks < 2) throw InputError("nice_ticks: max_ticks must be at least 2");
  widen_if_degenerate(lo, hi);
  // Start one decade below the raw step and walk up the 1-2-2.5-5 ladder: the first step that
  // fits is the finest readable one.
  const double raw = (hi - lo) / (max_ticks - 1);
  double mag = std::pow(10.0, std::floor(std::log10(raw)) - 1.0);
  static constexpr double kLadder[] = {1.0, 2.0, 2.5, 5.0};
  for (int decade = 0; decade < 4; ++decade, mag *= 10.0) {
    for (double m : kLadder) {
      const double step = m * mag;
      if (count_ticks(lo, hi, step) <= max_ticks) return step;
    }
  }
  return mag;  // unreachable for finite input: the ladder spans three decades above raw
}

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  const double step = nice_tick_step(lo, hi, max_ticks);
  widen_if_degenerate(lo, hi);
  std::vector<double> ticks;
  const double eps = 1e-9;
  const double first = std::ceil(lo / step - eps);
  const double last = std::floor(hi / step + eps);
  for (double k = first; k <= last; k += 1.0) {
    double v = k * step;  // k·step, not accumulated sums: no drift (0.30000000000000004)
    if (std::abs(v) < eps * step) v = 0.0;
    ticks.push_back(v);
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  char buf[64];
  if (value == 0.0 || std::abs(value) < 1e-9 * std::abs(step)) return "0";
  if (std::abs(value) >= 1e6 || (step > 0.0 && step < 1e-4)) {
    std::snprintf(buf, sizeof buf, "%.3g", value);
    return buf;
  }
  int decimals = 0;
  if (step > 0.0) {
    // Enough decimals for the step's significant digits (2.5·10^k needs one more).
    for (decimals = 0; decimals < 10; ++decimals) {
      const double scaled = step * std::pow(10.0, decimals);
      if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
    }
  }
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

}  // namespace fdaqc::viz
