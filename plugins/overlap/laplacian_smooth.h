#pragma once
// `laplacian_smooth`: truncate |μ| ≥ 1 to δ·μ/|μ| as the paper does (SPEC §5), then smooth μ by
// Laplacian averaging over the mesh (the μ step of Lam and Lui's QCLR) instead of setting every
// |μ| to the mean. Where the harmonic map folds hard (d_QC ≈ 0.5, e.g. an unlobed leaf onto a
// lobed one) the mean-|μ| step keeps arg μ of the folded map and gives a bijective but seamed
// map; this corrector blends neighbouring arguments too, so its maps and morphs vary smoothly.
#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

class LaplacianSmooth final : public OverlapCorrector {
 public:
  struct Options {
    // Truncation level δ of paper eq. (truncation).
    double delta = 0.9;
    // Face → vertex → face averaging rounds per iteration (smooth_beltrami_laplacian).
    int passes = 3;
    // Hard-constraint re-solves after the first μ = 0 solve.
    int max_iterations = 100;
    // Boundary-only (soft-landmark) solve if overlaps remain at the cap.
    bool soft_fallback = true;
    // Stop the re-solves early when the flipped count has not fallen for this many (0 = never).
    int stall_iterations = 5;
    // Local untangling sweeps if overlaps remain (untangle_flipped_faces; 0 = off).
    int untangle_rounds = 50;
    template <class V>
    void visit(V& v) {
      v.field("delta", delta, "truncation level delta", config::Range{0.0, 1.0, true, true});
      v.field("passes", passes, "Laplacian averaging rounds per iteration", config::Range{1, 1000});
      v.field("max_iterations", max_iterations, "iteration cap", config::Range{0, 100000});
      v.field("soft_fallback", soft_fallback, "boundary-only solve if overlaps remain");
      v.field("stall_iterations", stall_iterations,
              "stop after this many iterations without fewer flips (0 = never)",
              config::Range{0, 100000});
      v.field("untangle_rounds", untangle_rounds,
              "local untangling sweeps if overlaps remain (0 = off)", config::Range{0, 100000});
    }
  };
  explicit LaplacianSmooth(const Options& options);
  /// See OverlapCorrector::correct and correct_overlaps() (qc/overlap_correction.h).
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
