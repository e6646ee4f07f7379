// Mesh geometry and the OpenMesh adapter (docs/method.md §4, §8).
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/mesh/openmesh_adapter.h"
#include "fdaqc/mesh/primitives.h"
#include "test_support.h"

using namespace fdaqc;

TEST_CASE("P1 gradients reproduce linear functions and sum to zero", "[mesh]") {
  const TriMesh m = disk_mesh(3);
  Eigen::VectorXd areas;
  const FaceGradients g = p1_gradients(m.vertices, m.faces, &areas);
  CHECK(areas.minCoeff() > 0.0);
  CHECK(areas.sum() == Approx(signed_face_areas(m.vertices, m.faces).sum()));
  for (Eigen::Index t = 0; t < m.n_faces(); ++t) {
    double gx = 0, gy = 0, sx = 0, sy = 0;
    for (int a = 0; a < 3; ++a) {
      const double f = 2.0 * m.vertices(m.faces(t, a), 0) - 3.0 * m.vertices(m.faces(t, a), 1);
      gx += g(t, a) * f;
      gy += g(t, 3 + a) * f;
      sx += g(t, a);
      sy += g(t, 3 + a);
    }
    CHECK(gx == Approx(2.0));
    CHECK(gy == Approx(-3.0));
    CHECK(std::abs(sx) < 1e-12);
    CHECK(std::abs(sy) < 1e-12);
  }
  Eigen::Matrix<int, Eigen::Dynamic, 3> degenerate(1, 3);
  degenerate << 0, 0, 1;
  CHECK_THROWS_WITH(p1_gradients(m.vertices, degenerate), Catch::Contains("zero area"));
}

TEST_CASE("mesh quality of an equilateral triangle and polygon helpers", "[mesh]") {
  TriMesh m;
  m.vertices.resize(3, 2);
  m.vertices << 0, 0, 1, 0, 0.5, std::sqrt(3.0) / 2;
  m.faces.resize(1, 3);
  m.faces << 0, 1, 2;
  const MeshQuality q = mesh_quality(m);
  CHECK(q.min_angle_deg == Approx(60.0));
  CHECK(q.max_aspect_ratio == Approx(1.0));
  Points2 square(4, 2);
  square << 0, 0, 1, 0, 1, 1, 0, 1;
  CHECK(polygon_signed_distance(square, Vec2(0.5, 0.25)) == Approx(-0.25));
  CHECK(polygon_signed_distance(square, Vec2(2.0, 0.5)) == Approx(1.0));
  CHECK(is_simple_ccw_polygon(square));
  CHECK(!is_simple_ccw_polygon(square.colwise().reverse().eval()));
  Points2 bowtie(4, 2);
  bowtie << 0, 0, 1, 1, 1, 0, 0, 1;
  CHECK(!is_simple_ccw_polygon(bowtie));
}

TEST_CASE("OpenMesh topology check recognises a disk", "[mesh]") {
  const TriMesh m = disk_mesh(4);
  const TopologyReport r = check_topology(m);
  CHECK(r.is_disk());
  CHECK(r.n_boundary_loops == 1);
  CHECK(r.euler_characteristic == 1);
  TriMesh bad = m;
  bad.faces.row(1) = bad.faces.row(0);  // duplicated face: non-manifold
  CHECK(!check_topology(bad).is_disk());
}

TEST_CASE("mesh files are written atomically with per-face fields in PLY", "[mesh]") {
  const TriMesh m = disk_mesh(2);
  test::TempDir dir("mesh_io");
  Eigen::VectorXd abs_mu = Eigen::VectorXd::LinSpaced(m.n_faces(), 0.0, 0.5);
  write_mesh_file(dir.path() / "m.ply", m, nullptr, {{"abs_mu", abs_mu}});
  write_mesh_file(dir.path() / "m.obj", m);
  write_mesh_file(dir.path() / "m.off", m);
  CHECK(!std::filesystem::exists(dir.path() / "m.ply.tmp"));
  std::ifstream in(dir.path() / "m.ply");
  std::stringstream s;
  s << in.rdbuf();
  CHECK_THAT(s.str(), Catch::Contains("element face " + std::to_string(m.n_faces())) &&
                          Catch::Contains("property double abs_mu"));
  CHECK_THROWS_AS(write_mesh_file(dir.path() / "m.stl", m), IOError);
  CHECK_THROWS_WITH(
      write_mesh_file(dir.path() / "x.ply", m, nullptr, {{"abs_mu", Eigen::VectorXd(2)}}),
      Catch::Contains("face field 'abs_mu'"));
}
