// Curve basics (docs/method.md §1): resampling, the one SRVF model, closure projection,
// preparation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/fft.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/curve/srvf.h"

using namespace fdaqc;

namespace {

ClosedCurve regular_polygon(int n, double radius = 1.0, Vec2 center = Vec2::Zero()) {
  ClosedCurve c;
  c.points.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    c.points.row(i) << center.x() + radius * std::cos(a), center.y() + radius * std::sin(a);
  }
  return c;
}

// A smooth star-like blob, unevenly sampled (parameter warp), n points.
ClosedCurve blob(int n) {
  ClosedCurve c;
  c.points.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / n;
    const double a = 2.0 * M_PI * (u + 0.04 * std::sin(2.0 * M_PI * u));
    const double r = 1.0 + 0.3 * std::cos(3 * a) + 0.1 * std::sin(5 * a);
    c.points.row(i) << 2.0 * r * std::cos(a), r * std::sin(a);
  }
  return c;
}

}  // namespace

TEST_CASE("srvf of a circle has constant modulus and ||q||^2 = length", "[curve]") {
  const ClosedCurve c = regular_polygon(64, 2.5);
  const Points2 q = srvf(c);
  const double m0 = q.row(0).norm();
  for (int i = 0; i < q.rows(); ++i) CHECK(q.row(i).norm() == Approx(m0).epsilon(1e-12));
  CHECK(inner_product(q, q) == Approx(perimeter(c)).epsilon(1e-12));
}

TEST_CASE("reconstruct inverts srvf", "[curve]") {
  const ClosedCurve c = blob(120);
  const Points2 q = srvf(c);
  const ClosedCurve r = reconstruct(q, c.points.row(0).transpose());
  CHECK((r.points - c.points).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(closure_residual(q).norm() < 1e-13);  // a closed polygon has a closed SRVF
}

TEST_CASE("inner_product rejects size mismatch", "[curve]") {
  Points2 a = Points2::Ones(10, 2), b = Points2::Ones(11, 2);
  CHECK_THROWS_AS(inner_product(a, b), InputError);
}

TEST_CASE("project_to_closed closes a perturbed SRVF and is idempotent", "[curve]") {
  Points2 q = srvf(blob(100));
  for (int i = 0; i < q.rows(); ++i) q(i, 0) += 0.05 * std::sin(0.7 * i) + 0.02;
  REQUIRE(closure_residual(q).norm() > 1e-3);
  const int iters = project_to_closed(q, 1e-12);
  CHECK(iters > 0);
  CHECK(closure_residual(q).norm() < 1e-10);
  const Points2 before = q;
  CHECK(project_to_closed(q, 1e-12) == 0);
  CHECK((q - before).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("arc-length resampling keeps equally spaced polygons", "[curve]") {
  const ClosedCurve c = regular_polygon(50, 3.0, Vec2(1.0, -2.0));
  const ClosedCurve same = resample_arc_length(c, 50);
  CHECK(std::abs(perimeter(same) - perimeter(c)) < 1e-12);
  CHECK((same.points - c.points).cwiseAbs().maxCoeff() < 1e-12);
  const ClosedCurve dbl = resample_arc_length(c, 100);  // every vertex kept, edges halved
  CHECK(std::abs(perimeter(dbl) - perimeter(c)) < 1e-12);
  const ClosedCurve uneven = resample_arc_length(blob(400), 64);
  Eigen::VectorXd t = arc_parameters(uneven);
  for (int i = 1; i < 64; ++i) CHECK(t[i] - t[i - 1] == Approx(1.0 / 64).epsilon(0.05));
  CHECK_THROWS_AS(resample_arc_length(c, 2), InputError);
  CHECK((point_at_arc_parameter(c, 1.0) - c.points.row(0).transpose()).norm() < 1e-12);
}

TEST_CASE("prepare_srvf_curve normalises, orients CCW and caches the FFT", "[curve]") {
  ClosedCurve c = blob(300);
  reverse_keep_start(c);  // clockwise input
  c.points *= 7.0;
  const SrvfCurve s = prepare_srvf_curve(c, 128);
  CHECK(s.size() == 128);
  CHECK(signed_area(s.preshape) > 0.0);
  CHECK(perimeter(s.preshape) == Approx(1.0).epsilon(1e-12));
  CHECK(s.preshape.points.colwise().mean().norm() < 1e-12);
  CHECK(inner_product(s.q, s.q) == Approx(1.0).epsilon(1e-12));
  CHECK(s.length == Approx(perimeter(s.original)).epsilon(1e-12));
  REQUIRE(s.q_complex.size() == 128u);
  const std::vector<Complex> back = fft_inverse(s.q_fft);
  for (int i = 0; i < 128; ++i) CHECK(std::abs(back[i] - s.q_complex[i]) < 1e-12);
  CHECK_THROWS_AS(prepare_srvf_curve(c, 15), InputError);
  ClosedCurve line;
  line.points.resize(3, 2);
  line.points << 0, 0, 1, 1, 2, 2;
  CHECK_THROWS_AS(prepare_srvf_curve(line, 32), InputError);
}

TEST_CASE("ArcLengthSampler: the walked segment search gives the binary search's samples",
          "[srvf]") {
  // An irregular polygon with a repeated vertex (a zero-length edge): the sampler walks the
  // segments forward between wraps; every sample must be the one the per-sample upper bound
  // on the cumulative lengths gives, bit for bit.
  ClosedCurve c;
  const int m = 37;
  c.points.resize(m, 2);
  for (int i = 0; i < m; ++i) {
    const double a = 2.0 * M_PI * (i + 0.3 * std::sin(1.7 * i)) / m;
    const double r = 1.0 + 0.25 * std::cos(3.0 * a);
    c.points.row(i) << r * std::cos(a), r * std::sin(a);
  }
  c.points.row(11) = c.points.row(10);
  Eigen::VectorXd cum(m + 1);
  cum[0] = 0.0;
  for (int k = 0; k < m; ++k)
    cum[k + 1] = cum[k] + (c.points.row((k + 1) % m) - c.points.row(k)).norm();
  const ArcLengthSampler sampler(c);
  for (int n : {5, 64, 200}) {
    for (double offset : {0.0, 0.013, 0.5, 0.99997, -2.375, 7.25}) {
      const ClosedCurve s = sampler.sample(n, offset);
      double o = offset - std::floor(offset);
      for (int k = 0; k < n; ++k) {
        double t = o + static_cast<double>(k) / static_cast<double>(n);
        if (t >= 1.0) t -= 1.0;
        const double at = cum[m] * t;
        Eigen::Index h = std::upper_bound(cum.data(), cum.data() + m + 1, at) - cum.data() - 1;
        h = std::clamp<Eigen::Index>(h, 0, m - 1);
        const double len = cum[h + 1] - cum[h];
        const double f = len > 0.0 ? std::clamp((at - cum[h]) / len, 0.0, 1.0) : 0.0;
        const Eigen::RowVector2d p = (1.0 - f) * c.points.row(h) + f * c.points.row((h + 1) % m);
        INFO("n " << n << " offset " << offset << " sample " << k);
        CHECK(s.points(k, 0) == p(0));
        CHECK(s.points(k, 1) == p(1));
      }
    }
  }
  const ClosedCurve zero = sampler.sample(64, 0.0);
  CHECK((zero.points - resample_arc_length(c, 64).points).cwiseAbs().maxCoeff() < 1e-14);
}
