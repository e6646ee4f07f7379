// Faces whose three vertices are all fixed (outline samples, landmarks) are split by the meshers
// (plugins/meshers/mesher_common.h, docs/qc.md): the image of such a face is set by the Dirichlet
// data alone, so a fold there cannot be corrected by any Beltrami coefficient (docs/method.md §5).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "fdaqc/mesh/geometry.h"
#include "fdaqc/qc/beltrami.h"
#include "plugins/meshers/mesher_common.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3>;
constexpr double kPi = 3.14159265358979323846;

int count_pinned(const Faces& f, int n_fixed) {
  int n = 0;
  for (Eigen::Index t = 0; t < f.rows(); ++t)
    n += f(t, 0) < n_fixed && f(t, 1) < n_fixed && f(t, 2) < n_fixed;
  return n;
}

std::set<int> neighbours(const Faces& f, int v) {
  std::set<int> out;
  for (Eigen::Index t = 0; t < f.rows(); ++t)
    for (int a = 0; a < 3; ++a)
      if (f(t, a) == v) {
        out.insert(f(t, (a + 1) % 3));
        out.insert(f(t, (a + 2) % 3));
      }
  return out;
}

// Regular n-gon of radius 1 (CCW) followed by extra interior points.
Points2 polygon_with(int n, const std::vector<Vec2>& interior) {
  Points2 p(n + static_cast<int>(interior.size()), 2);
  for (int i = 0; i < n; ++i) p.row(i) << std::cos(2 * kPi * i / n), std::sin(2 * kPi * i / n);
  for (size_t k = 0; k < interior.size(); ++k)
    p.row(n + static_cast<Eigen::Index>(k)) = interior[k];
  return p;
}

void check_valid(const Points2& p, const Faces& f, int n_boundary, double area) {
  const Eigen::VectorXd a = signed_face_areas(p, f);
  CHECK(a.minCoeff() > 0.0);
  CHECK(a.sum() == Approx(area).epsilon(1e-12));
  const auto loops = boundary_loops(static_cast<int>(p.rows()), f);
  REQUIRE(loops.size() == 1);
  std::vector<int> expected(static_cast<size_t>(n_boundary));
  for (int i = 0; i < n_boundary; ++i) expected[static_cast<size_t>(i)] = i;
  CHECK(loops[0] == expected);
}

}  // namespace

TEST_CASE("split_pinned_faces splits an ear and links the new vertex to a free one", "[mesh]") {
  // Pentagon 0..4 with the ear (0, 1, 2) and a free centre vertex 5.
  Points2 p = polygon_with(5, {Vec2(0.0, 0.0)});
  Faces f(5, 3);
  f << 0, 1, 2, 0, 2, 5, 2, 3, 5, 3, 4, 5, 4, 0, 5;
  const double area = signed_face_areas(p, f).sum();
  REQUIRE(count_pinned(f, 5) == 1);
  CHECK(meshing::split_pinned_faces(p, f, 5) == 1);
  CHECK(p.rows() == 7);
  CHECK(f.rows() == 7);
  CHECK(count_pinned(f, 5) == 0);
  check_valid(p, f, 5, area);
  // The new vertex sits on the old chord's side of the ear and touches 0, 1, 2 and the free 5.
  CHECK(neighbours(f, 6) == std::set<int>{0, 1, 2, 5});
  // Fixed points are untouched.
  CHECK(p.topRows(6) == polygon_with(5, {Vec2(0.0, 0.0)}));
}

TEST_CASE("split_pinned_faces clears a fan of pinned faces", "[mesh]") {
  // Hexagon 0..5: pinned faces (0, 1, 2), (0, 2, 3); free vertex 6 near the far side.
  Points2 p = polygon_with(6, {Vec2(-0.3, -0.2)});
  Faces f(6, 3);
  f << 0, 1, 2, 0, 2, 3, 0, 3, 6, 3, 4, 6, 4, 5, 6, 5, 0, 6;
  const double area = signed_face_areas(p, f).sum();
  REQUIRE(count_pinned(f, 6) == 2);
  CHECK(meshing::split_pinned_faces(p, f, 6) == 2);
  CHECK(count_pinned(f, 6) == 0);
  check_valid(p, f, 6, area);
  // Every added vertex has a free neighbour, so it is not a fixed combination of pinned images.
  for (int v = 7; v < p.rows(); ++v) {
    const auto n = neighbours(f, v);
    CHECK(std::any_of(n.begin(), n.end(), [](int u) { return u >= 6; }));
  }
  // Nothing to do on a mesh without pinned faces.
  const Faces before = f;
  CHECK(meshing::split_pinned_faces(p, f, 6) == 0);
  CHECK(f == before);
}

TEST_CASE("a boundary fold at a sharp corner is corrected only with the pinned faces split",
          "[mesh][overlap]") {
  // Equilateral triangle, 20 samples per side: DistMesh leaves ears (faces of three outline
  // samples) at the 60° corners. The target pushes corner sample 0 inwards past the chord of its
  // two neighbours, so the ear's image is clockwise whatever the interior does.
  constexpr int kPerSide = 20, kN = 3 * kPerSide;
  ClosedCurve outline;
  outline.points.resize(kN, 2);
  const Vec2 c[3] = {Vec2(0, 0), Vec2(1, 0), Vec2(0.5, std::sqrt(3.0) / 2)};
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < kPerSide; ++k)
      outline.points.row(s * kPerSide + k) =
          c[s] + (static_cast<double>(k) / kPerSide) * (c[(s + 1) % 3] - c[s]);
  Points2 target = outline.points;
  const double h = 1.0 / kPerSide;
  const Vec2 inward = (0.5 * (c[1] + c[2]) - c[0]).normalized();
  target.row(0) += (1.2 * h) * inward.transpose();  // past the chord (at 0.87 h)

  const auto& reg = builtin_registries();
  const auto solver = reg.beltrami_solvers.create("lbs_cholmod");
  const auto corrector = reg.overlap_correctors.create("truncate_smooth");
  for (const bool split : {false, true}) {
    YAML::Node params;
    params["split_pinned_faces"] = split;
    const auto mesher = reg.meshers.create("distmesh", params);
    const MeshResult mesh = mesher->mesh(outline, Points2(0, 2));
    const int pinned = count_pinned(mesh.mesh.faces, kN);
    MapConstraints constraints;
    constraints.boundary_vertices = mesh.mesh.boundary_loop;
    constraints.boundary_targets = target;
    constraints.landmark_targets.resize(0, 2);
    LbsSystems systems(mesh.mesh, *solver, mesh.mesh.boundary_loop, {});
    const MapResult r = corrector->correct(constraints, systems);
    INFO("split " << split << ": " << pinned << " pinned faces, " << r.message);
    if (!split) {
      REQUIRE(pinned > 0);
      CHECK(r.flipped_faces > 0);  // the ear at corner 0 stays folded
    } else {
      CHECK(pinned == 0);
      CHECK(mesh.quality.min_angle_deg > 15.0);
      CHECK(r.flipped_faces == 0);
      CHECK(r.boundary_in_order);
    }
  }
}
