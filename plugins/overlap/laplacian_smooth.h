#pragma once
// `laplacian_smooth`: truncate |μ| ≥ 1 to δ·μ/|μ| as the paper does (paper §3.1), then smooth μ
// by Laplacian averaging over the mesh (the μ step of Lam and Lui's QCLR) instead of setting
// every |μ| to the mean; stop when the flipped count stalls and untangle what is left locally.
// Where the harmonic map folds hard (d_QC ≈ 0.5, e.g. an unlobed leaf onto a lobed one) the
// mean-|μ| step keeps arg μ of the folded map and gives a bijective but seamed map; this
// corrector blends neighbouring arguments too, so its maps and morphs vary smoothly
// (docs/qc.md "laplacian_smooth").
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/overlap/truncation_options.h"

namespace fdaqc {

/// μ-update of `laplacian_smooth`: 𝕀(μ) of the measured μ, then `passes` rounds of
/// smooth_beltrami_laplacian; the fallback solve gets the same step.
class LaplacianTruncation final : public CorrectionStrategy {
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
  /// Throws ConfigError for options out of range.
  explicit LaplacianTruncation(const Options& options);
  CorrectionLoop loop() const { return options_.loop("laplacian_smooth"); }
  bool propose(const CorrectionState& state, BeltramiField& next) const override;

 private:
  Options options_;
};

using LaplacianSmooth = StrategyCorrector<LaplacianTruncation>;

}  // namespace fdaqc
