#pragma once
// A certificate that no map with the given constraints can be bijective on a mesh (docs/qc.md
// "Early infeasibility test"): the overlap-correction loop (qc/overlap_correction.h) checks it
// once per map and reports status `infeasible` at once instead of iterating to its cap.
#include <vector>

#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/core/types.h"

namespace fdaqc {

/// What makes a map provably non-bijective for its mesh and constraints.
struct InfeasibleFaces {
  /// Faces whose three corners are constrained and whose image has non-positive signed area.
  std::vector<int> pinned_faces;
  /// Free vertices whose neighbours are all constrained and whose star has no valid position:
  /// the open half-planes left of the image edges b→c opposite the vertex in its CCW faces
  /// (v, b, c) have an empty intersection (the image link polygon has an empty kernel), so
  /// one face of the star is flipped wherever the vertex is put.
  std::vector<int> vertices;
  bool any() const { return !pinned_faces.empty() || !vertices.empty(); }
};

/// True if the open half-planes {p : cross(c − b, p − b) > 0} of the directed edges
/// (b_k → c_k) have a common point, i.e. if a vertex with these opposite image edges can be
/// placed so that every face (p, b_k, c_k) is counter-clockwise. A small 2-D LP solved by
/// clipping the edges' bounding box (the common region of a closed link lies inside it) with
/// each half-plane; empty means the clipped polygon's area is zero up to rounding (≤ 1e-12 of
/// the box). Needs ≥ 1 edge; throws InputError if none or a coordinate is non-finite.
bool star_has_valid_position(const std::vector<Vec2>& b, const std::vector<Vec2>& c);

/// The certificates of InfeasibleFaces for `mapped` (#V by 2; only the constrained rows are
/// read) with the vertices `constrained` (boundary and landmarks) held where `mapped` puts
/// them; stars or faces with a non-finite corner are skipped (no certificate). Cost: O(#F). Needs
/// CCW source faces; throws InputError on a size mismatch or an out-of-range vertex index.
InfeasibleFaces find_infeasible_faces(const TriMesh& mesh, const std::vector<int>& constrained,
                                      const Points2& mapped);

}  // namespace fdaqc
