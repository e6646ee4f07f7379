#pragma once
// `truncate_smooth`: the paper's overlap corrector (SPEC §5, paper §3.1): truncate |μ| ≥ 1 to
// δ·μ/|μ|, replace every |μ| by the mean |μ| keeping the argument, re-solve with the hard
// constraints; up to `max_iterations`; then a boundary-only (soft-landmark) fallback.
#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

class TruncateSmooth final : public OverlapCorrector {
 public:
  struct Options {
    // Truncation level δ of paper eq. (truncation); the paper uses 0.9.
    double delta = 0.9;
    // Hard-constraint re-solves after the first μ = 0 solve (the paper: 100).
    int max_iterations = 100;
    // If overlaps remain after max_iterations, solve once more with the boundary only
    // (soft landmarks) and report the landmark residuals (status "fallback").
    bool soft_fallback = true;
    // Local untangling sweeps if overlaps remain (untangle_flipped_faces; 0 = off, the paper).
    int untangle_rounds = 0;
    template <class V>
    void visit(V& v) {
      v.field("delta", delta, "truncation level delta", config::Range{0.0, 1.0, true, true});
      v.field("max_iterations", max_iterations, "iteration cap", config::Range{0, 100000});
      v.field("soft_fallback", soft_fallback, "boundary-only solve if overlaps remain");
      v.field("untangle_rounds", untangle_rounds,
              "local untangling sweeps if overlaps remain (0 = off)", config::Range{0, 100000});
    }
  };
  explicit TruncateSmooth(const Options& options);
  /// See OverlapCorrector::correct and correct_overlaps() (qc/overlap_correction.h).
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
