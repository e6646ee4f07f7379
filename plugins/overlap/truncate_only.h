#pragma once
// `truncate_only`: ablation of `truncate_smooth` without the mean-|μ| smoothing (paper §3.1;
// docs/qc.md "Overlap correction"): faces with |μ| ≥ 1 get δ·μ/|μ|, the others keep their μ.
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/overlap/truncation_options.h"

namespace fdaqc {

/// μ-update of `truncate_only`: 𝕀(μ) of the measured μ (truncate_beltrami, smooth = false).
class PlainTruncation final : public CorrectionStrategy {
 public:
  struct Options : TruncationOptions {};
  /// Throws ConfigError for options out of range.
  explicit PlainTruncation(const Options& options);
  CorrectionLoop loop() const { return options_.loop("truncate_only"); }
  bool propose(const CorrectionState& state, BeltramiField& next) const override;

 private:
  Options options_;
};

using TruncateOnly = StrategyCorrector<PlainTruncation>;

}  // namespace fdaqc
