// All-shift rigid table (docs/method.md §3.4) against brute-force rotation fits.
#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/curve/rigid.h"
#include "fdaqc/curve/srvf.h"

using namespace fdaqc;

namespace {
ClosedCurve shape(int n, double p) {
  ClosedCurve c;
  c.points.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const double r = 1.0 + 0.25 * std::cos(3 * a + p) + 0.1 * std::sin(2 * a);
    c.points.row(i) << r * std::cos(a), 0.7 * r * std::sin(a);
  }
  return c;
}
}  // namespace

TEST_CASE("rigid shift table equals a brute-force rotation fit at every shift", "[curve]") {
  const SrvfCurve a = prepare_srvf_curve(shape(300, 0.0), 60);
  const SrvfCurve b = prepare_srvf_curve(shape(300, 0.8), 60);
  const RigidShiftTable t = rigid_shift_table(a, b);
  const RigidShiftTable d = rigid_shift_table_direct(a.q_complex, b.q_complex);
  const int n = a.size();
  REQUIRE(t.size() == n);
  for (int s = 0; s < n; ++s) {
    CHECK(t.score[s] == Approx(d.score[s]).margin(1e-12));
    // Brute force: <q1, R_θ q2^(s)> on a fine θ grid, then the closed form must be ≥ all.
    auto value = [&](double th) {
      const Complex r = std::polar(1.0, th);
      double v = 0.0;
      for (int k = 0; k < n; ++k)
        v += (std::conj(a.q_complex[k]) * r * b.q_complex[(k + s) % n]).real();
      return v / n;
    };
    double best = -1e9;
    for (int k = 0; k < 720; ++k) best = std::max(best, value(2 * M_PI * k / 720));
    CHECK(value(t.theta[s]) == Approx(t.score[s]).margin(1e-12));
    CHECK(t.score[s] >= best - 1e-12);
    CHECK(t.score[s] - best < 1e-4);
  }
}

TEST_CASE("rigid table recovers a known rotation and start shift", "[curve]") {
  const SrvfCurve a = prepare_srvf_curve(shape(64, 0.3), 64);
  SrvfCurve b = a;
  const int shift = 17;
  const double alpha = 0.9;  // target = R_alpha · source rolled by `shift`
  for (int i = 0; i < 64; ++i) {
    b.q_complex[(i + shift) % 64] = std::polar(1.0, alpha) * a.q_complex[i];
  }
  for (int i = 0; i < 64; ++i) b.q.row(i) << b.q_complex[i].real(), b.q_complex[i].imag();
  const RigidShiftTable d = rigid_shift_table_direct(a.q_complex, b.q_complex);
  CHECK(d.best() == shift);
  CHECK(std::remainder(d.theta[shift] + alpha, 2 * M_PI) == Approx(0.0).margin(1e-12));
  CHECK(d.score[shift] == Approx(1.0).epsilon(1e-12));
}
