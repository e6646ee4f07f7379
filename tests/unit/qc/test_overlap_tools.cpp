// Laplacian smoothing of μ (qc/beltrami_updates.h) and local untangling (qc/untangle.h):
// properties with known answers on the unit-disk mesh.
#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/mesh/primitives.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/overlap_correction.h"

using namespace fdaqc;

namespace {

int non_positive_faces(const TriMesh& m, const Points2& p) {
  const Eigen::VectorXd a = signed_face_areas(p, m.faces);
  return static_cast<int>((a.array() <= 0.0).count());
}

std::vector<int> interior_ring(const TriMesh& m, int v) {
  std::vector<int> ring;
  for (Eigen::Index t = 0; t < m.n_faces(); ++t)
    for (int k = 0; k < 3; ++k)
      if (m.faces(t, k) == v)
        for (int j = 1; j < 3; ++j) ring.push_back(m.faces(t, (k + j) % 3));
  std::sort(ring.begin(), ring.end());
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  return ring;
}

}  // namespace

TEST_CASE("Laplacian smoothing of mu keeps constants and spreads a spike", "[qc][overlap]") {
  const TriMesh m = disk_mesh(8);
  const Eigen::Index nf = m.n_faces();
  BeltramiField out;

  const BeltramiField constant = BeltramiField::Constant(nf, Complex(0.3, -0.2));
  smooth_beltrami_laplacian(m, constant, 5, out);
  CHECK((out - constant).cwiseAbs().maxCoeff() < 1e-14);

  // One face at |μ| = 0.95 in a conformal field: the spike is lowered and shared with its
  // neighbours, |μ| never exceeds the input maximum, and the argument is kept where only the
  // spike contributes.
  BeltramiField spike = BeltramiField::Zero(nf);
  const Eigen::Index hot = nf / 2;
  spike[hot] = Complex(0.0, 0.95);
  smooth_beltrami_laplacian(m, spike, 1, out);
  CHECK(out.cwiseAbs().maxCoeff() <= 0.95);
  CHECK(std::abs(out[hot]) < 0.95);
  CHECK(std::abs(out[hot]) > 0.0);
  CHECK(std::arg(out[hot]) == Approx(std::arg(spike[hot])));
  int touched = 0;
  for (Eigen::Index t = 0; t < nf; ++t) touched += std::abs(out[t]) > 0.0 ? 1 : 0;
  CHECK(touched > 3);  // the neighbours share it
  // More passes spread it further and lower the peak more.
  BeltramiField more;
  smooth_beltrami_laplacian(m, spike, 4, more);
  CHECK(more.cwiseAbs().maxCoeff() < out.cwiseAbs().maxCoeff());

  // Zero passes copy; bad input is refused.
  smooth_beltrami_laplacian(m, spike, 0, out);
  CHECK(out == spike);
  CHECK_THROWS_AS(smooth_beltrami_laplacian(m, spike, -1, out), InputError);
  CHECK_THROWS_WITH(smooth_beltrami_laplacian(m, BeltramiField::Zero(nf - 1), 1, out),
                    Catch::Contains("faces"));
  BeltramiField nan = spike;
  nan[0] = Complex(std::nan(""), 0.0);
  CHECK_THROWS_WITH(smooth_beltrami_laplacian(m, nan, 1, out), Catch::Contains("not finite"));
}

TEST_CASE("untangling repairs folded interior vertices and never moves fixed ones",
          "[qc][overlap]") {
  const TriMesh m = disk_mesh(8);
  const std::vector<int>& fixed = m.boundary_loop;
  REQUIRE(non_positive_faces(m, m.vertices) == 0);

  SECTION("one vertex pushed across its ring") {
    Points2 p = m.vertices;
    const int v = nearest_vertex(m, Vec2(0.3, 0.1));
    const std::vector<int> ring = interior_ring(m, v);
    // Far past a neighbour: several faces of its star fold.
    const Vec2 nb = m.vertices.row(ring.front()).transpose();
    p.row(v) =
        (m.vertices.row(v).transpose() + 2.5 * (nb - m.vertices.row(v).transpose())).transpose();
    REQUIRE(non_positive_faces(m, p) > 0);
    const Points2 before = p;
    CHECK(untangle_flipped_faces(m, fixed, 50, p) == 0);
    CHECK(non_positive_faces(m, p) == 0);
    for (int b : fixed) CHECK(p.row(b) == before.row(b));
    CHECK(beltrami_stats(beltrami_coefficient(m, p)).flipped == 0);
  }

  SECTION("a fold next to the boundary, with a fixed interior landmark") {
    Points2 p = m.vertices;
    // Interior vertices just inside the boundary near angle 0 are pushed outside the disk,
    // across the boundary edges: the faces between them and the boundary fold.
    std::vector<int> moved;
    for (Eigen::Index v = 0; v < m.n_vertices(); ++v) {
      const Vec2 x = m.vertices.row(v).transpose();
      const bool on_boundary =
          std::find(fixed.begin(), fixed.end(), static_cast<int>(v)) != fixed.end();
      if (!on_boundary && x.norm() > 0.8 && std::abs(std::atan2(x.y(), x.x())) < 0.4)
        moved.push_back(static_cast<int>(v));
    }
    REQUIRE(!moved.empty());
    for (int v : moved) p.row(v) *= 1.3;
    const int landmark = nearest_vertex(m, Vec2(0.5, 0.0));
    std::vector<int> all_fixed = fixed;
    all_fixed.push_back(landmark);
    REQUIRE(non_positive_faces(m, p) > 0);
    const Points2 before = p;
    CHECK(untangle_flipped_faces(m, all_fixed, 50, p) == 0);
    for (int b : all_fixed) CHECK(p.row(b) == before.row(b));
    // Every vertex ends inside the disk again.
    CHECK(p.rowwise().norm().maxCoeff() <= 1.0 + 1e-12);
  }

  SECTION("a map without folds is left alone, and sizes are checked") {
    Points2 p = m.vertices;
    CHECK(untangle_flipped_faces(m, fixed, 50, p) == 0);
    CHECK(p == m.vertices);
    Points2 wrong(3, 2);
    CHECK_THROWS_AS(untangle_flipped_faces(m, fixed, 5, wrong), InputError);
  }
}
