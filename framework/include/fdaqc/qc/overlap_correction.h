#pragma once
// Overlap correction by Beltrami-coefficient truncation (SPEC §5; paper §3.1 eq. truncation):
// the shared algorithm behind the `truncate_smooth`, `truncate_only` and `none` correctors.
#include "fdaqc/core/map_result.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

/// Truncation 𝕀(μ) (paper eq. truncation) with the one overlap test of SPEC §5: faces with
/// is_flipped(μ) get δ·μ/|μ| (a non-finite μ, which has no argument, gets 0). With `smooth`, every
/// face's |μ| is then replaced by the mean |μ| over all faces keeping its argument (faces with
/// μ = 0 stay 0), the Teichmüller-like smoothing of the paper. `out` is resized to #F.
/// Needs 0 < δ < 1 (InputError otherwise).
void truncate_beltrami(const BeltramiField& mu, double delta, bool smooth, BeltramiField& out);

/// Laplacian smoothing of a Beltrami field on the mesh (SPEC §5 "others may be added"; the μ
/// smoothing step of Lam and Lui's QC landmark registration, QCLR): `passes` rounds of
/// face → vertex averaging weighted by face area, then vertex → face averaging (the mean of the
/// face's three corners). Each round is a convex average, so |μ| < 1 stays < 1, and a field that
/// is constant over the mesh is unchanged. Unlike the mean-|μ| step it blends the arguments of
/// neighbouring faces as well, so it removes the seams a folded map leaves in arg μ. Needs
/// `mu` finite with #F entries (InputError otherwise) and passes ≥ 0; `out` is resized to #F.
void smooth_beltrami_laplacian(const TriMesh& mesh, const BeltramiField& mu, int passes,
                               BeltramiField& out);

/// Settings of the shared correction loop.
struct CorrectionSettings {
  int max_iterations = 100;   ///< hard re-solves after the first μ = 0 solve (0 = none)
  double delta = 0.9;         ///< truncation level δ
  bool smooth = true;         ///< mean-|μ| smoothing after truncation
  int laplacian_passes = 0;   ///< > 0: Laplacian smoothing after truncation instead
  int stall_iterations = 0;   ///< > 0: stop when the flipped count has not fallen for this many
  int untangle_rounds = 0;    ///< > 0: local untangling if overlaps remain (untangle_flipped_faces)
  bool soft_fallback = true;  ///< boundary-only solve if overlaps remain at the cap
  std::string name = "truncate_smooth";  ///< corrector name for messages
};

/// The map of SPEC §5: μ = 0 solve with all hard constraints, then up to max_iterations
/// truncate(+smooth: mean-|μ| or Laplacian) re-solves until no face is flipped, then (if overlaps
/// remain, landmarks exist and soft_fallback) one boundary-only solve with the last truncated μ.
/// With untangle_rounds > 0, remaining overlaps are first untangled locally with every constraint
/// kept (branch "untangled" when that removes them). Fills every field of MapResult: branch ∈
/// {"no_overlap", "corrected", "untangled", "fallback_soft_landmarks", "cap", "none"},
/// status (kSuccess; kFallback for the soft branch; kNoConvergence when overlaps remain or an
/// iterative solve did not converge), the per-iteration log (iteration 0 = μ = 0 solve; the
/// fallback solve is logged last), landmark residuals and boundary_in_order.
/// Throws InputError if `constraints` do not match the systems' vertex sets or sizes.
MapResult correct_overlaps(const MapConstraints& constraints, LbsSystems& systems,
                           const CorrectionSettings& settings);

/// Local untangling, the last resort of a correction loop that ends with a few flipped faces
/// where the target outline turns sharply (a sinus apex): up to `rounds` Gauss–Seidel sweeps
/// over the free vertices (all but `fixed`) of the flipped faces and of their neighbourhood,
/// growing by one ring whenever a sweep makes no progress. A vertex moves to the mean of its
/// neighbours' images (or half-way there) only if that lowers the number of non-positive image
/// areas around it, or keeps it and raises the smallest one. Constrained vertices never move, so
/// the boundary and hard landmarks are kept exactly. The result is still a PL map whose μ is
/// measured afterwards; with |μ| < 1 on every face, LBS with that μ reproduces it exactly, so
/// morphing stays consistent. Returns the number of faces with non-positive image area left.
/// Needs `mapped` #V by 2 and CCW source faces; throws InputError on a size mismatch.
int untangle_flipped_faces(const TriMesh& mesh, const std::vector<int>& fixed, int rounds,
                           Points2& mapped);

/// Stacks boundary then landmark targets (#B+#L by 2), the value order of LbsSystems::hard().
/// Throws InputError if the sizes disagree or values are non-finite.
Points2 stacked_targets(const MapConstraints& constraints);

/// Fills mu, flipped_faces, max/mean |μ|, landmark residuals and boundary_in_order of `result`
/// from result.mapped (#V by 2).
void summarize_map(const MapConstraints& constraints, LbsSystems& systems, MapResult& result);

}  // namespace fdaqc
