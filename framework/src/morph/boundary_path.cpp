// SRVF geodesic boundary path of the morph (morph/boundary_path.h).
#include "fdaqc/morph/boundary_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

Eigen::Matrix2d rotation_matrix(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

}  // namespace

BoundaryPath::BoundaryPath(const SrvfCurve& source, const Points2& registered_target,
                           double rotation, const BoundaryPathOptions& options)
    : options_(options), rotation_(rotation) {
  const Eigen::Index n = source.q.rows();
  if (n < 16 || source.original.points.rows() != n)
    throw InputError("BoundaryPath: the source must be a prepared shape with at least 16 samples");
  if (registered_target.rows() != n)
    throw InputError("BoundaryPath: " + std::to_string(registered_target.rows()) +
                     " registered target points for " + std::to_string(n) + " source samples");
  if (!registered_target.allFinite() || !std::isfinite(rotation))
    throw InputError("BoundaryPath: non-finite registered target point or rotation");
  q1_ = source.q;
  l1_ = source.length;
  c1_ = source.centroid;

  // The registered target as a polygon through g(t_i), normalised like a pre-shape (docs/method.md
  // §1: vertex centroid removed, unit length), so that q_1 integrates back to exactly these points.
  ClosedCurve target;
  target.points = registered_target;
  l2_ = perimeter(target);
  if (!(l2_ > 0.0)) throw InputError("BoundaryPath: the registered target has zero length");
  c2_ = registered_target.colwise().mean().transpose();
  target.points = (registered_target.rowwise() - c2_.transpose()) / l2_;
  const Points2 q2 = srvf(target);
  // R_ρ applied to every SRVF cell (the registrar's convention: R_ρ q2 is aligned with q1).
  q2_ = q2 * rotation_matrix(rotation).transpose();
  theta_ = std::acos(std::clamp(inner_product(q1_, q2_), -1.0, 1.0));
}

BoundaryFrame BoundaryPath::at(double tau) const {
  if (!(tau >= 0.0 && tau <= 1.0))
    throw InputError("BoundaryPath::at: tau must lie in [0, 1], got " + std::to_string(tau));
  BoundaryFrame frame;
  frame.tau = tau;
  Points2 q;
  if (theta_ < options_.linear_below) {
    q = (1.0 - tau) * q1_ + tau * q2_;
  } else {
    const double s = std::sin(theta_);
    q = (std::sin((1.0 - tau) * theta_) / s) * q1_ + (std::sin(tau * theta_) / s) * q2_;
  }
  // The chord between two closed curves is not closed (the closure condition is nonlinear):
  // project (docs/method.md §3.6). At τ = 0 and 1 the residual is rounding only and no step is
  // taken.
  frame.closure_residual = closure_residual(q).norm();
  frame.closure_iterations =
      project_to_closed(q, options_.closure_tolerance, options_.closure_max_iterations);

  ClosedCurve pre = reconstruct(q);
  const double length = perimeter(pre);
  if (!(length > 0.0)) throw SolverError("BoundaryPath::at: the geodesic curve has zero length");
  const Vec2 centre = pre.points.colwise().mean().transpose();
  // Placement in the plane: length geometric, rotation 0 → -ρ, centroid linear (docs/method.md
  // §3.6).
  const double scale = std::pow(l1_, 1.0 - tau) * std::pow(l2_, tau) / length;
  const Eigen::Matrix2d r = rotation_matrix(-tau * rotation_);
  const Vec2 c = (1.0 - tau) * c1_ + tau * c2_;
  frame.points.resize(pre.points.rows(), 2);
  for (Eigen::Index i = 0; i < pre.points.rows(); ++i)
    frame.points.row(i) = (scale * (r * (pre.points.row(i).transpose() - centre)) + c).transpose();
  return frame;
}

}  // namespace fdaqc
