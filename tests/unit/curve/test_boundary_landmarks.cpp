// Boundary landmarks as registration constraints (fdaqc/curve/boundary_landmarks.h,
// docs/registration.md): every constraint met exactly, invariance to the target's start point,
// rotation and scale, constraints that override the unconstrained optimum, clear errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/boundary_landmarks.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/curve/srvf.h"

using namespace fdaqc;

namespace {

// Five lobes (one 1 % larger) or an asymmetric blob, `m` input points from parameter `start`.
ClosedCurve shape(bool lobes, int m, double start = 0.0, double alpha = 0.0, double scale = 1.0) {
  ClosedCurve c;
  c.points.resize(m, 2);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(alpha).toRotationMatrix();
  for (int k = 0; k < m; ++k) {
    const double a = 2.0 * M_PI * (start + static_cast<double>(k) / m);
    const double r = lobes
                         ? 1.0 + 0.35 * std::cos(5 * a) + 0.01 * std::cos(a) * (1 + std::cos(5 * a))
                         : 1.0 + 0.3 * std::cos(3 * a) + 0.15 * std::sin(2 * a + 0.4);
    const Vec2 p(1.2 * r * std::cos(a), r * std::sin(a));
    c.points.row(k) = (scale * R * p + Vec2(2.0, -1.0)).transpose();
  }
  return c;
}

// Arc distance on the circle of normalised parameters.
double arc_gap(double x, double y) { return std::abs(std::remainder(x - y, 1.0)); }

// Landmarks at source samples `rows`, matched to the points T(source point) of the target.
BoundaryLandmarks at_samples(const SrvfCurve& a, const SrvfCurve& b, const std::vector<int>& rows,
                             double alpha, double scale) {
  BoundaryLandmarks lm;
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(alpha).toRotationMatrix();
  for (int i : rows) {
    lm.source.push_back(static_cast<double>(i) / a.size());
    const Vec2 p = a.original.points.row(i).transpose() - Vec2(2.0, -1.0);
    lm.target.push_back(
        arc_parameter_of_point(b.outline, scale * R * p + Vec2(2.0, -1.0), 1e-3, "landmark"));
  }
  return lm;
}

}  // namespace

TEST_CASE("boundary landmarks: the correspondence passes through every pair exactly",
          "[curve][landmarks]") {
  const int n = 120;
  const SrvfCurve a = prepare_srvf_curve(shape(false, 1500), n);
  const SrvfCurve b = prepare_srvf_curve(shape(false, 1800, 0.37, 0.8, 2.5), n);
  const DpKernel kernel(7);
  const std::vector<int> rows{7, 40, 71, 100};
  const BoundaryLandmarks lm = at_samples(a, b, rows, 0.8, 2.5);
  const RegistrationResult r = register_with_boundary_landmarks(a, b, lm, kernel);
  REQUIRE(r.gamma.size() == n + 1);
  for (int i = 0; i < n; ++i) REQUIRE(r.gamma[i + 1] >= r.gamma[i]);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    INFO("landmark " << k);
    CHECK(arc_gap(r.correspondence(static_cast<double>(rows[k]) / n), lm.target[k]) < 1e-12);
  }
  // Consistent landmarks on a similar copy: the constrained optimum is the true match.
  CHECK(r.distance < 5e-3);
  CHECK(std::abs(std::remainder(r.rotation + 0.8, 2 * M_PI)) < 1e-2);
}

TEST_CASE("boundary landmarks: invariant to the target's start point, rotation and scale",
          "[curve][landmarks]") {
  const int n = 100;
  const SrvfCurve a = prepare_srvf_curve(shape(false, 1000), n);
  const ClosedCurve base = shape(true, 1300, 0.11);
  const SrvfCurve b = prepare_srvf_curve(base, n);
  // The same outline polygon started 417 vertices later, then rotated, scaled and moved.
  ClosedCurve moved;
  moved.points.resize(base.size(), 2);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(-2.0).toRotationMatrix();
  for (Eigen::Index k = 0; k < base.size(); ++k)
    moved.points.row(k) =
        (0.3 * R * base.points.row((k + 417) % base.size()).transpose() + Vec2(9, 4)).transpose();
  const SrvfCurve b2 = prepare_srvf_curve(moved, n);
  const DpKernel kernel(7);
  BoundaryLandmarks lm, lm2;
  for (int t : {3, 31, 66}) {
    const Vec2 p = base.points.row(t * 13).transpose();
    lm.source.push_back(static_cast<double>(t) / n);
    lm.target.push_back(arc_parameter_of_point(b.outline, p, 1e-9, "landmark"));
    lm2.source.push_back(static_cast<double>(t) / n);
    lm2.target.push_back(arc_parameter_of_point(b2.outline, 0.3 * R * p + Vec2(9, 4), 1e-9, "lm"));
  }
  const RegistrationResult r1 = register_with_boundary_landmarks(a, b, lm, kernel);
  const RegistrationResult r2 = register_with_boundary_landmarks(a, b2, lm2, kernel);
  CHECK(r1.distance > 0.05);  // genuinely different shapes
  CHECK(std::abs(r1.distance - r2.distance) < 1e-9);
  CHECK(std::abs(std::remainder(r2.rotation - r1.rotation - 2.0, 2 * M_PI)) < 1e-7);
  for (std::size_t k = 0; k < lm2.source.size(); ++k)
    CHECK(arc_gap(r2.correspondence(lm2.source[k]), lm2.target[k]) < 1e-12);
}

TEST_CASE("boundary landmarks override the unconstrained optimum", "[curve][landmarks]") {
  // Lobe tips of the five-lobed shape matched to the next lobe's tips: the constrained match is
  // the lobe swap (rotation ≈ 72°), whatever the unconstrained registration would prefer.
  const int n = 200;
  const SrvfCurve a = prepare_srvf_curve(shape(true, 2000), n);
  const SrvfCurve b = prepare_srvf_curve(shape(true, 2400, 0.0013), n);
  const DpKernel kernel(7);
  BoundaryLandmarks lm;
  for (int lobe : {0, 2, 4}) {
    const double a_src = 2.0 * M_PI * lobe / 5.0, a_tgt = 2.0 * M_PI * (lobe + 1) / 5.0;
    const double rs = 1.35 + 0.02 * std::cos(a_src), rt = 1.35 + 0.02 * std::cos(a_tgt);
    lm.source.push_back(arc_parameter_of_point(
        a.outline, Vec2(2.0, -1.0) + Vec2(1.2 * rs * std::cos(a_src), rs * std::sin(a_src)), 1e-2,
        "source tip"));
    lm.target.push_back(arc_parameter_of_point(
        b.outline, Vec2(2.0, -1.0) + Vec2(1.2 * rt * std::cos(a_tgt), rt * std::sin(a_tgt)), 1e-2,
        "target tip"));
  }
  const RegistrationResult r = register_with_boundary_landmarks(a, b, lm, kernel);
  for (std::size_t k = 0; k < lm.source.size(); ++k) {
    const double t = std::round(lm.source[k] * n) / n;  // snapped to the source sample
    CHECK(arc_gap(r.correspondence(t), lm.target[k]) < 1e-12);
  }
  // The stretched ellipse makes the swap costly but the constraints hold.
  CHECK(r.distance > 0.02);
}

TEST_CASE("boundary landmarks: bad constraints are clear InputErrors", "[curve][landmarks]") {
  const int n = 64;
  const SrvfCurve a = prepare_srvf_curve(shape(false, 500), n);
  const SrvfCurve b = prepare_srvf_curve(shape(false, 600), n);
  const DpKernel kernel(7);
  CHECK_THROWS_WITH(register_with_boundary_landmarks(a, b, {{0.1, 0.5}, {0.1}}, kernel),
                    Catch::Contains("2 source but 1 target"));
  CHECK_THROWS_WITH(
      register_with_boundary_landmarks(a, b, {{0.1, 0.5, 0.8}, {0.1, 0.8, 0.5}}, kernel),
      Catch::Contains("not in the same order"));
  CHECK_THROWS_WITH(register_with_boundary_landmarks(a, b, {{0.1, 0.1001}, {0.1, 0.5}}, kernel),
                    Catch::Contains("same source sample"));
  CHECK_THROWS_AS(register_with_boundary_landmarks(a, b, {}, kernel), InputError);
  CHECK_THROWS_WITH(arc_parameter_of_point(b.outline, Vec2(50.0, 50.0), 0.1, "specimen 'x'"),
                    Catch::Contains("specimen 'x'") && Catch::Contains("from the outline"));
}
