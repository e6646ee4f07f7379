#pragma once
// A closed planar curve: N distinct points, no repeated end point, counter-clockwise after
// orient_counter_clockwise() (docs/method.md §1). Sample i sits at parameter t_i = i/N on the
// circle [0,1).
#include <string>

#include "fdaqc/core/types.h"

namespace fdaqc {

struct ClosedCurve {
  Points2 points;  ///< #N by 2, distinct consecutive points, no duplicated end point

  Eigen::Index size() const { return points.rows(); }
};

/// Shoelace signed area; > 0 for counter-clockwise curves. Computed relative to the first point,
/// so it is accurate far from the origin.
double signed_area(const ClosedCurve& curve);
/// Perimeter of the closed polygon (includes the closing edge).
double perimeter(const ClosedCurve& curve);
/// Area centroid of the polygon (falls back to the vertex mean for zero area).
Vec2 area_centroid(const ClosedCurve& curve);

/// Reverses the curve in place keeping its first point: p'_k = p_{(N-k) mod N}.
void reverse_keep_start(ClosedCurve& curve);
/// The index a sample i of an N-point curve moves to under reverse_keep_start().
inline int reversed_index(int i, int n) { return (n - i) % n; }

/// Makes the curve counter-clockwise, deciding by signed area (never by the first step).
/// Returns true if the curve was reversed; callers re-map indices with reversed_index().
bool orient_counter_clockwise(ClosedCurve& curve);

/// Removes consecutive duplicate points (and a duplicated closing point).
void remove_duplicate_points(ClosedCurve& curve, double tolerance = 0.0);

/// True if two non-adjacent edges of the closed polygon cross or touch.
bool is_self_intersecting(const ClosedCurve& curve);

/// Smallest roundness 4πA/L² validate_outline() accepts: 1e-4 is a strip of about 31,000:1,
/// far thinner than any biological outline (a 50:1 grass blade has 0.06). Thinner shapes are
/// named as slivers; whether a thin shape can be meshed at the chosen sampling is checked
/// where it is meshed (prepare_shape).
inline constexpr double kMinRoundness = 1e-4;

/// Checks the rules of docs/method.md §2 that concern one outline: at least `min_points` distinct
/// points, finite coordinates, non-zero area, not a sliver (roundness ≥ kMinRoundness), no
/// self-intersection. Every test is invariant to translation and scale. Throws InputError
/// naming `what` (a file, specimen id, ...) and what is wrong.
void validate_outline(const ClosedCurve& curve, const std::string& what, int min_points = 16);

}  // namespace fdaqc
