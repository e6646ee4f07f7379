#pragma once
// "Nice" axis ticks: multiples of 1, 2, 2.5 or 5 times a power of ten, as people label axes
// by hand (Heckbert, "Nice numbers for graph labels", Graphics Gems 1990, with 2.5 added).
#include <string>
#include <vector>

namespace fdaqc::viz {

/// Tick positions inside [lo, hi] (the order of lo and hi does not matter): the finest nice
/// step that gives at most `max_ticks` ticks. Values within 1e-9·step of zero are exactly 0.
/// A degenerate range (lo == hi) is widened to lo ± max(|lo|·0.1, 0.5).
/// Throws InputError for non-finite bounds or max_ticks < 2.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks = 7);

/// The tick step nice_ticks() chose for the same arguments.
double nice_tick_step(double lo, double hi, int max_ticks = 7);

/// Formats a tick value with just enough decimals for `step` ("0.25", "10", "-0.5"; never
/// "-0"); scientific notation for |values| ≥ 1e6 or steps < 1e-4.
std::string format_tick(double value, double step);

}  // namespace fdaqc::viz
