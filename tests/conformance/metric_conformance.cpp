// Conformance suite: every registered metric goes through the same checks (docs/method.md §7,
// interfaces/metric.h) on a hand-built PairOutcome.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "fdaqc/core/errors.h"
#include "fdaqc/qc/beltrami.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;
using Catch::Matchers::Contains;

namespace {

// A unit square split into two CCW triangles, mapped to itself.
struct Fixture {
  Specimen source, target;
  TriMesh mesh;
  RegistrationResult registration;
  MapResult map;
  Fixture() {
    source.id = "src";
    target.id = "tgt";
    mesh.vertices.resize(4, 2);
    mesh.vertices << 0, 0, 1, 0, 1, 1, 0, 1;
    mesh.faces.resize(2, 3);
    mesh.faces << 0, 1, 2, 0, 2, 3;
    mesh.boundary_loop = {0, 1, 2, 3};
    registration.n_samples = 4;
    registration.distance = 0.0;
    registration.inner_product = 1.0;
    map.mapped = mesh.vertices;
    map.mu = BeltramiField::Zero(2);
    map.landmark_residuals = Eigen::VectorXd::Zero(0);
    map.branch = "no_overlap";
  }
  PairOutcome pair() const { return {source, target, mesh, registration, map}; }
};

}  // namespace

TEST_CASE("every metric passes the conformance suite", "[metric]") {
  const auto& reg = builtin_registries().metrics;
  for (const char* expected :
       {"d_fda", "d_qc", "teichmuller_sup", "teichmuller_mean", "landmark_residual"})
    REQUIRE(reg.contains(expected));
  for (const auto& name : reg.names()) {
    SECTION(name) {
      const auto m = reg.create(name);
      Fixture f;
      // Identity map: μ = 0, distance 0, no residual → 0.
      CHECK(m->evaluate(f.pair()) == 0.0);
      f.map.landmark_residuals = Eigen::VectorXd::Zero(3);
      CHECK(m->evaluate(f.pair()) == 0.0);
      // A generic pair: finite and ≥ 0.
      f.registration.distance = 0.3;
      f.map.mu << Complex(0.1, 0.0), Complex(0.0, 0.2);
      f.map.landmark_residuals = Eigen::Vector3d(0.5, 0.1, 0.3);
      const double v = m->evaluate(f.pair());
      CHECK(std::isfinite(v));
      CHECK(v >= 0.0);
      // NaN everywhere: a SolverError or a finite value ≥ 0 (d_qc counts a non-finite μ as a
      // flip, |μ| = 1), never a NaN result.
      const double nan = std::numeric_limits<double>::quiet_NaN();
      f.registration.distance = nan;
      f.map.mu[1] = Complex(nan, 0.0);
      f.map.landmark_residuals[2] = nan;
      try {
        const double w = m->evaluate(f.pair());
        CHECK(std::isfinite(w));
        CHECK(w >= 0.0);
      } catch (const SolverError&) {
        SUCCEED("refused with SolverError");
      }
    }
  }
}

TEST_CASE("metric values on a hand-built pair", "[metric]") {
  const auto& reg = builtin_registries().metrics;
  Fixture f;
  f.registration.distance = 0.3;
  f.map.mu << Complex(0.1, 0.0), Complex(0.0, 0.2);  // |μ| = 0.1, 0.2
  f.map.mean_abs_mu = 99.0;  // stale summary: d_qc must recompute from map.mu
  f.map.landmark_residuals = Eigen::Vector3d(0.5, 0.1, 0.3);
  const PairOutcome p = f.pair();
  CHECK(reg.create("d_fda")->evaluate(p) == 0.3);
  CHECK(reg.create("d_qc")->evaluate(p) == Approx(0.15));
  // ½ log((1+0.2)/(1-0.2)) = ½ log 1.5; ½ log((1+0.15)/(1-0.15)).
  CHECK(reg.create("teichmuller_sup")->evaluate(p) == Approx(0.5 * std::log(1.5)));
  CHECK(reg.create("teichmuller_mean")->evaluate(p) == Approx(0.5 * std::log(1.15 / 0.85)));
  CHECK(reg.create("landmark_residual")->evaluate(p) == Approx(0.5));
  YAML::Node mean(YAML::NodeType::Map);
  mean["reduce"] = "mean";
  CHECK(reg.create("landmark_residual", mean)->evaluate(p) == Approx(0.3));
  YAML::Node bad(YAML::NodeType::Map);
  bad["reduce"] = "median";
  CHECK_THROWS_AS(reg.create("landmark_residual", bad), ConfigError);

  // A flipped face (|μ| ≥ 1): K is infinite → SolverError naming the face.
  f.map.mu[1] = Complex(1.2, 0.0);
  CHECK_THROWS_WITH(reg.create("teichmuller_sup")->evaluate(f.pair()),
                    Contains("face 1") && Contains(">= 1"));
  CHECK_THROWS_AS(reg.create("teichmuller_mean")->evaluate(f.pair()), SolverError);
  // d_QC has one definition: a flipped face counts with its |μ|, as in map.mean_abs_mu.
  CHECK(reg.create("d_qc")->evaluate(f.pair()) == Approx(0.65));
  CHECK(reg.create("d_qc")->evaluate(f.pair()) == fdaqc::d_qc(f.map.mu));
  f.map.mu[0] = Complex(std::numeric_limits<double>::infinity(), 0.0);
  CHECK(reg.create("d_qc")->evaluate(f.pair()) == Approx((1.0 + 1.2) / 2.0));
  f.map.mu[0] = Complex(0.1, 0.0);
  // One μ per face of the source mesh.
  f.map.mu = BeltramiField::Zero(3);
  CHECK_THROWS_WITH(reg.create("d_qc")->evaluate(f.pair()), Contains("3 Beltrami values for 2"));
  f.registration.distance = -0.1;
  CHECK_THROWS_WITH(reg.create("d_fda")->evaluate(f.pair()), Contains("d_fda"));
}
