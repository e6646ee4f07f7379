#pragma once
// `laplacian_smooth`: truncate |μ| ≥ 1 to δ·μ/|μ| as the paper does (SPEC §5), then smooth μ by
// Laplacian averaging over the mesh (the μ step of Lam and Lui's QCLR) instead of setting every
// |μ| to the mean; stop when the flipped count stalls and untangle what is left locally. Where
// the harmonic map folds hard (d_QC ≈ 0.5, e.g. an unlobed leaf onto a lobed one) the mean-|μ|
// step keeps arg μ of the folded map and gives a bijective but seamed map; this corrector blends
// neighbouring arguments too, so its maps and morphs vary smoothly (docs/qc.md).
#include "fdaqc/interfaces/overlap_corrector.h"
#include "plugins/overlap/truncation_options.h"

namespace fdaqc {

class LaplacianSmooth final : public OverlapCorrector {
 public:
  struct Options : TruncationOptions {
    // Face → vertex → face averaging rounds per iteration (smooth_beltrami_laplacian).
    int passes = 3;
    Options() {
      stall_iterations = 5;
      untangle_rounds = 50;
    }
    template <class V>
    void visit(V& v) {
      TruncationOptions::visit(v);
      v.field("passes", passes, "Laplacian averaging rounds per iteration", config::Range{1, 1000});
    }
  };
  explicit LaplacianSmooth(const Options& options);
  /// See OverlapCorrector::correct and correct_overlaps() (qc/overlap_correction.h).
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
