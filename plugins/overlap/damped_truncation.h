#pragma once
// `damped_truncation`: the paper's truncate + mean-|μ| step (paper §3.1, overlap correction),
// under-relaxed against the μ of the last solve:
//   μ_next = (1 − ω)·μ_solved + ω·𝕀_smooth(μ),
// where 𝕀_smooth(μ) is truncate_smooth's step from the measured μ. Both terms have |μ| < 1 on
// every face, so their convex combination has too and the next Beltrami system stays elliptic;
// ω = 1 is truncate_smooth. The whole corrector is this file plus one registration line
// (docs/extending.md); solve, flip count, stall test, untangling and soft-landmark fallback are
// the shared loop of qc/overlap_correction.h.
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/overlap/truncation_options.h"

namespace fdaqc {

class DampedTruncation final : public CorrectionStrategy {
 public:
  struct Options : TruncationOptions {
    double weight = 0.5;  // ω: weight of the new truncated μ against the last solve's μ
    template <class V>
    void visit(V& v) {
      TruncationOptions::visit(v);  // delta, max_iterations, soft_fallback, stall, untangling
      v.field("weight", weight, "weight of the truncated mu against the last solve's mu",
              config::Range{0.0, 1.0, true, false});
    }
  };
  /// Throws ConfigError for options out of range.
  explicit DampedTruncation(const Options& options) : options_(options) {
    config::validate_options(options_, "damped_truncation");
  }
  CorrectionLoop loop() const { return options_.loop("damped_truncation"); }
  bool propose(const CorrectionState& state, BeltramiField& next) const override {
    truncate_beltrami(state.mu, options_.delta, true, next);
    next = (1.0 - options_.weight) * state.solved_mu + options_.weight * next;
    return true;
  }

 private:
  Options options_;
};

}  // namespace fdaqc
