#pragma once
// Interface of the meshers (docs/method.md §4). Plugins: distmesh, cgal_delaunay
// (plugins/meshers/).
#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/tri_mesh.h"

namespace fdaqc {

struct MeshResult {
  TriMesh mesh;
  MeshQuality quality;
};

class Mesher {
 public:
  virtual ~Mesher() = default;
  /// Triangulates the interior of the CCW `boundary`. Every boundary sample becomes a vertex
  /// and mesh.boundary_loop lists them in the order of `boundary` (boundary_loop[i] is the
  /// vertex of sample i); every row of `interior_points` (#L by 2, strictly inside) becomes a
  /// vertex, mesh.landmark_vertices[k] is the vertex of row k. Deterministic. Throws
  /// InputError for an invalid boundary or a point outside it.
  virtual MeshResult mesh(const ClosedCurve& boundary, const Points2& interior_points) const = 0;
};

}  // namespace fdaqc
