// The QC boundary condition at a refined correspondence lands on the target's original outline,
// not on the chords of its N-sample polygon (fdaqc/pipeline/map_pair.h, boundary_targets).
#include <catch2/catch.hpp>
#include <cmath>

#include "fdaqc/curve/srvf.h"
#include "fdaqc/pipeline/map_pair.h"

TEST_CASE("boundary targets between samples lie on the dense original outline",
          "[pipeline][boundary_targets]") {
  // A circle of radius 2 given by 3,600 vertices, prepared at N = 16: half-way between two
  // samples the 16-gon's chord is 2·cos(π/16) = 1.96 from the centre; the outline is 2.
  const int m = 3600, n = 16;
  const double radius = 2.0;
  fdaqc::ClosedCurve circle;
  circle.points.resize(m, 2);
  for (int k = 0; k < m; ++k)
    circle.points.row(k) << radius * std::cos(2.0 * M_PI * k / m),
        radius * std::sin(2.0 * M_PI * k / m);
  const fdaqc::SrvfCurve target = fdaqc::prepare_srvf_curve(circle, n);

  fdaqc::RegistrationResult r;
  r.n_samples = n;
  r.gamma = Eigen::VectorXd::LinSpaced(n + 1, 0.0, 1.0);
  SECTION("a half-sample start point") {
    r.shift = 0.5 / n;
    const fdaqc::Points2 p = fdaqc::boundary_targets(r, target);
    REQUIRE(p.rows() == n);
    for (int i = 0; i < n; ++i) {
      const double u = (i + 0.5) / n;  // the correspondence of source sample i
      INFO("sample " << i);
      // On the 3,600-gon: within its own chord sag 2·(1 − cos(π/3600)) ≈ 7.6e-7 of the circle.
      CHECK(std::abs(p.row(i).norm() - radius) < 1e-6);
      const double angle = std::atan2(p(i, 1), p(i, 0));
      CHECK(std::abs(std::remainder(angle - 2.0 * M_PI * u, 2.0 * M_PI)) < 1e-6);
    }
  }
  SECTION("whole samples are the target's own samples") {
    r.shift = 3.0 / n;
    const fdaqc::Points2 p = fdaqc::boundary_targets(r, target);
    for (int i = 0; i < n; ++i)
      CHECK((p.row(i) - target.original.points.row((i + 3) % n)).norm() < 1e-12);
  }
}
