#pragma once
// Geometry of planar P1 triangle meshes: face areas, P1 gradient operators, boundary loops and
// quality (docs/method.md §4, §5). Plain arrays in, plain arrays out (libigl style); every routine
// is O(#F) or O(#V) and allocates only its outputs.
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/core/types.h"

namespace fdaqc {

/// Gradients of the three P1 hat functions of each face, constant per face.
/// Row f holds (gx0, gx1, gx2, gy0, gy1, gy2): ∂φ_a/∂x = gx_a, ∂φ_a/∂y = gy_a for the face's
/// corners a = 0, 1, 2 in the order of `faces`.
using FaceGradients = Eigen::Matrix<double, Eigen::Dynamic, 6>;

/// Signed area of every face (#F), > 0 for counter-clockwise faces. Needs valid vertex indices.
Eigen::VectorXd signed_face_areas(const Points2& vertices,
                                  const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces);

/// P1 gradients (#F by 6, see FaceGradients) of the faces on `vertices` (#V by 2) and their
/// signed areas (#F). Throws InputError if a face has zero area (no gradient exists).
FaceGradients p1_gradients(const Points2& vertices,
                           const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces,
                           Eigen::VectorXd* areas = nullptr);

/// All boundary loops of a triangle mesh (edges used by exactly one face), each in the order
/// that keeps the interior on the left (CCW for the outer loop of a CCW mesh). Loops are
/// started at their smallest vertex index and sorted by it. Throws InputError if the boundary is
/// not a disjoint union of simple cycles (non-manifold boundary vertex) or an edge is used by
/// more than two faces.
std::vector<std::vector<int>> boundary_loops(int n_vertices,
                                             const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces);

/// Quality of a mesh (docs/method.md §4): counts, minimum interior angle (degrees), worst aspect
/// ratio (longest edge / (2·sqrt(3)·inradius), 1 for equilateral) and minimum signed face area.
/// `iterations` is left 0.
MeshQuality mesh_quality(const TriMesh& mesh);

/// Angles (degrees) of every face, #F by 3, angle at corner a opposite edge (a+1, a+2).
Eigen::Matrix<double, Eigen::Dynamic, 3> face_angles_deg(const TriMesh& mesh);

/// Signed distance to a closed polygon (#N by 2, no repeated end point): negative inside,
/// positive outside (even-odd rule). O(N).
double polygon_signed_distance(const Points2& polygon, const Vec2& p);

/// Nearest point of the polygon's edges to p. O(N).
Vec2 polygon_closest_point(const Points2& polygon, const Vec2& p);

/// True if the closed polygon (#N by 2) is simple (no two non-adjacent edges touch) and has
/// positive signed area. Used to check that a boundary image keeps its cyclic order (docs/method.md
/// §5).
bool is_simple_ccw_polygon(const Points2& polygon);

}  // namespace fdaqc
