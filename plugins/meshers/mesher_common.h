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

/// Seed points for the narrow parts of an outline (docs/qc.md "Meshing: narrow parts"): where
/// the outline's two sides come closer than `narrow_width`·h (h = the target edge length), one
/// point at the middle of the chord between them, so that a lobe or neck too narrow for a free
/// grid point gets a row of free vertices along its middle and every cross-section at least two
/// triangles. Why: without them such a part is one triangle across, its vertices all on the
/// outline, and a vertex there neighbours both sides only; when the boundary correspondence
/// folds the part, no position of that vertex is valid (qc/feasibility.h) and no corrector can
/// unfold the map. For each sample i the opposite side is the nearest sample j whose arc
/// distance along the outline is at least twice the chord |s_i − s_j| (so not a neighbour along
/// the curve); the chord's midpoint is kept if it lies inside at depth ≥ 0.3·chord (the chord
/// crosses the part). Narrowest first, a midpoint closer than 0.5·h to a kept one or to a
/// landmark is dropped. narrow_width ≤ 0: none (the uniform mesh). Cost O(#B²). Needs a valid
/// CCW outline (validate_input) and h > 0.
Points2 narrow_part_seeds(const Points2& outline, const Points2& landmarks, double h,
                          double narrow_width);

/// Builds the MeshResult from vertices ordered [outline (n_boundary); landmarks (n_landmarks);
/// others] and faces: drops vertices used by no face (never fixed ones: SolverError), checks
/// that the boundary loop is the outline in order and every face is CCW and non-degenerate
/// (SolverError otherwise), and fills the quality report.
MeshResult finish_mesh(Points2 vertices, Eigen::Matrix<int, Eigen::Dynamic, 3> faces,
                       int n_boundary, int n_landmarks, int iterations);

}  // namespace fdaqc::meshing
