#pragma once
// Helpers shared by the meshers (plugins/meshers/): input rules, the constrained Delaunay
// triangulation they rely on (CGAL, implemented in cgal_delaunay.cpp) and output finishing.
#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/mesher.h"

namespace fdaqc::meshing {

/// Checks a mesher's input (docs/method.md §4): a valid CCW outline (≥ 3 distinct points, finite,
/// positive signed area, simple) and interior points (#L by 2) strictly inside, distinct and not
/// on the outline. Throws InputError naming the offending sample or landmark.
void validate_input(const ClosedCurve& boundary, const Points2& interior_points);

/// Mean edge length of the closed polygon.
double mean_edge_length(const Points2& polygon);

/// Constrained Delaunay triangulation of `points` (#P by 2) whose first `n_boundary` rows form
/// the closed CCW outline, inserted as constraint edges (never split). Returns the faces inside
/// the outline (#F by 3, CCW, indices into `points`). Throws SolverError if points coincide or
/// the outline edges are not all edges of the result.
Eigen::Matrix<int, Eigen::Dynamic, 3> constrained_delaunay(const Points2& points, int n_boundary);

/// Splits every face whose three vertices are all fixed (indices < n_fixed: outline samples and
/// landmarks) by inserting a free vertex on one of its interior edges (the edge and both faces
/// next to it are split). The edge is the longest one whose other face has a free third vertex,
/// so the new vertex has a free neighbour; it is placed, between the edge midpoint and its ring
/// centroid, where the smallest angle of its four faces is largest. Why: the image of a face of
/// fixed points is set by the Dirichlet data alone (docs/method.md §5), so when the boundary
/// correspondence folds it (an "ear" of consecutive samples at a convex corner mapped onto a
/// concave or straight stretch of the target) no Beltrami coefficient can unfold it and the
/// overlap corrector runs to its cap. New vertices are appended (the [outline; landmarks; others]
/// order is kept); faces stay CCW. Returns the number of vertices added.
int split_pinned_faces(Points2& vertices, Eigen::Matrix<int, Eigen::Dynamic, 3>& faces,
                       int n_fixed);

/// Builds the MeshResult from vertices ordered [outline (n_boundary); landmarks (n_landmarks);
/// others] and faces: drops vertices used by no face (never fixed ones: SolverError), checks
/// that the boundary loop is the outline in order and every face is CCW and non-degenerate
/// (SolverError otherwise), and fills the quality report.
MeshResult finish_mesh(Points2 vertices, Eigen::Matrix<int, Eigen::Dynamic, 3> faces,
                       int n_boundary, int n_landmarks, int iterations);

}  // namespace fdaqc::meshing
