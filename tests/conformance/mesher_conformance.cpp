// Conformance suite for meshers (docs/method.md §4): every registered mesher runs the same shapes
// and must keep the fixed points exactly, give CCW non-degenerate faces, the outline as the
// boundary loop in order, a minimum angle above kMinAngleDeg, and be deterministic.
#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinAngleDeg = 15.0;  // stated bound for every mesher on these shapes

ClosedCurve polar_curve(int n, double (*radius)(double)) {
  ClosedCurve c;
  c.points.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    c.points.row(i) << radius(t) * std::cos(t), radius(t) * std::sin(t);
  }
  return c;
}

struct Shape {
  const char* name;
  ClosedCurve boundary;
  Points2 landmarks;
};

std::vector<Shape> shapes() {
  std::vector<Shape> out;
  out.push_back({"circle", polar_curve(64, [](double) { return 1.0; }), Points2(0, 2)});
  // Non-convex five-lobed leaf/star.
  out.push_back({"star", polar_curve(100, [](double t) { return 1.0 + 0.35 * std::cos(5.0 * t); }),
                 Points2(0, 2)});
  // Elongated wing-like ellipse with interior landmarks.
  Shape wing{"wing_with_landmarks", ClosedCurve{}, Points2(5, 2)};
  wing.boundary.points.resize(80, 2);
  for (int i = 0; i < 80; ++i) {
    const double t = 2.0 * kPi * i / 80;
    wing.boundary.points.row(i) << 2.0 * std::cos(t), 0.7 * std::sin(t) + 0.1 * std::sin(2 * t);
  }
  wing.landmarks << -1.2, 0.0, -0.4, 0.2, 0.3, -0.25, 0.9, 0.1, 1.5, 0.05;
  out.push_back(std::move(wing));
  return out;
}

}  // namespace

TEST_CASE("every mesher keeps fixed points and gives a valid CCW mesh", "[mesher]") {
  const Registries& reg = builtin_registries();
  REQUIRE(reg.meshers.names().size() >= 1);
  for (const std::string& name : reg.meshers.names()) {
    auto mesher = reg.meshers.create(name);
    for (const Shape& s : shapes()) {
      DYNAMIC_SECTION(name << " on " << s.name) {
        const MeshResult r = mesher->mesh(s.boundary, s.landmarks);
        const TriMesh& m = r.mesh;
        INFO("vertices " << m.n_vertices() << " faces " << m.n_faces() << " min angle "
                         << r.quality.min_angle_deg << " aspect " << r.quality.max_aspect_ratio
                         << " iterations " << r.quality.iterations);
        // Fixed points at their exact positions, indices returned directly.
        REQUIRE(m.boundary_loop.size() == static_cast<size_t>(s.boundary.size()));
        for (Eigen::Index i = 0; i < s.boundary.size(); ++i)
          CHECK((m.vertices.row(m.boundary_loop[i]) - s.boundary.points.row(i)).norm() == 0.0);
        REQUIRE(m.landmark_vertices.size() == static_cast<size_t>(s.landmarks.rows()));
        for (Eigen::Index k = 0; k < s.landmarks.rows(); ++k)
          CHECK((m.vertices.row(m.landmark_vertices[k]) - s.landmarks.row(k)).norm() == 0.0);
        // CCW, non-degenerate faces.
        const Eigen::VectorXd areas = signed_face_areas(m.vertices, m.faces);
        CHECK(areas.minCoeff() > 0.0);
        // The boundary loop is the outline in order, and it is the only boundary.
        const auto loops = boundary_loops(static_cast<int>(m.n_vertices()), m.faces);
        REQUIRE(loops.size() == 1);
        CHECK(loops[0] == m.boundary_loop);
        // Landmarks are interior vertices.
        for (int v : m.landmark_vertices)
          CHECK(std::find(loops[0].begin(), loops[0].end(), v) == loops[0].end());
        // Quality report and bound.
        const MeshQuality q = mesh_quality(m);
        CHECK(r.quality.n_vertices == m.n_vertices());
        CHECK(r.quality.n_faces == m.n_faces());
        CHECK(r.quality.min_angle_deg == Approx(q.min_angle_deg));
        CHECK(r.quality.min_angle_deg > kMinAngleDeg);
        CHECK(r.quality.max_aspect_ratio >= 1.0);
        // Density: interior vertices exist, not absurdly many.
        CHECK(m.n_vertices() > s.boundary.size() + s.landmarks.rows());
        // Deterministic.
        const MeshResult again = mesher->mesh(s.boundary, s.landmarks);
        CHECK(again.mesh.vertices == m.vertices);
        CHECK(again.mesh.faces == m.faces);
      }
    }
  }
}

TEST_CASE("every mesher rejects bad input with InputError", "[mesher]") {
  const Registries& reg = builtin_registries();
  const ClosedCurve circle = polar_curve(40, [](double) { return 1.0; });
  for (const std::string& name : reg.meshers.names()) {
    auto mesher = reg.meshers.create(name);
    Points2 outside(1, 2);
    outside << 1.5, 0.0;
    CHECK_THROWS_WITH(mesher->mesh(circle, outside), Catch::Contains("interior point 0") &&
                                                         Catch::Contains("not strictly inside"));
    Points2 twice(2, 2);
    twice << 0.1, 0.1, 0.1, 0.1;
    CHECK_THROWS_WITH(mesher->mesh(circle, twice), Catch::Contains("coincides"));
    ClosedCurve cw = circle;
    cw.points = cw.points.colwise().reverse().eval();
    CHECK_THROWS_WITH(mesher->mesh(cw, Points2(0, 2)), Catch::Contains("counter-clockwise"));
  }
}

TEST_CASE("mesher density options control the vertex count", "[mesher]") {
  const Registries& reg = builtin_registries();
  // ~200 boundary samples on a wing-sized ellipse: the default gives the paper's 2–6k range.
  ClosedCurve wing;
  wing.points.resize(200, 2);
  for (int i = 0; i < 200; ++i) {
    const double t = 2.0 * kPi * i / 200;
    wing.points.row(i) << 2.0 * std::cos(t), 0.8 * std::sin(t);
  }
  for (const std::string& name : reg.meshers.names()) {
    auto mesher = reg.meshers.create(name);
    const MeshResult def = mesher->mesh(wing, Points2(0, 2));
    INFO(name << " default vertices " << def.mesh.n_vertices());
    CHECK(def.mesh.n_vertices() >= 1500);
    CHECK(def.mesh.n_vertices() <= 6000);
    YAML::Node coarse;
    coarse["target_vertices"] = 600;
    const MeshResult c = reg.meshers.create(name, coarse)->mesh(wing, Points2(0, 2));
    INFO(name << " coarse vertices " << c.mesh.n_vertices());
    CHECK(c.mesh.n_vertices() < def.mesh.n_vertices());
    CHECK(c.mesh.n_vertices() < 1200);
  }
}
