// Beltrami coefficient and LBS assembly (docs/method.md §5): properties with known answers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <numeric>

#include <Eigen/SparseCholesky>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/primitives.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/lbs.h"
#include "fdaqc/qc/overlap_correction.h"

using namespace fdaqc;

namespace {

Points2 apply(const TriMesh& m, const std::function<Complex(Complex)>& f) {
  Points2 out(m.n_vertices(), 2);
  for (Eigen::Index v = 0; v < m.n_vertices(); ++v) {
    const Complex w = f(Complex(m.vertices(v, 0), m.vertices(v, 1)));
    out.row(v) << w.real(), w.imag();
  }
  return out;
}

// Solves the reduced LBS system by Eigen's LDLᵀ (an independent reference for the plugins).
Points2 solve_reference(const TriMesh& m, const std::vector<int>& constrained,
                        const BeltramiField& mu, const Points2& values) {
  LbsAssembly a(m, constrained);
  a.refill(mu);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a.reduced_matrix());
  REQUIRE(ldlt.info() == Eigen::Success);
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs(a.n_free(), 2);
  a.right_hand_side(values, rhs);
  Eigen::Matrix<double, Eigen::Dynamic, 2> x = ldlt.solve(rhs);
  Points2 mapped;
  a.scatter(x, values, mapped);
  return mapped;
}

Points2 values_of(const Points2& mapped, const std::vector<int>& idx) {
  Points2 v(static_cast<Eigen::Index>(idx.size()), 2);
  for (size_t k = 0; k < idx.size(); ++k) v.row(static_cast<Eigen::Index>(k)) = mapped.row(idx[k]);
  return v;
}

}  // namespace

TEST_CASE("disk_mesh is a CCW disk with the outer ring as boundary", "[mesh]") {
  const TriMesh m = disk_mesh(5);
  CHECK(m.n_vertices() == 1 + 3 * 5 * 6);
  CHECK(m.n_faces() == 6 * 25);
  CHECK(signed_face_areas(m.vertices, m.faces).minCoeff() > 0.0);
  const auto loops = boundary_loops(static_cast<int>(m.n_vertices()), m.faces);
  REQUIRE(loops.size() == 1);
  CHECK(loops[0] == m.boundary_loop);
}

TEST_CASE("affine map has its constant Beltrami coefficient on every face", "[qc]") {
  const TriMesh m = disk_mesh(6);
  const Complex a(1.3, 0.4), b(0.2, -0.35), c(2.0, -1.0);
  const Points2 mapped = apply(m, [&](Complex z) { return a * z + b * std::conj(z) + c; });
  const BeltramiField mu = beltrami_coefficient(m, mapped);
  REQUIRE(mu.size() == m.n_faces());
  for (Eigen::Index t = 0; t < mu.size(); ++t) CHECK(std::abs(mu[t] - b / a) < 1e-12);
  const BeltramiStats s = beltrami_stats(mu);
  CHECK(s.flipped == 0);
  CHECK(s.mean_abs == Approx(std::abs(b / a)).epsilon(1e-12));
}

TEST_CASE("identity has mu = 0; a reflection gives |mu| > 1 on every face", "[qc]") {
  const TriMesh m = disk_mesh(4);
  const BeltramiField mu0 = beltrami_coefficient(m, m.vertices);
  CHECK(mu0.cwiseAbs().maxCoeff() < 1e-14);
  const Points2 flipped = apply(m, [](Complex z) { return 0.1 * z + std::conj(z); });
  const BeltramiField mu1 = beltrami_coefficient(m, flipped);
  CHECK(mu1.cwiseAbs().minCoeff() > 1.0);
  CHECK(beltrami_stats(mu1).flipped == m.n_faces());
  CHECK(signed_face_areas(flipped, m.faces).maxCoeff() < 0.0);
}

TEST_CASE("a degenerate image counts as a flip with |mu| := 1 in the mean", "[qc]") {
  const TriMesh m = disk_mesh(2);
  const Points2 collapsed = Points2::Zero(m.n_vertices(), 2);
  const BeltramiField mu = beltrami_coefficient(m, collapsed);
  const BeltramiStats s = beltrami_stats(mu);
  CHECK(s.flipped == m.n_faces());
  CHECK(s.mean_abs == Approx(1.0));
  CHECK(std::isfinite(s.max_abs));
}

TEST_CASE("one test |mu| >= 1 for counting and truncating", "[qc]") {
  BeltramiField mu(4);
  mu << Complex(0.5, 0.0), Complex(1.0, 0.0), Complex(0.0, 2.0),
      Complex(std::numeric_limits<double>::infinity(), 0.0);
  CHECK(beltrami_stats(mu).flipped == 3);
  BeltramiField t;
  truncate_beltrami(mu, 0.9, false, t);
  CHECK(t[0] == mu[0]);
  CHECK(std::abs(t[1] - Complex(0.9, 0.0)) < 1e-15);  // |μ| = 1 exactly is truncated too
  CHECK(std::abs(t[2] - Complex(0.0, 0.9)) < 1e-15);
  CHECK(t[3] == Complex(0.0, 0.0));
  CHECK(beltrami_stats(t).flipped == 0);
  BeltramiField s;
  truncate_beltrami(mu, 0.9, true, s);
  const double mean = (0.5 + 0.9 + 0.9) / 4.0;
  CHECK(std::abs(s[0]) == Approx(mean));
  CHECK(std::arg(s[2]) == Approx(std::arg(mu[2])));
  CHECK(s[3] == Complex(0.0, 0.0));
  CHECK_THROWS_AS(truncate_beltrami(mu, 1.0, true, s), InputError);
}

TEST_CASE("A_mu has det 1 and mu = 0 stiffness is the cotangent Laplacian", "[qc]") {
  for (const Complex mu : {Complex(0.0, 0.0), Complex(0.3, -0.4), Complex(-0.7, 0.1)}) {
    const BeltramiTensor t = beltrami_tensor(mu);
    CHECK(t.a1 * t.a3 - t.a2 * t.a2 == Approx(1.0).epsilon(1e-12));
  }
  const TriMesh m = disk_mesh(5);
  const Eigen::SparseMatrix<double> k = lbs_stiffness(m, BeltramiField::Zero(m.n_faces()));
  const Eigen::SparseMatrix<double> l = cotangent_laplacian(m);
  CHECK((Eigen::MatrixXd(k) - Eigen::MatrixXd(l)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((Eigen::MatrixXd(k) - Eigen::MatrixXd(k).transpose()).cwiseAbs().maxCoeff() < 1e-14);
  CHECK_THROWS_WITH(lbs_stiffness(m, BeltramiField::Constant(m.n_faces(), Complex(1.0, 0.0))),
                    Catch::Contains("|mu| must be < 1") && Catch::Contains("face 0"));
}

TEST_CASE("LBS reproduces affine maps exactly from their boundary values", "[qc]") {
  const TriMesh m = disk_mesh(6);
  const Complex a(1.1, 0.3), b(0.25, 0.1), c(-0.5, 2.0);
  // μ = 0: the harmonic map of affine boundary data with b = 0 (conformal) and any affine map
  // with its own constant μ.
  for (const Complex bb : {Complex(0.0, 0.0), b}) {
    const Points2 exact = apply(m, [&](Complex z) { return a * z + bb * std::conj(z) + c; });
    std::vector<int> constrained = m.boundary_loop;
    const BeltramiField mu = BeltramiField::Constant(m.n_faces(), bb / a);
    const Points2 mapped = solve_reference(m, constrained, mu, values_of(exact, constrained));
    CHECK((mapped - exact).cwiseAbs().maxCoeff() < 1e-10);
  }
  // A general affine map (b ≠ 0) is linear, hence also discretely harmonic: μ = 0 reproduces it.
  const Points2 exact = apply(m, [&](Complex z) { return a * z + b * std::conj(z) + c; });
  const Points2 harmonic = solve_reference(m, m.boundary_loop, BeltramiField::Zero(m.n_faces()),
                                           values_of(exact, m.boundary_loop));
  CHECK((harmonic - exact).cwiseAbs().maxCoeff() < 1e-10);
}

TEST_CASE("LBS driven by a smooth mu reproduces it, error shrinking under refinement", "[qc]") {
  // f(z) = z + c·z̄² has f_z = 1, f_z̄ = 2c·z̄, so μ(z) = 2c·z̄ (|μ| ≤ 0.3 on the unit disk).
  const Complex c(0.12, 0.09);
  auto f = [&](Complex z) { return z + c * std::conj(z) * std::conj(z); };
  double previous_mu_error = 1e9, previous_map_error = 1e9;
  for (const int rings : {4, 8, 16}) {
    const TriMesh m = disk_mesh(rings);
    BeltramiField mu(m.n_faces());
    for (Eigen::Index t = 0; t < m.n_faces(); ++t) {
      const Eigen::Vector2d g = (m.vertices.row(m.faces(t, 0)) + m.vertices.row(m.faces(t, 1)) +
                                 m.vertices.row(m.faces(t, 2))) /
                                3.0;
      mu[t] = 2.0 * c * std::conj(Complex(g.x(), g.y()));
    }
    const Points2 exact = apply(m, f);
    const Points2 mapped =
        solve_reference(m, m.boundary_loop, mu, values_of(exact, m.boundary_loop));
    const BeltramiField got = beltrami_coefficient(m, mapped);
    const double mu_error = (got - mu).cwiseAbs().mean();
    const double map_error = (mapped - exact).rowwise().norm().maxCoeff();
    INFO("rings " << rings << " mean |mu error| " << mu_error << " max map error " << map_error);
    CHECK(mu_error < 0.7 * previous_mu_error);
    CHECK(map_error < 0.5 * previous_map_error);
    previous_mu_error = mu_error;
    previous_map_error = map_error;
  }
  CHECK(previous_mu_error < 0.02);
  CHECK(previous_map_error < 1e-3);
}

TEST_CASE("LbsAssembly in a given free-vertex order holds the unpermuted upper triangle", "[qc]") {
  const TriMesh m = disk_mesh(6);
  const BeltramiField mu = BeltramiField::Constant(m.n_faces(), Complex(0.3, -0.2));
  LbsAssembly plain(m, m.boundary_loop);
  const auto n = static_cast<int>(plain.n_free());
  // A scrambling permutation: k -> (c k + 3) mod n with c coprime to n.
  int c = 7;
  while (std::gcd(c, n) != 1) ++c;
  std::vector<int> order(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) order[static_cast<size_t>(k)] = (c * k + 3) % n;
  LbsAssembly permuted(m, m.boundary_loop, order);
  plain.refill(mu);
  permuted.refill(mu);
  const Eigen::MatrixXd a = Eigen::MatrixXd(plain.reduced_matrix());
  const Eigen::MatrixXd b = Eigen::MatrixXd(permuted.reduced_matrix());
  bool rounding_asymmetric = false;
  for (int k = 0; k < n; ++k) {
    CHECK(permuted.free_vertices()[static_cast<size_t>(k)] ==
          plain.free_vertices()[static_cast<size_t>(order[static_cast<size_t>(k)])]);
    for (int l = 0; l < n; ++l) {
      const int i = std::min(order[static_cast<size_t>(k)], order[static_cast<size_t>(l)]);
      const int j = std::max(order[static_cast<size_t>(k)], order[static_cast<size_t>(l)]);
      CHECK(b(k, l) == a(i, j));  // exactly, in both triangles
      rounding_asymmetric = rounding_asymmetric || a(i, j) != a(j, i);
    }
  }
  INFO("the unpermuted matrix is symmetric to rounding only: " << rounding_asymmetric);
  // The coupling block and the right-hand side follow the rows.
  const Points2 g = Points2::Random(plain.n_constrained(), 2);
  Eigen::Matrix<double, Eigen::Dynamic, 2> ra(n, 2), rb(n, 2);
  plain.right_hand_side(g, ra);
  permuted.right_hand_side(g, rb);
  for (int k = 0; k < n; ++k) CHECK(rb.row(k) == ra.row(order[static_cast<size_t>(k)]));

  std::vector<int> bad = order;
  bad[0] = bad[1];
  CHECK_THROWS_WITH(LbsAssembly(m, m.boundary_loop, bad), Catch::Contains("permutation"));
  bad.pop_back();
  CHECK_THROWS_WITH(LbsAssembly(m, m.boundary_loop, bad), Catch::Contains("permutation"));
}

TEST_CASE("LbsAssembly refills values in place and rejects bad input", "[qc]") {
  const TriMesh m = disk_mesh(4);
  LbsAssembly a(m, m.boundary_loop);
  const double* values = a.reduced_matrix().valuePtr();
  const Eigen::Index nnz = a.reduced_matrix().nonZeros();
  a.refill(BeltramiField::Constant(m.n_faces(), Complex(0.2, 0.1)));
  CHECK(a.reduced_matrix().valuePtr() == values);
  CHECK(a.reduced_matrix().nonZeros() == nnz);
  const Eigen::SparseMatrix<double> full =
      lbs_stiffness(m, BeltramiField::Constant(m.n_faces(), Complex(0.2, 0.1)));
  const int v = a.free_vertices()[3];
  CHECK(a.reduced_matrix().coeff(3, 3) == Approx(full.coeff(v, v)));
  CHECK_THROWS_AS(a.refill(BeltramiField::Zero(m.n_faces() - 1)), InputError);
  std::vector<int> dup = m.boundary_loop;
  dup.push_back(dup.front());
  CHECK_THROWS_WITH(LbsAssembly(m, dup), Catch::Contains("constrained twice"));
  CHECK_THROWS_WITH(LbsAssembly(m, {0, 1, static_cast<int>(m.n_vertices())}),
                    Catch::Contains("outside"));
  CHECK_THROWS_WITH(LbsAssembly(m, {0, 1}), Catch::Contains("at least 3"));
}
