#pragma once
// Overlap correction by Beltrami-coefficient truncation (SPEC §5; paper §3.1 eq. truncation):
// the shared algorithm behind the `truncate_smooth`, `truncate_only` and `none` correctors.
#include "fdaqc/core/map_result.h"
#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

/// Truncation 𝕀(μ) (paper eq. truncation) with the one overlap test of SPEC §5: faces with
/// is_flipped(μ) get δ·μ/|μ| (a non-finite μ, which has no argument, gets 0). With `smooth`, every
/// face's |μ| is then replaced by the mean |μ| over all faces keeping its argument (faces with
/// μ = 0 stay 0), the Teichmüller-like smoothing of the paper. `out` is resized to #F.
/// Needs 0 < δ < 1 (InputError otherwise).
void truncate_beltrami(const BeltramiField& mu, double delta, bool smooth, BeltramiField& out);

/// Settings of the shared correction loop.
struct CorrectionSettings {
  int max_iterations = 100;              ///< hard re-solves after the first μ = 0 solve (0 = none)
  double delta = 0.9;                    ///< truncation level δ
  bool smooth = true;                    ///< mean-|μ| smoothing after truncation
  bool soft_fallback = true;             ///< boundary-only solve if overlaps remain at the cap
  std::string name = "truncate_smooth";  ///< corrector name for messages
};

/// The map of SPEC §5: μ = 0 solve with all hard constraints, then up to max_iterations
/// truncate(+smooth) re-solves until no face is flipped, then (if overlaps remain, landmarks
/// exist and soft_fallback) one boundary-only solve with the last truncated μ. Fills every field
/// of MapResult: branch ∈ {"no_overlap", "corrected", "fallback_soft_landmarks", "cap", "none"},
/// status (kSuccess; kFallback for the soft branch; kNoConvergence when overlaps remain or an
/// iterative solve did not converge), the per-iteration log (iteration 0 = μ = 0 solve; the
/// fallback solve is logged last), landmark residuals and boundary_in_order.
/// Throws InputError if `constraints` do not match the systems' vertex sets or sizes.
MapResult correct_overlaps(const MapConstraints& constraints, LbsSystems& systems,
                           const CorrectionSettings& settings);

/// Stacks boundary then landmark targets (#B+#L by 2), the value order of LbsSystems::hard().
/// Throws InputError if the sizes disagree or values are non-finite.
Points2 stacked_targets(const MapConstraints& constraints);

/// Fills mu, flipped_faces, max/mean |μ|, landmark residuals and boundary_in_order of `result`
/// from result.mapped (#V by 2).
void summarize_map(const MapConstraints& constraints, LbsSystems& systems, MapResult& result);

}  // namespace fdaqc
