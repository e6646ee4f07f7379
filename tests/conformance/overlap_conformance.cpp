// Conformance suite for overlap correctors (paper §3.1, overlap correction; docs/qc.md):
// every registered corrector runs a problem whose first (harmonic) map folds; it must end with
// 0 flipped faces, or report the soft-landmark fallback with its residuals, or (`none`) report
// the honest flipped count. A corrector that untangles must keep every constraint exactly.
// Every corrector's μ-update (OverlapCorrector::strategy) must keep the contract of
// interfaces/correction_strategy.h.
#include <catch2/catch.hpp>

#include <limits>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/primitives.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

struct Problem {
  TriMesh mesh;
  MapConstraints constraints;
};

// Unit disk, identity boundary; landmark A at (0.2, 0) is pulled to (0.75, 0) across landmark
// B at (0.5, 0), which is held at (0.45, 0.02): the μ = 0 map folds around B.
Problem folding_problem(int rings) {
  Problem p;
  p.mesh = disk_mesh(rings);
  const int a = nearest_vertex(p.mesh, Vec2(0.2, 0.0));
  const int b = nearest_vertex(p.mesh, Vec2(0.5, 0.0));
  p.mesh.landmark_vertices = {a, b};
  auto& c = p.constraints;
  c.boundary_vertices = p.mesh.boundary_loop;
  c.boundary_targets.resize(static_cast<Eigen::Index>(c.boundary_vertices.size()), 2);
  for (size_t k = 0; k < c.boundary_vertices.size(); ++k)
    c.boundary_targets.row(static_cast<Eigen::Index>(k)) =
        p.mesh.vertices.row(c.boundary_vertices[k]);
  c.landmark_vertices = p.mesh.landmark_vertices;
  c.landmark_targets.resize(2, 2);
  c.landmark_targets << 0.75, 0.0, 0.45, 0.02;
  return p;
}

}  // namespace

TEST_CASE("every overlap corrector handles a folding harmonic map honestly", "[overlap]") {
  const Registries& reg = builtin_registries();
  REQUIRE(reg.overlap_correctors.contains("truncate_smooth"));
  REQUIRE(reg.overlap_correctors.contains("none"));
  const Problem p = folding_problem(10);
  for (const std::string& solver_name : reg.beltrami_solvers.names()) {
    auto solver = reg.beltrami_solvers.create(solver_name);
    for (const std::string& name : reg.overlap_correctors.names()) {
      DYNAMIC_SECTION(name << " on " << solver_name) {
        auto corrector = reg.overlap_correctors.create(name);
        LbsSystems systems(p.mesh, *solver, p.constraints.boundary_vertices,
                           p.constraints.landmark_vertices);
        const MapResult r = corrector->correct(p.constraints, systems);
        INFO(r.message);
        REQUIRE(r.log.size() >= 1);
        CHECK(r.log[0].iteration == 0);
        CHECK(r.log[0].flipped_faces > 0);  // the problem does fold
        REQUIRE(r.mapped.rows() == p.mesh.n_vertices());
        REQUIRE(r.mu.size() == p.mesh.n_faces());
        CHECK(r.flipped_faces == beltrami_stats(beltrami_coefficient(p.mesh, r.mapped)).flipped);
        CHECK(r.landmark_residuals.size() == 2);
        CHECK(r.boundary_in_order);
        if (name == "none") {
          CHECK(r.branch == "none");
          CHECK(r.flipped_faces == r.log[0].flipped_faces);
          CHECK(r.status == Status::kNoConvergence);
          CHECK(!r.bijective());
          CHECK(r.landmark_residuals.maxCoeff() < 1e-12);
        } else if (r.branch == "corrected" || r.branch == "untangled") {
          CHECK(r.flipped_faces == 0);
          CHECK(r.status == Status::kSuccess);
          CHECK(r.bijective());
          CHECK(r.landmark_residuals.maxCoeff() < 1e-12);  // hard landmarks kept
          // The log has the μ = 0 solve, every re-solve and (untangled) the untangled map.
          CHECK(r.iterations == static_cast<int>(r.log.size()) - (r.branch == "untangled" ? 2 : 1));
        } else {
          CHECK(r.branch == "fallback_soft_landmarks");
          CHECK(r.status == Status::kFallback);
          CHECK(r.landmark_residuals.allFinite());
          CHECK(r.landmark_residuals.maxCoeff() > 0.0);
          CHECK(r.iterations >= 1);
          CHECK(r.iterations <= 100);
        }
        // The log records the flipped count after every iteration.
        CHECK(r.log.back().flipped_faces == r.flipped_faces);
      }
    }
  }
}

TEST_CASE("correctors stop at once when the harmonic map has no overlap", "[overlap]") {
  const Registries& reg = builtin_registries();
  Problem p = folding_problem(6);
  p.constraints.landmark_targets << 0.25, 0.05, 0.5, 0.0;  // gentle: no fold
  auto solver = reg.beltrami_solvers.create("lbs_cholmod");
  for (const std::string& name : reg.overlap_correctors.names()) {
    LbsSystems systems(p.mesh, *solver, p.constraints.boundary_vertices,
                       p.constraints.landmark_vertices);
    const MapResult r = reg.overlap_correctors.create(name)->correct(p.constraints, systems);
    CHECK(r.branch == "no_overlap");
    CHECK(r.iterations == 0);
    CHECK(r.log.size() == 1);
    CHECK(r.bijective());
    CHECK(r.status == Status::kSuccess);
    CHECK(r.mean_abs_mu > 0.0);
  }
}

TEST_CASE("correctors reject constraints that do not match the systems", "[overlap]") {
  const Registries& reg = builtin_registries();
  const Problem p = folding_problem(5);
  auto solver = reg.beltrami_solvers.create("lbs_cholmod");
  LbsSystems systems(p.mesh, *solver, p.constraints.boundary_vertices, {});
  auto corrector = reg.overlap_correctors.create("truncate_smooth");
  CHECK_THROWS_WITH(corrector->correct(p.constraints, systems), Catch::Contains("vertex sets"));
  MapConstraints short_targets = p.constraints;
  short_targets.landmark_vertices.clear();
  short_targets.landmark_targets.resize(0, 2);
  short_targets.boundary_targets.conservativeResize(3, 2);
  CHECK_THROWS_WITH(corrector->correct(short_targets, systems),
                    Catch::Contains("boundary targets"));
}

TEST_CASE("a mapped boundary out of order is reported", "[overlap]") {
  const Registries& reg = builtin_registries();
  Problem p = folding_problem(5);
  auto& bt = p.constraints.boundary_targets;
  bt.row(3).swap(bt.row(9));  // two boundary targets exchanged
  auto solver = reg.beltrami_solvers.create("lbs_cholmod");
  LbsSystems systems(p.mesh, *solver, p.constraints.boundary_vertices,
                     p.constraints.landmark_vertices);
  const MapResult r = reg.overlap_correctors.create("none")->correct(p.constraints, systems);
  CHECK(!r.boundary_in_order);
  CHECK(!r.bijective());
}

TEST_CASE("every corrector's mu-update keeps the strategy contract", "[overlap]") {
  const Registries& reg = builtin_registries();
  const Problem p = folding_problem(8);
  const Eigen::Index nf = p.mesh.n_faces();
  auto solver = reg.beltrami_solvers.create("lbs_cholmod");
  LbsSystems systems(p.mesh, *solver, p.constraints.boundary_vertices,
                     p.constraints.landmark_vertices);
  MapResult harmonic;  // the μ = 0 map, which folds
  const BeltramiField zero = BeltramiField::Zero(nf);
  REQUIRE(systems.hard().solve(zero, stacked_targets(p.constraints), harmonic.mapped) ==
          Status::kSuccess);
  summarize_map(p.constraints, systems, harmonic);
  REQUIRE(harmonic.flipped_faces > 0);
  // The same map with one degenerate face (a measured μ can be non-finite) and a μ of an
  // earlier solve with |μ| < 1 everywhere.
  BeltramiField degenerate = harmonic.mu;
  degenerate[0] = Complex(std::numeric_limits<double>::infinity(), 0.0);
  const BeltramiField earlier = BeltramiField::Constant(nf, Complex(0.3, 0.4));
  for (const std::string& name : reg.overlap_correctors.names()) {
    DYNAMIC_SECTION(name) {
      auto corrector = reg.overlap_correctors.create(name);
      const CorrectionStrategy* strategy = corrector->strategy();
      if (!strategy) continue;  // a corrector with a loop of its own
      for (const bool fallback : {false, true})
        for (const BeltramiField* mu : {&harmonic.mu, &degenerate}) {
          const CorrectionState s{p.mesh, harmonic.mapped, *mu, earlier, harmonic.flipped_faces,
                                  2,      fallback};
          BeltramiField first, second;
          const bool proposed = strategy->propose(s, first);
          CHECK(strategy->propose(s, second) == proposed);  // no state between calls
          if (!proposed) continue;
          REQUIRE(first.size() == nf);
          CHECK(first.allFinite());
          CHECK(first.cwiseAbs().maxCoeff() < 1.0);
          CHECK(first == second);
        }
    }
  }
}
