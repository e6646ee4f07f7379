#pragma once
// The boundary of the FDA-QC morph (paper §3.2.1 eq. fdamorphing, docs/method.md §3.6): the SRVF
// geodesic between the source outline and the registered target outline,
//
//   q_τ = [sin((1-τ)θ) q1 + sin(τθ) q2*] / sin θ,   θ = arccos <q1, q2*>   (linear if θ ≈ 0),
//
// q1 the unit-length SRVF of the source, q2* = R_ρ q̃2 the registered target: q̃2 the SRVF of the
// unit-length target polygon through the points g(t_i) = target(u(t_i)) that the map's boundary
// condition uses (boundary_targets()), R_ρ the registration rotation. Every q_τ is projected onto
// closed curves (Newton on the closure condition) and integrated to a polygon; the pre-shape is
// then placed in the plane with its length interpolated geometrically, L_τ = L1^(1-τ)·L2^τ, the
// rotation R_{-τρ} (undoing R_ρ at τ = 1) and the vertex centroid interpolated linearly. So
// γ_0 is the source's resampled outline and γ_1 the registered target points g(t_i), both up
// to rounding, and γ_τ has the source's sample count (vertex i of γ_τ is the image of source
// sample i).
#include "fdaqc/core/types.h"
#include "fdaqc/curve/srvf.h"

namespace fdaqc {

struct BoundaryPathOptions {
  /// Closure tolerance |(1/N) Σ z_i|z_i|| of the projected q_τ, in unit-length pre-shape units.
  double closure_tolerance = 1e-12;
  /// Newton iterations of the closure projection (fdasrsf's project_curve uses ≤ 300).
  int closure_max_iterations = 300;
  /// Below this geodesic angle (rad) the path is the linear interpolation of q1 and q2*
  /// (sin θ → 0 makes the spherical formula ill-conditioned).
  double linear_below = 1e-9;
};

/// One point of the path.
struct BoundaryFrame {
  double tau = 0.0;
  Points2 points;                 ///< #N by 2, in the input's own units (docs/method.md §1)
  int closure_iterations = 0;     ///< Newton iterations the closure projection took
  double closure_residual = 0.0;  ///< before projection, pre-shape units (0 at τ = 0, 1)
};

class BoundaryPath {
 public:
  /// `source`: the prepared source (curve.original = the source samples, curve.q its SRVF).
  /// `registered_target`: #N by 2 target points of the correspondence, row i the point matched
  /// with source sample i (boundary_targets()). `rotation`: the registration angle ρ applied to
  /// the target's SRVF (RegistrationResult::rotation). Throws InputError if the sizes differ,
  /// N < 16, a point is not finite or the registered target has zero length.
  BoundaryPath(const SrvfCurve& source, const Points2& registered_target, double rotation,
               const BoundaryPathOptions& options = {});

  /// γ_τ for τ in [0, 1] (InputError otherwise). Throws SolverError if the closure projection
  /// does not converge.
  BoundaryFrame at(double tau) const;

  /// θ = arccos <q1, q2*> (rad): the geodesic length in the pre-shape sphere, d_FDA of the
  /// registered pair evaluated on the sampled correspondence.
  double angle() const { return theta_; }
  int size() const { return static_cast<int>(q1_.rows()); }
  double source_length() const { return l1_; }
  double target_length() const { return l2_; }

 private:
  BoundaryPathOptions options_;
  Points2 q1_;  ///< #N by 2 source SRVF (unit length)
  Points2 q2_;  ///< #N by 2 registered target SRVF, rotated by ρ (unit length)
  double theta_ = 0.0;
  double rotation_ = 0.0;
  double l1_ = 0.0, l2_ = 0.0;
  Vec2 c1_ = Vec2::Zero(), c2_ = Vec2::Zero();
};

}  // namespace fdaqc
