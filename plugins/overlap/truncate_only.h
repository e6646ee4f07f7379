#pragma once
// `truncate_only`: ablation of `truncate_smooth` without the mean-|μ| smoothing (SPEC §5).
#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

class TruncateOnly final : public OverlapCorrector {
 public:
  struct Options {
    // Truncation level δ of paper eq. (truncation).
    double delta = 0.9;
    // Hard-constraint re-solves after the first μ = 0 solve.
    int max_iterations = 100;
    // Boundary-only (soft-landmark) solve if overlaps remain at the cap.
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
  explicit TruncateOnly(const Options& options);
  /// See OverlapCorrector::correct.
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
