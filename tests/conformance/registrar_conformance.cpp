// Conformance suite for every registered CurveRegistrar (docs/method.md §3.2; OMPL-style: a new
// plugin in builtin_registries().registrars gets these checks for free). It is built to catch the
// peer bugs docs/method.md §3.2 lists: shift not returned, rotation dropped, DP run on the
// unshifted curve, only a quarter of the shifts searched.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/curve/warp.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

constexpr int kFine = 600;  // input points of the analytic test shapes

// An asymmetric smooth blob at angle fraction φ ∈ [0,1).
Vec2 blob_point(double phi, int variant) {
  const double a = 2.0 * M_PI * phi;
  double r;
  if (variant == 0)
    r = 1.0 + 0.30 * std::cos(3 * a) + 0.15 * std::sin(2 * a + 0.4) + 0.08 * std::cos(5 * a + 1.0);
  else
    r = 1.0 + 0.25 * std::cos(2 * a + 0.7) + 0.12 * std::sin(4 * a) + 0.05 * std::cos(7 * a);
  return Vec2(1.3 * r * std::cos(a), r * std::sin(a));
}

struct Similarity {
  double alpha = 0.0;  // rotation applied to the source to make the target
  double scale = 1.0;
  Vec2 offset = Vec2::Zero();
  Vec2 apply(const Vec2& p) const {
    return scale * Eigen::Rotation2Dd(alpha).toRotationMatrix() * p + offset;
  }
  Vec2 inverse(const Vec2& y) const {
    return Eigen::Rotation2Dd(-alpha).toRotationMatrix() * (y - offset) / scale;
  }
};

// Input curve: T(c(φ(u + start))) at u = k/kFine with the smooth warp φ(u) = u + w sin(2πu).
ClosedCurve make_curve(int variant, const Similarity& T = {}, double start = 0.0,
                       double warp = 0.0) {
  ClosedCurve c;
  c.points.resize(kFine, 2);
  for (int k = 0; k < kFine; ++k) {
    const double u = static_cast<double>(k) / kFine + start;
    const double phi = u + warp * std::sin(2.0 * M_PI * u);
    c.points.row(k) = T.apply(blob_point(phi, variant)).transpose();
  }
  return c;
}

// The prepared shape's samples rolled by k and moved by T (no resampling: exact). Its outline is
// s's outline moved by T and started at the arc parameter k/N of sample k, so that continuous
// start offsets re-sample the same polygon.
SrvfCurve rolled(const SrvfCurve& s, int k, const Similarity& T = {}) {
  ClosedCurve c;
  const int n = s.size();
  c.points.resize(n, 2);
  for (int i = 0; i < n; ++i)
    c.points.row(i) = T.apply(s.original.points.row((i + k) % n).transpose()).transpose();
  SrvfCurve out = srvf_curve_from_samples(c);
  const Eigen::VectorXd t = arc_parameters(s.outline);
  const double tk = static_cast<double>(k % n) / n;
  const int m = s.outline.size();
  std::vector<Vec2> pts{point_at_arc_parameter(s.outline, tk)};
  for (int j = 0; j < m; ++j) {
    const int v = (std::upper_bound(t.data(), t.data() + m, tk) - t.data() + j) % m;
    pts.push_back(s.outline.points.row(v).transpose());
  }
  out.outline.points.resize(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i)
    out.outline.points.row(i) = T.apply(pts[i]).transpose();
  remove_duplicate_points(out.outline);
  return out;
}

// Target point at parameter u (linear between the equally spaced samples of `original`).
Vec2 point_at(const SrvfCurve& s, double u) {
  const int n = s.size();
  const double x = (u - std::floor(u)) * n;
  const int k = static_cast<int>(std::floor(x)) % n;
  const double f = x - std::floor(x);
  return (1.0 - f) * s.original.points.row(k).transpose() +
         f * s.original.points.row((k + 1) % n).transpose();
}

// Contract of every result (docs/method.md §3.2), including consistency of the reported inner
// product with (shift, rotation, γ) in the one SRVF model.
void check_result_contract(const RegistrationResult& r, const SrvfCurve& a, const SrvfCurve& b) {
  const int n = a.size();
  REQUIRE(r.n_samples == n);
  REQUIRE(r.gamma.size() == n + 1);
  CHECK(r.gamma[0] == 0.0);
  CHECK(r.gamma[n] == 1.0);
  for (int i = 0; i < n; ++i) REQUIRE(r.gamma[i + 1] >= r.gamma[i]);
  CHECK(r.shift >= 0.0);
  CHECK(r.shift < 1.0);
  CHECK(r.shift_samples >= 0);
  CHECK(r.shift_samples < n);
  CHECK(std::abs(r.rotation_matrix(0, 0) - std::cos(r.rotation)) < 1e-12);
  CHECK(std::abs(r.rotation_matrix(1, 0) - std::sin(r.rotation)) < 1e-12);
  CHECK(std::abs(r.rotation_matrix(0, 1) + std::sin(r.rotation)) < 1e-12);
  CHECK(r.inner_product <= 1.0 + 1e-9);
  CHECK(std::abs(r.distance - std::acos(std::clamp(r.inner_product, -1.0, 1.0))) < 1e-12);
  // The inner product is taken against the target re-sampled from its outline at the continuous
  // start point `shift` (docs/registration.md).
  const SrvfCurve b_at = srvf_curve_at_offset(b, r.shift);
  const WarpEvaluator eval(a.q_complex, b_at.q_complex);
  CHECK(std::abs(eval.inner_product(r.gamma, 0.0, r.rotation) - r.inner_product) < 1e-9);
  CHECK(r.status != Status::kFailure);
  const Eigen::VectorXd u = r.correspondence_at_samples();
  for (int i = 0; i < n; i += 7) {
    CHECK(std::abs(u[i] - r.correspondence(static_cast<double>(i) / n)) < 1e-12);
    CHECK(u[i] >= 0.0);
    CHECK(u[i] < 1.0);
  }
}

// Max correspondence error in source sample spacings: source sample i must map to T(p_i).
double correspondence_error(const RegistrationResult& r, const SrvfCurve& a, const SrvfCurve& b,
                            const Similarity& T) {
  const int n = a.size();
  const double h = a.length / n;
  const Eigen::VectorXd u = r.correspondence_at_samples();
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 back = T.inverse(point_at(b, u[i]));
    worst = std::max(worst, (back - a.original.points.row(i).transpose()).norm() / h);
  }
  return worst;
}

// Dense test shapes of the similar-copy suite: radius r(a) at polar angle a, then stretched.
enum class DenseShape { kBlob, kLobedLeaf, kWing, kFiveLobes };

Vec2 dense_point(DenseShape shape, double phi) {
  const double a = 2.0 * M_PI * phi;
  switch (shape) {
    case DenseShape::kBlob: {
      const double r =
          1.0 + 0.22 * std::cos(2 * a + 0.3) + 0.1 * std::sin(3 * a) + 0.05 * std::cos(5 * a + 1.1);
      return Vec2(1.2 * r * std::cos(a), r * std::sin(a));
    }
    case DenseShape::kLobedLeaf: {
      // A leaf with seven marginal lobes and a pointed apex at a = 0.
      const double r = 1.0 + 0.5 * std::exp(-8.0 * (1.0 - std::cos(a))) + 0.08 * std::cos(7 * a) +
                       0.15 * std::cos(a);
      return Vec2(1.6 * r * std::cos(a), 0.8 * r * std::sin(a));
    }
    case DenseShape::kWing: {
      // Elongated, asymmetric, like an insect wing outline.
      const double r =
          1.0 + 0.12 * std::cos(a + 0.5) + 0.06 * std::sin(2 * a) + 0.03 * std::cos(4 * a + 0.2);
      return Vec2(3.0 * r * std::cos(a), 0.7 * r * std::sin(a) + 0.15 * std::cos(2 * a));
    }
    case DenseShape::kFiveLobes: {
      // Five lobes, their tips 0.4 % apart in radius: near-symmetric under a 72° rotation.
      const double r = 1.0 + 0.35 * std::cos(5 * a) + 0.003 * std::cos(a) * (1.0 + std::cos(5 * a));
      return Vec2(r * std::cos(a), r * std::sin(a));
    }
  }
  return Vec2::Zero();
}

// A dense input (m points) of `shape` moved by T: the point k sits at curve parameter
// φ(u) = start + u + warp·sin(2πu), u = k/m (non-uniform in arc length for warp != 0).
ClosedCurve dense_curve(DenseShape shape, int m, const Similarity& T = {}, double start = 0.0,
                        double warp = 0.0) {
  ClosedCurve c;
  c.points.resize(m, 2);
  for (int k = 0; k < m; ++k) {
    const double u = static_cast<double>(k) / m;
    c.points.row(k) =
        T.apply(dense_point(shape, start + u + warp * std::sin(2.0 * M_PI * u))).transpose();
  }
  return c;
}

// Mean correspondence error in source sample spacings against the known similarity: source
// sample i must map to T(p_i); target points are taken on the target's outline.
double mean_correspondence_error(const RegistrationResult& r, const SrvfCurve& a,
                                 const SrvfCurve& b, const Similarity& T) {
  const int n = a.size();
  const double h = a.length / n;
  const Eigen::VectorXd u = r.correspondence_at_samples();
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 back = T.inverse(point_at_arc_parameter(b.outline, u[i]));
    sum += (back - a.original.points.row(i).transpose()).norm() / h;
  }
  return sum / n;
}

}  // namespace

// [slow]: three N = 200 pairs per registrar, full_dp among them (≈ 5–13 s on a shared machine).
TEST_CASE("every registrar: dense similar copies register to d < 1e-3 at N=200",
          "[registrar][slow]") {
  // Two samplings of the same smooth closed curve (2,500–3,000 input points), the target
  // sampled non-uniformly from another start point and moved by a similarity: the exact answer
  // is d = 0 at a start offset that is not a whole sample of the N-gon, so the continuous start
  // point (docs/registration.md) is what brings the distance below the discretisation floor.
  const auto& reg = builtin_registries().registrars;
  const int n = 200;
  const Similarity T{2.2, 3.5, Vec2(40.0, -7.0)};
  struct Case {
    DenseShape shape;
    const char* name;
    double start;
  };
  const Case cases[] = {{DenseShape::kBlob, "blob", 0.3137},
                        {DenseShape::kLobedLeaf, "lobed leaf", 0.6071},
                        {DenseShape::kWing, "wing", 0.1249}};
  for (const std::string& name : reg.names()) {
    SECTION(name) {
      const auto r = reg.create(name);
      for (const Case& c : cases) {
        INFO(c.name);
        const SrvfCurve a = prepare_srvf_curve(dense_curve(c.shape, 2500), n);
        const SrvfCurve b = prepare_srvf_curve(dense_curve(c.shape, 3000, T, c.start, 0.05), n);
        const auto res = r->register_pair(a, b);
        check_result_contract(res, a, b);
        INFO("distance " << res.distance << " shift " << res.shift << " rotation " << res.rotation);
        CHECK(res.distance < 1e-3);
        CHECK(std::abs(std::remainder(res.rotation + T.alpha, 2 * M_PI)) < 1e-2);
        CHECK(mean_correspondence_error(res, a, b, T) < 0.1);
      }
    }
  }
}

TEST_CASE("every registrar: a near-symmetric five-lobed shape is not matched lobe-swapped",
          "[registrar]") {
  // The outline matched to itself started one lobe further on: a rotation by 72° maps every
  // lobe onto its neighbour at a small but non-zero distance (tip radii differ by 0.4 %), the true
  // match (rotation 0) has d ≈ 0 but its start offset is not a whole sample.
  const auto& reg = builtin_registries().registrars;
  const int n = 200;
  const SrvfCurve a = prepare_srvf_curve(dense_curve(DenseShape::kFiveLobes, 2500), n);
  const SrvfCurve b =
      prepare_srvf_curve(dense_curve(DenseShape::kFiveLobes, 3000, {}, 0.2 + 0.0013, 0.04), n);
  for (const std::string& name : reg.names()) {
    SECTION(name) {
      const auto res = reg.create(name)->register_pair(a, b);
      check_result_contract(res, a, b);
      INFO("distance " << res.distance << " rotation " << res.rotation);
      CHECK(std::abs(std::remainder(res.rotation, 2 * M_PI)) < 1e-2);  // not ±72°
      CHECK(res.distance < 1e-3);
      CHECK(mean_correspondence_error(res, a, b, {}) < 0.1);
    }
  }
}

TEST_CASE("every registrar: self-registration gives distance 0 and gamma = id", "[registrar]") {
  const auto& reg = builtin_registries().registrars;
  REQUIRE(!reg.names().empty());
  const SrvfCurve a = prepare_srvf_curve(make_curve(0), 100);
  for (const std::string& name : reg.names()) {
    SECTION(name) {
      const auto r = reg.create(name)->register_pair(a, a);
      check_result_contract(r, a, a);
      CHECK(r.distance < 1e-6);
      CHECK(r.shift_samples == 0);
      CHECK(std::abs(std::remainder(r.shift, 1.0)) < 1e-9);
      CHECK(std::abs(r.rotation) < 1e-6);
      for (int i = 0; i <= 100; ++i) CHECK(std::abs(r.gamma[i] - i / 100.0) < 1e-9);
    }
  }
}

TEST_CASE("every registrar: start shifts in every quarter are found and returned", "[registrar]") {
  // Catches: shift not returned, rotation dropped, DP on the unshifted curve, a quarter of the
  // shifts searched. The target is the source's own arc-length polygon rolled by k samples and
  // moved by a similarity, so the exact answer is seed k, θ = -α, γ = id, distance 0.
  const auto& reg = builtin_registries().registrars;
  const int n = 100;
  const SrvfCurve a = prepare_srvf_curve(make_curve(0), n);
  const Similarity T{0.4, 2.0, Vec2(5.0, 1.0)};
  for (const std::string& name : reg.names()) {
    SECTION(name) {
      const auto r = reg.create(name);
      for (int k : {10, 37, 62, 88}) {
        INFO("start shift " << k << " samples");
        const SrvfCurve b = rolled(a, k, T);
        const auto res = r->register_pair(a, b);
        check_result_contract(res, a, b);
        CHECK(res.distance < 1e-5);
        // Source sample i is target sample i - k: u(t) = t - k/N (mod 1).
        CHECK(std::abs(std::remainder(res.shift - static_cast<double>(n - k) / n, 1.0)) < 1e-6);
        CHECK(std::abs(std::remainder(res.rotation + T.alpha, 2 * M_PI)) < 1e-5);
        CHECK(correspondence_error(res, a, b, T) < 1e-3);
      }
    }
  }
}

TEST_CASE("every registrar: a known similarity, start shift and warp are recovered at N=200",
          "[registrar]") {
  // Catches a dropped rotation (the angle is checked) and a dropped shift (correspondence).
  const auto& reg = builtin_registries().registrars;
  const Similarity T{2.2, 3.5, Vec2(40.0, -7.0)};
  const SrvfCurve a = prepare_srvf_curve(make_curve(0), 200);
  const SrvfCurve b = prepare_srvf_curve(make_curve(0, T, 0.537, 0.06), 200);
  for (const std::string& name : reg.names()) {
    SECTION(name) {
      const auto r = reg.create(name)->register_pair(a, b);
      check_result_contract(r, a, b);
      INFO("distance " << r.distance << " rotation " << r.rotation << " shift " << r.shift
                       << " error " << correspondence_error(r, a, b, T));
      CHECK(r.distance < 5e-2);
      CHECK(std::abs(std::remainder(r.rotation + T.alpha, 2 * M_PI)) < 2e-2);
      const Vec2 rotated = r.rotation_matrix * Vec2(1.0, 0.0);
      CHECK(std::abs(std::atan2(rotated.y(), rotated.x()) - r.rotation) < 1e-12);
      CHECK(correspondence_error(r, a, b, T) < 1.0);
    }
  }
}

TEST_CASE("every registrar: invariance to start point, rotation, scale and translation",
          "[registrar]") {
  const auto& reg = builtin_registries().registrars;
  const int n = 100;
  const SrvfCurve a = prepare_srvf_curve(make_curve(0), n);
  const SrvfCurve b = prepare_srvf_curve(make_curve(1, {}, 0.2, 0.05), n);
  const Similarity T{-1.1, 0.02, Vec2(-3.0, 9.0)};
  const SrvfCurve a_sim = prepare_srvf_curve(make_curve(0, T), n);
  const SrvfCurve b_sim = prepare_srvf_curve(make_curve(1, T, 0.2, 0.05), n);
  for (const std::string& name : reg.names()) {
    SECTION(name) {
      const auto r = reg.create(name);
      const auto base = r->register_pair(a, b);
      check_result_contract(base, a, b);
      CHECK(base.distance > 0.05);  // genuinely different shapes
      // Similarity of either input: the same problem up to rounding.
      CHECK(std::abs(r->register_pair(a_sim, b).distance - base.distance) < 1e-5);
      CHECK(std::abs(r->register_pair(a, b_sim).distance - base.distance) < 1e-5);
      // Start point of the target: exactly the same problem with the seed moved by k.
      const auto rt = r->register_pair(a, rolled(b, 37));
      check_result_contract(rt, a, rolled(b, 37));
      CHECK(std::abs(rt.distance - base.distance) < 1e-4);
      // Start point of the source: the grid is anchored elsewhere; equal to discretisation.
      const auto rs = r->register_pair(rolled(a, 61), b);
      CHECK(std::abs(rs.distance - base.distance) < 5e-3);
    }
  }
}

TEST_CASE("every registrar: bad inputs are clear InputErrors", "[registrar]") {
  const auto& reg = builtin_registries().registrars;
  const SrvfCurve a = prepare_srvf_curve(make_curve(0), 64);
  const SrvfCurve b = prepare_srvf_curve(make_curve(1), 80);
  SrvfCurve tiny;
  tiny.q = Points2::Ones(10, 2);
  tiny.q_complex.assign(10, Complex(1.0, 1.0));
  for (const std::string& name : reg.names()) {
    SECTION(name) {
      const auto r = reg.create(name);
      CHECK_THROWS_WITH(r->register_pair(a, b), Catch::Contains("same number of samples") &&
                                                    Catch::Contains("64") && Catch::Contains("80"));
      CHECK_THROWS_AS(r->register_pair(a, b), InputError);
      CHECK_THROWS_WITH(r->register_pair(tiny, tiny), Catch::Contains("at least 16"));
      CHECK_THROWS_AS(r->register_pair(tiny, tiny), InputError);
    }
  }
}
