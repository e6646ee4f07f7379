// DP kernel (docs/method.md §3.3): exact segment weights, brute-force optimality, known warp
// recovery.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>

#include "fdaqc/curve/dp.h"
#include "fdaqc/curve/warp.h"

using namespace fdaqc;

namespace {

// Gram matrix G_kl = Re(conj(z1_k) z2_l) (θ = 0, seed 0), row-major float.
std::vector<float> gram(const std::vector<Complex>& z1, const std::vector<Complex>& z2) {
  const int n = static_cast<int>(z1.size());
  std::vector<float> g(n * n);
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l)
      g[k * n + l] = static_cast<float>((std::conj(z1[k]) * z2[l]).real());
  return g;
}

std::vector<Complex> random_cells(int n, std::mt19937& rng) {
  std::normal_distribution<double> d(0.0, 1.0);
  std::vector<Complex> z(n);
  for (auto& v : z) v = Complex(d(rng), d(rng));
  return z;
}

}  // namespace

TEST_CASE("DP step set and tap weights", "[curve]") {
  const DpKernel k7(7);
  CHECK(k7.steps().size() == 35u);
  CHECK(DpKernel(4).steps().size() == 11u);
  for (const DpStep& s : k7.steps()) {
    REQUIRE(s.n_taps == s.a + s.b - 1);
    double sum = 0.0;
    for (int p = 0; p < s.n_taps; ++p) sum += k7.taps()[s.first_tap + p].w;
    CHECK(sum == Approx(std::sqrt(double(s.a) * s.b)).epsilon(1e-6));
  }
  CHECK_THROWS(DpKernel(0));
}

TEST_CASE("DP equals brute force over all monotone lattice paths", "[curve]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 6 + trial % 3;
    const int m = 2 + trial % 2;
    const auto z1 = random_cells(n, rng), z2 = random_cells(n, rng);
    const auto g = gram(z1, z2);
    const DpKernel kernel(m);
    const WarpEvaluator eval(z1, z2);
    DpWorkspace ws;
    DpPath path;
    REQUIRE(kernel.solve(g.data(), n, n, nullptr, ws, path));
    const double dp_value = eval.inner_product(path_to_gamma(path, n), 0.0, 0.0);
    CHECK(path.score / n == Approx(dp_value).margin(1e-5));
    // Brute force: every path made of the kernel's steps, scored exactly in double.
    double best = -1e300;
    DpPath cur;
    std::function<void(int, int)> rec = [&](int i, int j) {
      cur.i.push_back(i);
      cur.j.push_back(j);
      if (i == n && j == n) {
        best = std::max(best, eval.inner_product(path_to_gamma(cur, n), 0.0, 0.0));
      } else {
        for (const DpStep& s : kernel.steps())
          if (i + s.a <= n && j + s.b <= n) rec(i + s.a, j + s.b);
      }
      cur.i.pop_back();
      cur.j.pop_back();
    };
    rec(0, 0);
    CHECK(dp_value == Approx(best).margin(1e-5));
  }
}

TEST_CASE("DP recovers a known piecewise-linear warp exactly", "[curve]") {
  // Path of steps (a,b); cells of segment m: source u_m, target u_m·sqrt(a/b), so that
  // (q2∘γ)sqrt(γ') = q1 exactly and γ is the unique maximiser (Cauchy–Schwarz).
  const std::vector<std::pair<int, int>> steps = {{1, 2}, {2, 1}, {1, 3}, {3, 2}, {1, 1},
                                                  {2, 3}, {4, 1}, {1, 2}, {3, 4}, {2, 1},
                                                  {1, 1}, {5, 3}, {1, 4}, {2, 1}};
  int n = 0, nt = 0;
  for (auto [a, b] : steps) n += a, nt += b;
  REQUIRE(n == nt);
  std::mt19937 rng(3);
  std::normal_distribution<double> d(0.0, 1.0);
  std::vector<Complex> z1, z2;
  DpPath truth;
  truth.i = {0};
  truth.j = {0};
  for (auto [a, b] : steps) {
    const Complex u(d(rng), d(rng));
    for (int k = 0; k < a; ++k) z1.push_back(u);
    for (int k = 0; k < b; ++k) z2.push_back(u * std::sqrt(double(a) / b));
    truth.i.push_back(truth.i.back() + a);
    truth.j.push_back(truth.j.back() + b);
  }
  const auto g = gram(z1, z2);
  const DpKernel kernel(7);
  DpWorkspace ws;
  DpPath path;
  REQUIRE(kernel.solve(g.data(), n, n, nullptr, ws, path));
  CHECK(path.i == truth.i);
  CHECK(path.j == truth.j);
  const WarpEvaluator eval(z1, z2);
  double norm1 = 0.0;
  for (auto& v : z1) norm1 += std::norm(v);
  CHECK(eval.inner_product(path_to_gamma(path, n), 0.0, 0.0) == Approx(norm1 / n).epsilon(1e-12));
  // The band variant around the true warp finds it too.
  const DpBand band = band_around(path_to_gamma(truth, n), 0, 2);
  DpPath banded;
  REQUIRE(kernel.solve(g.data(), n, n, &band, ws, banded));
  CHECK(banded.i == truth.i);
}

TEST_CASE("band DP never beats the full DP and matches it with a wide band", "[curve]") {
  std::mt19937 rng(11);
  const int n = 40;
  const auto z1 = random_cells(n, rng), z2 = random_cells(n, rng);
  const auto g = gram(z1, z2);
  const DpKernel kernel(5);
  DpWorkspace ws;
  DpPath full, narrow, wide;
  REQUIRE(kernel.solve(g.data(), n, n, nullptr, ws, full));
  Eigen::VectorXd id = Eigen::VectorXd::LinSpaced(n + 1, 0.0, 1.0);
  const DpBand nb = band_around(id, 0, 3);
  REQUIRE(kernel.solve(g.data(), n, n, &nb, ws, narrow));
  CHECK(narrow.score <= full.score + 1e-5f);
  const DpBand wb = band_around(id, 0, n);
  REQUIRE(kernel.solve(g.data(), n, n, &wb, ws, wide));
  CHECK(wide.i == full.i);
  CHECK(wide.j == full.j);
  for (std::size_t m = 0; m < narrow.i.size(); ++m) {
    CHECK(narrow.j[m] >= nb.lo[narrow.i[m]]);
    CHECK(narrow.j[m] <= nb.hi[narrow.i[m]]);
  }
}

TEST_CASE("WarpEvaluator gradient matches finite differences", "[curve]") {
  std::mt19937 rng(5);
  const int n = 24;
  const auto z1 = random_cells(n, rng), z2 = random_cells(n, rng);
  const WarpEvaluator eval(z1, z2);
  Eigen::VectorXd g(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    g[i] = t + 0.03 * std::sin(2 * M_PI * t) + 0.0031 * std::sin(6 * M_PI * t);
  }
  const double m = 0.1234, th = 0.3;
  double dth, dm;
  Eigen::VectorXd dg;
  const double f = eval.inner_product_and_gradient(g, m, th, dth, dm, dg);
  CHECK(f == Approx(eval.inner_product(g, m, th)).epsilon(1e-12));
  const double h = 1e-7;
  CHECK(dth ==
        Approx((eval.inner_product(g, m, th + h) - eval.inner_product(g, m, th - h)) / (2 * h))
            .epsilon(1e-5));
  CHECK(dm ==
        Approx((eval.inner_product(g, m + h, th) - eval.inner_product(g, m - h, th)) / (2 * h))
            .epsilon(1e-4));
  for (int i = 1; i < n; i += 5) {
    Eigen::VectorXd gp = g, gm = g;
    gp[i] += h;
    gm[i] -= h;
    CHECK(dg[i] == Approx((eval.inner_product(gp, m, th) - eval.inner_product(gm, m, th)) / (2 * h))
                       .epsilon(1e-4)
                       .margin(1e-7));
  }
}

TEST_CASE("every DP kernel build (generic, AVX2, AVX-512) chooses the same path", "[curve]") {
  // Same per-cell operation order in every build (dp.cpp): AVX2 and AVX-512 (both with FMA)
  // give bitwise equal scores; the generic SSE2 build rounds without FMA, so its score agrees
  // to float precision. Paths must agree (random data has no near-ties), on the full grid and
  // in a strip, for step sets whose taps straddle vector blocks.
  std::mt19937 rng(21);
  for (int n : {37, 100, 203}) {
    const auto z1 = random_cells(n, rng), z2 = random_cells(n, rng);
    const auto g = gram(z1, z2);
    for (int m : {3, 7, 10}) {
      const DpKernel ref(m, DpIsa::kGeneric);
      DpWorkspace ws;
      DpPath full_ref, strip_ref;
      REQUIRE(ref.solve(g.data(), n, n, nullptr, ws, full_ref));
      Eigen::VectorXd g0(n + 1);
      for (int i = 0; i <= n; ++i) g0[i] = std::pow(double(i) / n, 1.2);
      const DpBand band = band_around(g0, 0, 6);
      REQUIRE(ref.solve(g.data(), n, n, &band, ws, strip_ref));
      DpPath full_avx2, strip_avx2;
      for (DpIsa isa : {DpIsa::kAvx2, DpIsa::kAvx512}) {
        if (!DpKernel::isa_available(isa)) continue;
        INFO("N = " << n << ", M = " << m << ", " << DpKernel::isa_name(isa));
        const DpKernel k(m, isa);
        DpWorkspace w;
        DpPath full, strip;
        REQUIRE(k.solve(g.data(), n, n, nullptr, w, full));
        CHECK(full.i == full_ref.i);
        CHECK(full.j == full_ref.j);
        CHECK(full.score == Approx(full_ref.score).epsilon(1e-6));
        REQUIRE(k.solve(g.data(), n, n, &band, w, strip));
        if (isa == DpIsa::kAvx2) {
          full_avx2 = full;
          strip_avx2 = strip;
        } else if (!full_avx2.i.empty()) {
          CHECK(full.score == full_avx2.score);
          CHECK(strip.score == strip_avx2.score);
        }
        CHECK(strip.i == strip_ref.i);
        CHECK(strip.j == strip_ref.j);
        CHECK(strip.score == Approx(strip_ref.score).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("strip DP reads only the Gram entries band_gram_columns names", "[curve]") {
  // The registrars refresh only those entries before a strip DP (the others hold values of an
  // earlier seed): fill everything else with large finite garbage and the path must not change.
  std::mt19937 rng(8);
  const int n = 120;
  const auto z1 = random_cells(n, rng), z2 = random_cells(n, rng);
  const auto g = gram(z1, z2);
  Eigen::VectorXd g0(n + 1);
  for (int i = 0; i <= n; ++i) g0[i] = double(i) / n + 0.05 * std::sin(2 * M_PI * i / n);
  const DpBand band = band_around(g0, 3, 8);
  const DpKernel kernel(7);
  DpWorkspace ws;
  DpPath clean, dirty;
  REQUIRE(kernel.solve(g.data(), n, n, &band, ws, clean));
  kernel.prepare(n, ws);
  std::uniform_real_distribution<float> junk(50.0f, 100.0f);
  for (int k = 0; k < n; ++k) {
    int first = 0, last = 0;
    kernel.band_gram_columns(band, n, k, first, last);
    float* row = ws.gram_row(k);
    for (int l = 0; l < n; ++l) row[l] = (l >= first && l < last) ? g[k * n + l] : junk(rng);
  }
  REQUIRE(kernel.solve_prepared(n, &band, ws, dirty));
  CHECK(dirty.i == clean.i);
  CHECK(dirty.j == clean.j);
  CHECK(dirty.score == clean.score);
}

TEST_CASE("DP rejects non-monotone bands and unprepared workspaces", "[curve]") {
  const int n = 20;
  std::vector<float> g(n * n, 1.0f);
  const DpKernel kernel(4);
  DpWorkspace ws;
  DpPath path;
  DpBand band = band_around(Eigen::VectorXd::LinSpaced(n + 1, 0.0, 1.0), 0, 3);
  band.lo[10] = band.lo[11] + 1;
  CHECK_THROWS_WITH(kernel.solve(g.data(), n, n, &band, ws, path),
                    Catch::Contains("non-decreasing") && Catch::Contains("row 11"));
  DpWorkspace fresh;
  CHECK_THROWS_WITH(kernel.solve_prepared(n, nullptr, fresh, path),
                    Catch::Contains("not prepared"));
}
