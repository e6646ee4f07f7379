#pragma once
// Local untangling of a PL map, the last resort of the overlap correction loop (docs/qc.md,
// "laplacian_smooth: smooth μ, then untangle what is left") and of morph frames.
#include <vector>

#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/core/types.h"

namespace fdaqc {

/// Local untangling, the last resort of a correction loop that ends with a few flipped faces
/// where the target outline turns sharply (a sinus apex): up to `rounds` Gauss–Seidel sweeps
/// over the free vertices (all but `fixed`) of the flipped faces and of their neighbourhood,
/// growing by one ring whenever a sweep makes no progress. Each free vertex takes a few
/// gradient steps with backtracking on the untangling energy of Escobar et al. (simultaneous
/// untangling and smoothing) of its star, Σ_T |J_T|² / (2 h(σ_T)), h(σ) = (σ + √(σ² + 4δ²))/2,
/// which stays finite for inverted faces while δ > 0. Constrained vertices never move, so
/// the boundary and hard landmarks are kept exactly. The result is still a PL map whose μ is
/// measured afterwards; with |μ| < 1 on every face, LBS with that μ reproduces it exactly, so
/// morphing stays consistent. Returns the number of faces with non-positive image area left.
/// Needs `mapped` #V by 2 and CCW source faces; throws InputError on a size mismatch.
int untangle_flipped_faces(const TriMesh& mesh, const std::vector<int>& fixed, int rounds,
                           Points2& mapped);

}  // namespace fdaqc
