#include "plugins/meshers/mesher_common.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"

namespace fdaqc::meshing {

void validate_input(const ClosedCurve& boundary, const Points2& interior) {
  validate_outline(boundary, "mesher boundary", 3);
  if (signed_area(boundary) <= 0.0)
    throw InputError("mesher boundary: the outline must be counter-clockwise (SPEC §1)");
  const double scale = std::sqrt(std::abs(signed_area(boundary)));
  for (Eigen::Index k = 0; k < interior.rows(); ++k) {
    const Vec2 p = interior.row(k);
    std::ostringstream where;
    where << "interior point " << k << " (" << p.x() << ", " << p.y() << ")";
    if (!p.allFinite()) throw InputError("mesher: " + where.str() + " is not finite");
    const double d = polygon_signed_distance(boundary.points, p);
    if (!(d < -1e-9 * scale))
      throw InputError("mesher: " + where.str() + " is not strictly inside the boundary");
    for (Eigen::Index j = 0; j < k; ++j)
      if ((Vec2(interior.row(j)) - p).norm() <= 1e-9 * scale)
        throw InputError("mesher: " + where.str() + " coincides with interior point " +
                         std::to_string(j));
  }
}

double mean_edge_length(const Points2& polygon) {
  double sum = 0.0;
  const Eigen::Index n = polygon.rows();
  for (Eigen::Index i = 0; i < n; ++i) sum += (polygon.row((i + 1) % n) - polygon.row(i)).norm();
  return sum / static_cast<double>(n);
}

MeshResult finish_mesh(Points2 vertices, Eigen::Matrix<int, Eigen::Dynamic, 3> faces,
                       int n_boundary, int n_landmarks, int iterations) {
  const int nfix = n_boundary + n_landmarks;
  const auto nv = static_cast<int>(vertices.rows());
  std::vector<int> used(static_cast<size_t>(nv), 0);
  for (Eigen::Index t = 0; t < faces.rows(); ++t)
    for (int a = 0; a < 3; ++a) used[faces(t, a)] = 1;
  std::vector<int> remap(static_cast<size_t>(nv), -1);
  int next = 0;
  for (int v = 0; v < nv; ++v) {
    if (!used[v] && v < nfix)
      throw SolverError("mesher: fixed point " + std::to_string(v) + " is in no triangle");
    if (used[v]) remap[v] = next++;
  }
  MeshResult out;
  TriMesh& m = out.mesh;
  m.vertices.resize(next, 2);
  for (int v = 0; v < nv; ++v)
    if (remap[v] >= 0) m.vertices.row(remap[v]) = vertices.row(v);
  m.faces.resize(faces.rows(), 3);
  for (Eigen::Index t = 0; t < faces.rows(); ++t)
    for (int a = 0; a < 3; ++a) m.faces(t, a) = remap[faces(t, a)];
  // Fixed points keep their indices (they precede every dropped vertex).
  m.boundary_loop.resize(static_cast<size_t>(n_boundary));
  for (int i = 0; i < n_boundary; ++i) m.boundary_loop[i] = i;
  m.landmark_vertices.resize(static_cast<size_t>(n_landmarks));
  for (int k = 0; k < n_landmarks; ++k) m.landmark_vertices[k] = n_boundary + k;

  const Eigen::VectorXd areas = signed_face_areas(m.vertices, m.faces);
  if (m.n_faces() == 0 || !(areas.minCoeff() > 0.0))
    throw SolverError("mesher: produced a degenerate or clockwise face");
  const auto loops = boundary_loops(static_cast<int>(m.n_vertices()), m.faces);
  if (loops.size() != 1 || loops[0] != m.boundary_loop)
    throw SolverError("mesher: the mesh boundary is not the outline in order (" +
                      std::to_string(loops.size()) + " boundary loop(s))");
  out.quality = mesh_quality(m);
  out.quality.iterations = iterations;
  return out;
}

}  // namespace fdaqc::meshing

#ifndef FDAQC_HAVE_CGAL
namespace fdaqc::meshing {
bool have_constrained_delaunay() { return false; }
Eigen::Matrix<int, Eigen::Dynamic, 3> constrained_delaunay(const Points2&, int) {
  throw SolverError("mesher: built without CGAL; no constrained Delaunay triangulation");
}
}  // namespace fdaqc::meshing
#endif
