// The one SRVF discretisation (docs/method.md §1) and shape preparation for registration.
#include "fdaqc/curve/srvf.h"

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/fft.h"
#include "fdaqc/curve/resample.h"

namespace fdaqc {

Points2 srvf(const ClosedCurve& curve) {
  const Eigen::Index n = curve.size();
  if (n < 2) throw InputError("srvf: curve has " + std::to_string(n) + " points; need >= 2");
  Points2 q(n, 2);
  const double dn = static_cast<double>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 v = dn * (curve.points.row((i + 1) % n) - curve.points.row(i)).transpose();
    const double speed = v.norm();
    const Vec2 z = speed > 0.0 ? Vec2(v / std::sqrt(speed)) : Vec2::Zero();
    q.row(i) = z.transpose();
  }
  return q;
}

ClosedCurve reconstruct(const Points2& q, const Vec2& start) {
  const Eigen::Index n = q.rows();
  ClosedCurve c;
  c.points.resize(n, 2);
  if (n == 0) return c;
  Vec2 p = start;
  for (Eigen::Index i = 0; i < n; ++i) {
    c.points.row(i) = p.transpose();
    const Vec2 z = q.row(i).transpose();
    p += z * z.norm() / static_cast<double>(n);
  }
  return c;
}

double inner_product(const Points2& q1, const Points2& q2) {
  if (q1.rows() != q2.rows() || q1.rows() == 0)
    throw InputError("inner_product: SRVFs must have the same non-zero size (" +
                     std::to_string(q1.rows()) + " vs " + std::to_string(q2.rows()) + ")");
  return q1.cwiseProduct(q2).sum() / static_cast<double>(q1.rows());
}

Vec2 closure_residual(const Points2& q) {
  Vec2 r = Vec2::Zero();
  for (Eigen::Index i = 0; i < q.rows(); ++i) r += q.row(i).transpose() * q.row(i).norm();
  return q.rows() > 0 ? Vec2(r / static_cast<double>(q.rows())) : r;
}

int project_to_closed(Points2& q, double tolerance, int max_iterations) {
  // Newton on G(q) = (1/N) Σ z_i|z_i| = 0 along the gradient directions of G (as fdasrsf's
  // project_curve, but with full Newton steps and backtracking instead of a fixed 0.35 step):
  // b_c(i) = e_c|z_i| + z_i^c z_i/|z_i| is the L2 gradient of G_c; solve J α = -G with
  // J_cd = <b_c, b_d>, update q += Σ α_c b_c.
  const Eigen::Index n = q.rows();
  if (n < 2) throw InputError("project_to_closed: SRVF has fewer than 2 cells");
  const double dn = static_cast<double>(n);
  Vec2 r = closure_residual(q);
  Points2 b0(n, 2), b1(n, 2), trial(n, 2);
  for (int it = 0; it < max_iterations; ++it) {
    if (r.norm() <= tolerance) return it;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec2 z = q.row(i).transpose();
      const double s = z.norm();
      const Vec2 u = s > 0.0 ? Vec2(z / s) : Vec2::Zero();
      b0.row(i) = (Vec2(s, 0.0) + z.x() * u).transpose();
      b1.row(i) = (Vec2(0.0, s) + z.y() * u).transpose();
    }
    Eigen::Matrix2d J;
    J(0, 0) = b0.cwiseProduct(b0).sum() / dn;
    J(0, 1) = J(1, 0) = b0.cwiseProduct(b1).sum() / dn;
    J(1, 1) = b1.cwiseProduct(b1).sum() / dn;
    const Vec2 alpha = J.fullPivLu().solve(-r);
    if (!alpha.allFinite()) throw SolverError("project_to_closed: singular closure Jacobian");
    double step = 1.0;
    bool improved = false;
    for (int k = 0; k < 30; ++k, step *= 0.5) {
      trial = q + step * (alpha(0) * b0 + alpha(1) * b1);
      const Vec2 rt = closure_residual(trial);
      if (rt.norm() < r.norm()) {
        q = trial;
        r = rt;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  if (r.norm() <= tolerance) return max_iterations;
  throw SolverError("project_to_closed: closure residual " + std::to_string(r.norm()) +
                    " above tolerance " + std::to_string(tolerance) + " after " +
                    std::to_string(max_iterations) + " iterations");
}

SrvfCurve prepare_srvf_curve(const ClosedCurve& curve, int n_samples) {
  if (n_samples < 16)
    throw InputError("prepare_srvf_curve: need at least 16 samples, got " +
                     std::to_string(n_samples));
  if (curve.size() < 3)
    throw InputError("prepare_srvf_curve: curve has " + std::to_string(curve.size()) +
                     " points; need at least 3");
  if (!curve.points.allFinite())
    throw InputError("prepare_srvf_curve: curve has non-finite coordinates");
  ClosedCurve oriented = curve;
  remove_duplicate_points(oriented);
  if (oriented.size() < 3) throw InputError("prepare_srvf_curve: fewer than 3 distinct points");
  if (signed_area(oriented) == 0.0) throw InputError("prepare_srvf_curve: curve has zero area");
  orient_counter_clockwise(oriented);

  SrvfCurve out = srvf_curve_from_samples(resample_arc_length(oriented, n_samples));
  out.outline = std::move(oriented);
  return out;
}

SrvfCurve srvf_curve_at_offset(const SrvfCurve& shape, double offset) {
  const ClosedCurve& outline = shape.outline.size() >= 3 ? shape.outline : shape.original;
  SrvfCurve out = srvf_curve_from_samples(ArcLengthSampler(outline).sample(shape.size(), offset));
  out.outline = outline;
  return out;
}

SrvfCurve srvf_curve_from_samples(const ClosedCurve& samples) {
  const int n_samples = static_cast<int>(samples.size());
  if (n_samples < 16)
    throw InputError("srvf_curve_from_samples: need at least 16 samples, got " +
                     std::to_string(n_samples));
  if (!samples.points.allFinite())
    throw InputError("srvf_curve_from_samples: non-finite coordinates");
  if (signed_area(samples) == 0.0) throw InputError("srvf_curve_from_samples: curve has zero area");
  SrvfCurve out;
  out.original = samples;
  orient_counter_clockwise(out.original);
  out.outline = out.original;
  out.length = perimeter(out.original);
  if (!(out.length > 0.0)) throw InputError("prepare_srvf_curve: curve has zero length");
  out.centroid = out.original.points.colwise().mean().transpose();
  out.preshape.points = (out.original.points.rowwise() - out.centroid.transpose()) / out.length;
  out.q = srvf(out.preshape);
  out.q_complex.resize(n_samples);
  for (int i = 0; i < n_samples; ++i) out.q_complex[i] = Complex(out.q(i, 0), out.q(i, 1));
  out.q_fft = fft_forward(out.q_complex);
  return out;
}

}  // namespace fdaqc
