#pragma once
// `none`: the μ = 0 (harmonic) map with all hard constraints, no correction (ablation of paper
// §3.1; docs/qc.md "Overlap correction"). Overlaps are reported honestly: flipped_faces, status
// kNoConvergence, branch "none".
#include "fdaqc/config/fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

/// μ-update of `none`: proposes nothing; its loop has no re-solve and no fallback.
class NoUpdate final : public CorrectionStrategy {
 public:
  struct Options {
    template <class V>
    void visit(V&) {}
  };
  explicit NoUpdate(const Options& options);
  /// No re-solve (max_iterations 0) and no fallback: the loop's branch "none".
  CorrectionLoop loop() const;
  /// Always false (done).
  bool propose(const CorrectionState& state, BeltramiField& next) const override;
};

using NoCorrection = StrategyCorrector<NoUpdate>;

}  // namespace fdaqc
