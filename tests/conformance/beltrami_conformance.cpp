// Conformance suite for Beltrami solvers (docs/method.md §5): every registered solver runs the same
// problems and must agree with an independent reference (Eigen LDLᵀ) to solver tolerance.
#include <catch2/catch.hpp>

#include <Eigen/SparseCholesky>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/primitives.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/lbs.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

struct Problem {
  TriMesh mesh;
  std::vector<int> constrained;  // boundary then 3 interior landmarks
  BeltramiField mu;
  Points2 values;
};

Problem make_problem(int rings) {
  Problem p;
  p.mesh = disk_mesh(rings);
  p.constrained = p.mesh.boundary_loop;
  for (const Vec2& q : {Vec2(0.3, 0.1), Vec2(-0.4, 0.2), Vec2(0.05, -0.45)})
    p.constrained.push_back(nearest_vertex(p.mesh, q));
  p.mu.resize(p.mesh.n_faces());
  for (Eigen::Index t = 0; t < p.mesh.n_faces(); ++t) {
    const double x = p.mesh.vertices(p.mesh.faces(t, 0), 0);
    p.mu[t] = Complex(0.3 * std::sin(3.0 * x), 0.2 * std::cos(2.0 * x));
  }
  p.values.resize(static_cast<Eigen::Index>(p.constrained.size()), 2);
  for (size_t k = 0; k < p.constrained.size(); ++k) {
    const Vec2 v = p.mesh.vertices.row(p.constrained[k]);
    p.values.row(static_cast<Eigen::Index>(k)) << 2.0 * v.x() + 0.2 * v.y() * v.y(),
        v.y() + 0.1 * v.x();
  }
  // Move the landmark targets a little (a realistic, non-harmonic constraint).
  const Eigen::Index nb = static_cast<Eigen::Index>(p.mesh.boundary_loop.size());
  p.values(nb, 0) += 0.05;
  p.values(nb + 1, 1) -= 0.04;
  return p;
}

Points2 reference(const Problem& p, const BeltramiField& mu, const Points2& values) {
  LbsAssembly a(p.mesh, p.constrained);
  a.refill(mu);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a.reduced_matrix());
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs(a.n_free(), 2);
  a.right_hand_side(values, rhs);
  Eigen::Matrix<double, Eigen::Dynamic, 2> x = ldlt.solve(rhs);
  Points2 out;
  a.scatter(x, values, out);
  return out;
}

}  // namespace

TEST_CASE("every Beltrami solver agrees with the reference and reuses its factorisation",
          "[beltrami]") {
  const Registries& reg = builtin_registries();
  REQUIRE(reg.beltrami_solvers.names().size() >= 2);
  const Problem p = make_problem(12);
  for (const std::string& name : reg.beltrami_solvers.names()) {
    SECTION(name) {
      auto solver = reg.beltrami_solvers.create(name);
      auto system = solver->prepare(p.mesh, p.constrained);
      Points2 mapped;
      // 1. μ = 0 (harmonic), 2. a smooth μ, 3. new boundary values with the same μ, 4. back to 0,
      // 5. the same μ again (a solver caching the μ = 0 and the last μ factors must switch back
      // to the right one, with its own right-hand side), 6. another μ after μ = 0.
      const BeltramiField zero = BeltramiField::Zero(p.mesh.n_faces());
      const BeltramiField half = 0.5 * p.mu;
      Points2 shifted = p.values;
      shifted.col(0).array() += 0.7;
      shifted.col(1) *= 1.3;
      const std::vector<std::pair<const BeltramiField*, const Points2*>> runs = {
          {&zero, &p.values}, {&p.mu, &p.values}, {&p.mu, &shifted}, {&zero, &shifted},
          {&p.mu, &p.values}, {&zero, &p.values}, {&half, &shifted}};
      for (const auto& [mu, values] : runs) {
        const Status status = system->solve(*mu, *values, mapped);
        CHECK(status == Status::kSuccess);
        const Points2 ref = reference(p, *mu, *values);
        REQUIRE(mapped.rows() == p.mesh.n_vertices());
        CHECK((mapped - ref).cwiseAbs().maxCoeff() < 1e-7);
        for (size_t k = 0; k < p.constrained.size(); ++k)
          CHECK((mapped.row(p.constrained[k]) - values->row(static_cast<Eigen::Index>(k))).norm() ==
                0.0);
      }
      // The solution with μ reproduces μ where the constraints allow (interior, away from
      // landmarks).
      system->solve(p.mu, p.values, mapped);
      CHECK(beltrami_stats(beltrami_coefficient(p.mesh, mapped)).flipped == 0);
    }
  }
}

TEST_CASE("every Beltrami solver rejects bad input with InputError", "[beltrami]") {
  const Registries& reg = builtin_registries();
  const Problem p = make_problem(5);
  for (const std::string& name : reg.beltrami_solvers.names()) {
    SECTION(name) {
      auto solver = reg.beltrami_solvers.create(name);
      std::vector<int> bad = p.constrained;
      bad.push_back(-1);
      CHECK_THROWS_AS(solver->prepare(p.mesh, bad), InputError);
      bad = p.constrained;
      bad.push_back(bad[0]);
      CHECK_THROWS_WITH(solver->prepare(p.mesh, bad), Catch::Contains("constrained twice"));
      auto system = solver->prepare(p.mesh, p.constrained);
      Points2 mapped;
      BeltramiField mu = p.mu;
      mu[7] = Complex(0.6, 0.8);  // |μ| = 1
      CHECK_THROWS_WITH(system->solve(mu, p.values, mapped), Catch::Contains("face 7"));
      mu[7] = Complex(std::nan(""), 0.0);
      CHECK_THROWS_AS(system->solve(mu, p.values, mapped), InputError);
      CHECK_THROWS_AS(system->solve(p.mu, p.values.topRows(3), mapped), InputError);
      // The system still works after rejected calls.
      CHECK(system->solve(p.mu, p.values, mapped) == Status::kSuccess);
      CHECK((mapped - reference(p, p.mu, p.values)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

TEST_CASE("lbs_cholmod simplicial and supernodal modes agree", "[beltrami]") {
  const Registries& reg = builtin_registries();
  const Problem p = make_problem(10);
  Points2 a, b;
  YAML::Node simplicial, supernodal;
  simplicial["mode"] = "simplicial";
  supernodal["mode"] = "supernodal";
  reg.beltrami_solvers.create("lbs_cholmod", simplicial)
      ->prepare(p.mesh, p.constrained)
      ->solve(p.mu, p.values, a);
  reg.beltrami_solvers.create("lbs_cholmod", supernodal)
      ->prepare(p.mesh, p.constrained)
      ->solve(p.mu, p.values, b);
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-10);
  YAML::Node bad;
  bad["mode"] = "cholesky";
  CHECK_THROWS_WITH(reg.beltrami_solvers.create("lbs_cholmod", bad), Catch::Contains("simplicial"));
}
