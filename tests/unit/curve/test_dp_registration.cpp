// DpPairSolver (docs/method.md §3.4–3.5): the coarse level used for coarse-to-fine seed ranking.
#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/dp_registration.h"
#include "fdaqc/curve/srvf.h"

using namespace fdaqc;

namespace {

ClosedCurve blob(int n_points) {
  ClosedCurve c;
  c.points.resize(n_points, 2);
  for (int k = 0; k < n_points; ++k) {
    const double a = 2.0 * M_PI * k / n_points;
    const double r = 1.0 + 0.3 * std::cos(3 * a) + 0.15 * std::sin(2 * a + 0.4);
    c.points.row(k) << 1.3 * r * std::cos(a), r * std::sin(a);
  }
  return c;
}

// The prepared shape's samples rolled by k (no resampling, so the SRVF cells are rolled).
SrvfCurve rolled(const SrvfCurve& s, int k) {
  ClosedCurve c;
  c.points.resize(s.size(), 2);
  for (int i = 0; i < s.size(); ++i) c.points.row(i) = s.original.points.row((i + k) % s.size());
  return srvf_curve_from_samples(c);
}

}  // namespace

TEST_CASE("coarse DP at full resolution is the fine DP with its refit", "[curve]") {
  const SrvfCurve a = prepare_srvf_curve(blob(500), 80);
  const SrvfCurve b = rolled(prepare_srvf_curve(blob(347), 80), 13);
  const DpKernel kernel(7);
  DpPairSolver solver(a, b, kernel);
  solver.set_coarse(80);  // blocks of one cell: the projection is the identity
  for (int seed : {0, 29, 67}) {
    const double theta = solver.rigid().theta[seed];
    const SeedCandidate coarse = solver.solve_coarse(seed, theta);
    const SeedCandidate fine = solver.solve_seed(seed, theta, 1);
    CHECK(coarse.seed == fine.seed);
    CHECK(coarse.score == Approx(fine.score).epsilon(1e-12));
    CHECK(std::abs(std::remainder(coarse.theta - fine.theta, 2 * M_PI)) < 1e-9);
    REQUIRE(coarse.gamma.size() == fine.gamma.size());
    CHECK((coarse.gamma - fine.gamma).cwiseAbs().maxCoeff() < 1e-15);
  }
}

TEST_CASE("coarse DP of a curve rolled by whole blocks finds the identity", "[curve]") {
  // Rolled by 2·7 samples at N = 120 and seen at N/2: at seed N-14 the coarse target cells are
  // exactly the coarse source cells, so the optimum (Cauchy–Schwarz) is γ = id, θ = 0, and the
  // score is the coarse norm Σ|z1c|²/Nc (< 1: the projection shortens q).
  const int n = 120;
  const SrvfCurve a = prepare_srvf_curve(blob(700), n);
  const SrvfCurve b = rolled(a, 14);
  const DpKernel kernel(7);
  DpPairSolver solver(a, b, kernel);
  solver.set_coarse(n / 2);
  double norm = 0.0;
  for (int c = 0; c < n / 2; ++c)
    norm += std::norm(0.5 * (a.q_complex[2 * c] + a.q_complex[2 * c + 1]));
  norm /= n / 2;
  const SeedCandidate c = solver.solve_coarse(n - 14, 0.0);
  CHECK(c.score == Approx(norm).epsilon(1e-6));
  CHECK(norm < 1.0);
  CHECK(std::abs(c.theta) < 1e-6);
  for (int i = 0; i <= n; ++i) CHECK(c.gamma[i] == Approx(double(i) / n).margin(1e-12));
  // A wrong seed scores lower.
  CHECK(solver.solve_coarse(44, solver.rigid().theta[44]).score < c.score - 1e-3);
  CHECK_THROWS_AS(solver.set_coarse(1), InputError);
  CHECK_THROWS_AS(solver.set_coarse(n + 1), InputError);
  DpPairSolver fresh(a, b, kernel);
  CHECK_THROWS_WITH(fresh.solve_coarse(0, 0.0), Catch::Contains("set_coarse"));
}
