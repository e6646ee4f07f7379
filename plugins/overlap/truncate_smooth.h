#pragma once
// `truncate_smooth`: the paper's overlap corrector (paper §3.1, overlap correction; docs/qc.md):
// truncate |μ| ≥ 1 to δ·μ/|μ|, replace every |μ| by the mean |μ| keeping the argument, re-solve
// with the hard constraints; up to `max_iterations`; then a boundary-only (soft-landmark)
// fallback. The μ-update is below; the loop is the shared one (qc/overlap_correction.h).
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/overlap/truncation_options.h"

namespace fdaqc {

/// μ-update of `truncate_smooth`: 𝕀(μ) of the measured μ with the mean-|μ| smoothing
/// (truncate_beltrami with smooth = true); the fallback solve gets the same step.
class MeanAbsTruncation final : public CorrectionStrategy {
 public:
  struct Options : TruncationOptions {};
  /// Throws ConfigError for options out of range.
  explicit MeanAbsTruncation(const Options& options);
  CorrectionLoop loop() const { return options_.loop("truncate_smooth"); }
  bool propose(const CorrectionState& state, BeltramiField& next) const override;

 private:
  Options options_;
};

using TruncateSmooth = StrategyCorrector<MeanAbsTruncation>;

}  // namespace fdaqc
