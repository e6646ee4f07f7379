#pragma once
// Boundary landmarks as registration constraints (docs/registration.md): pairs of points on the
// two outlines (a leaf's tip and petiole, wing vein ends at the margin) that the correspondence
// u(t) must pass through. The seed is fixed by the first pair and the DP runs segment by
// segment between consecutive constraint points (monotone, closed), with one rotation refit in
// closed form over the whole curve (docs/method.md §3.3–3.4).
#include <string>
#include <vector>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/curve/dp.h"
#include "fdaqc/curve/registration_result.h"
#include "fdaqc/curve/srvf.h"

namespace fdaqc {

/// Landmark pairs as normalised arc parameters on SrvfCurve::outline of source and target
/// (k-th source point ↔ k-th target point), in any order.
struct BoundaryLandmarks {
  std::vector<double> source;
  std::vector<double> target;
  bool empty() const { return source.empty(); }
};

/// Normalised arc parameter (on `outline`, as SrvfCurve::outline) of the outline point nearest
/// to `p`. Throws InputError naming `what` if that point is farther than `tolerance` from `p`.
double arc_parameter_of_point(const ClosedCurve& outline, const Vec2& p, double tolerance,
                              const std::string& what);

/// Registration whose correspondence passes through every landmark pair: source landmark k is
/// snapped to its nearest source sample i_k (the source grid is the mesh boundary), the target
/// is re-sampled segment by segment so that its sample i_k lies exactly at target landmark k,
/// and the DP runs on each segment (steps of `kernel`), with up to `rounds` DP + rotation-refit
/// rounds. Then u(i_k/N) equals the target landmark's arc parameter exactly (up to rounding).
/// The inner product is taken against that re-sampled target. Throws InputError (with `who`)
/// for unequal counts, non-finite parameters, two source landmarks on the same sample, or
/// landmarks whose cyclic order differs along the two outlines.
RegistrationResult register_with_boundary_landmarks(const SrvfCurve& source,
                                                    const SrvfCurve& target,
                                                    const BoundaryLandmarks& landmarks,
                                                    const DpKernel& kernel, int rounds = 30,
                                                    const std::string& who = "registration");

}  // namespace fdaqc
