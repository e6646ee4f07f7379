#include <catch2/catch.hpp>

#include "fdaqc/analysis/permanova.h"
#include "fdaqc/core/errors.h"

using namespace fdaqc;
using namespace fdaqc::analysis;
using Catch::Matchers::Contains;

// Hand case: groups {0,1}, {2,3}; d(0,1) = d(2,3) = 1, every between-group pair 2.
// SS_T = (1/N) Σ_{i<j} d² = (1 + 1 + 4·4)/4 = 4.5; SS_W = (1/2)·1 + (1/2)·1 = 1;
// SS_A = 3.5; F = (3.5/1)/(1/2) = 7; R² = 3.5/4.5 = 7/9.
// The 3 distinct 2+2 groupings give F = 7 (observed), 0.25 and 0.25 (SS_W = 2 + 2 = 4,
// SS_A = 0.5, F = 0.5/2), so the exact permutation p = 1/3; 999 random permutations give
// p ≈ (1 + 333)/1000.
TEST_CASE("PERMANOVA on a hand-checkable case", "[analysis]") {
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(4, 4, 2.0);
  d.diagonal().setZero();
  d(0, 1) = d(1, 0) = d(2, 3) = d(3, 2) = 1.0;
  const std::vector<int> g{0, 0, 1, 1};
  const auto r = permanova(d, g);
  CHECK(r.ss_total == Approx(4.5));
  CHECK(r.ss_within == Approx(1.0));
  CHECK(r.ss_among == Approx(3.5));
  CHECK(r.pseudo_f == Approx(7.0));
  CHECK(r.r_squared == Approx(7.0 / 9.0));
  CHECK(r.n_groups == 2);
  CHECK(r.permutations == 999);
  CHECK(r.p_value > 0.28);
  CHECK(r.p_value < 0.39);
  // Reproducible by default; a different seed may change p but not F.
  CHECK(permanova(d, g).p_value == r.p_value);
  PermanovaOptions o;
  o.seed = 7;
  CHECK(permanova(d, g, o).pseudo_f == r.pseudo_f);
  o.permutations = 0;
  CHECK(permanova(d, g, o).p_value == 1.0);
}

TEST_CASE("PERMANOVA detects separated groups and checks input", "[analysis]") {
  // 3 groups of 5 on a line, well apart.
  const int n = 15;
  Eigen::MatrixXd d(n, n);
  std::vector<int> g(n);
  for (int i = 0; i < n; ++i) g[i] = i / 5;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      d(i, j) = std::abs((10.0 * g[i] + 0.1 * i) - (10.0 * g[j] + 0.1 * j));
  PermanovaOptions o;
  o.permutations = 199;
  const auto r = permanova(d, g, o);
  CHECK(r.p_value == Approx(1.0 / 200.0));
  CHECK(r.r_squared > 0.99);
  CHECK_THROWS_WITH(permanova(d, std::vector<int>(n, 0)), Contains("at least 2 groups"));
  CHECK_THROWS_AS(permanova(d, {0, 1}), InputError);
  Eigen::MatrixXd z = Eigen::MatrixXd::Constant(4, 4, 1.0);
  z.diagonal().setZero();
  z(0, 1) = z(1, 0) = z(2, 3) = z(3, 2) = 0.0;
  CHECK_THROWS_WITH(permanova(z, {0, 0, 1, 1}), Contains("pseudo-F is undefined"));
}
