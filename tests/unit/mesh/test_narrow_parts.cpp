// Narrow parts of an outline get free vertices along their middle (plugins/meshers/
// mesher_common.h, narrow_part_seeds; docs/qc.md "Meshing"): without them a neck narrower than
// the target edge is one triangle across and its free vertices neighbour only the outline.
#include <catch2/catch.hpp>

#include <set>

#include <yaml-cpp/yaml.h>

#include "fdaqc/core/closed_curve.h"
#include "plugins/meshers/mesher_common.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

// A 4 x 4 square with a 4-long, 0.25-wide neck on its right side (y in [1.875, 2.125]), sampled
// every ≈ 0.2 along the outline (CCW).
Points2 square_with_neck() {
  const std::vector<Vec2> corners = {{0, 0},     {4, 0},     {4, 1.875}, {8, 1.875},
                                     {8, 2.125}, {4, 2.125}, {4, 4},     {0, 4}};
  std::vector<Vec2> pts;
  for (size_t k = 0; k < corners.size(); ++k) {
    const Vec2 a = corners[k], b = corners[(k + 1) % corners.size()];
    const int steps = std::max(1, static_cast<int>(std::round((b - a).norm() / 0.2)));
    for (int s = 0; s < steps; ++s) pts.push_back(a + (b - a) * (static_cast<double>(s) / steps));
  }
  Points2 p(static_cast<Eigen::Index>(pts.size()), 2);
  for (size_t k = 0; k < pts.size(); ++k) p.row(static_cast<Eigen::Index>(k)) = pts[k];
  return p;
}

bool in_neck(const Vec2& p) { return p.x() > 4.3 && p.x() < 7.7; }

// Free vertices (index ≥ n_boundary) inside the neck whose neighbours are all outline samples.
int free_vertices_without_free_neighbour(const TriMesh& m) {
  const auto nb = static_cast<int>(m.boundary_loop.size());
  std::vector<std::set<int>> nbr(static_cast<size_t>(m.n_vertices()));
  for (Eigen::Index t = 0; t < m.n_faces(); ++t)
    for (int a = 0; a < 3; ++a)
      for (int b = 1; b < 3; ++b)
        nbr[static_cast<size_t>(m.faces(t, a))].insert(m.faces(t, (a + b) % 3));
  int n = 0;
  for (Eigen::Index v = nb; v < m.n_vertices(); ++v) {
    bool free_neighbour = false;
    for (int u : nbr[static_cast<size_t>(v)]) free_neighbour = free_neighbour || u >= nb;
    n += !free_neighbour;
  }
  return n;
}

// Faces of the neck with all three corners on the outline.
int neck_faces_on_outline(const TriMesh& m) {
  const auto nb = static_cast<int>(m.boundary_loop.size());
  int n = 0;
  for (Eigen::Index t = 0; t < m.n_faces(); ++t) {
    const Vec2 c = (m.vertices.row(m.faces(t, 0)) + m.vertices.row(m.faces(t, 1)) +
                    m.vertices.row(m.faces(t, 2))) /
                   3.0;
    n += in_neck(c) && m.faces(t, 0) < nb && m.faces(t, 1) < nb && m.faces(t, 2) < nb;
  }
  return n;
}

}  // namespace

TEST_CASE("narrow_part_seeds puts points along the middle of a neck and nowhere else",
          "[mesh][narrow]") {
  const Points2 outline = square_with_neck();
  const Points2 seeds = meshing::narrow_part_seeds(outline, Points2(0, 2), 0.2, 1.5);
  REQUIRE(seeds.rows() > 0);
  for (Eigen::Index k = 0; k < seeds.rows(); ++k) {
    INFO(seeds.row(k));
    CHECK(seeds(k, 0) >= 4.0);                       // in the neck ...
    CHECK(seeds(k, 1) == Approx(2.0).margin(1e-9));  // ... on its middle line
  }
  // Along its 4-long middle, at least 0.5·h apart: between 4 / 0.2 / 2 and 4 / 0.1 + 1 points.
  CHECK(seeds.rows() >= 10);
  CHECK(seeds.rows() <= 41);
  CHECK(meshing::narrow_part_seeds(outline, Points2(0, 2), 0.2, 0.0).rows() == 0);
  // A neck wider than narrow_width·h gets none.
  CHECK(meshing::narrow_part_seeds(outline, Points2(0, 2), 0.2, 1.2).rows() == 0);
}

TEST_CASE("with narrow_width the meshers make a neck two triangles across", "[mesh][narrow]") {
  ClosedCurve c;
  c.points = square_with_neck();
  for (const char* type : {"distmesh", "cgal_delaunay"}) {
    DYNAMIC_SECTION(type) {
      const auto narrow = builtin_registries().meshers.create(type);  // default 1.5
      const TriMesh n = narrow->mesh(c, Points2(0, 2)).mesh;
      // Every seed of the neck is a vertex of the mesh, and the neck is at least two triangles
      // across: no face of it has its three corners on the outline and every free vertex has
      // a free neighbour (a chain along the middle).
      const double h = meshing::mean_edge_length(c.points);
      const Points2 seeds = meshing::narrow_part_seeds(c.points, Points2(0, 2), h, 1.5);
      REQUIRE(seeds.rows() >= 10);
      for (Eigen::Index k = 0; k < seeds.rows(); ++k) {
        double nearest = 1e300;
        for (Eigen::Index v = 0; v < n.n_vertices(); ++v)
          nearest = std::min(nearest, (n.vertices.row(v) - seeds.row(k)).norm());
        CHECK(nearest == 0.0);
      }
      CHECK(neck_faces_on_outline(n) == 0);
      CHECK(free_vertices_without_free_neighbour(n) == 0);
    }
  }
}

TEST_CASE("a shape without narrow parts gets the uniform mesh bit for bit", "[mesh][narrow]") {
  ClosedCurve c;
  c.points.resize(64, 2);
  for (int i = 0; i < 64; ++i)
    c.points.row(i) << std::cos(2 * M_PI * i / 64), 0.6 * std::sin(2 * M_PI * i / 64);
  for (const char* type : {"distmesh", "cgal_delaunay"}) {
    const auto uniform = builtin_registries().meshers.create(type, YAML::Load("{narrow_width: 0}"));
    const auto narrow = builtin_registries().meshers.create(type);
    const TriMesh u = uniform->mesh(c, Points2(0, 2)).mesh;
    const TriMesh n = narrow->mesh(c, Points2(0, 2)).mesh;
    CHECK(u.vertices == n.vertices);
    CHECK(u.faces == n.faces);
  }
}
