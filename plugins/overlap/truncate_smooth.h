#pragma once
// `truncate_smooth`: the paper's overlap corrector (SPEC §5, paper §3.1): truncate |μ| ≥ 1 to
// δ·μ/|μ|, replace every |μ| by the mean |μ| keeping the argument, re-solve with the hard
// constraints; up to `max_iterations`; then a boundary-only (soft-landmark) fallback.
#include "fdaqc/interfaces/overlap_corrector.h"
#include "plugins/overlap/truncation_options.h"

namespace fdaqc {

class TruncateSmooth final : public OverlapCorrector {
 public:
  struct Options : TruncationOptions {};
  explicit TruncateSmooth(const Options& options);
  /// See OverlapCorrector::correct and correct_overlaps() (qc/overlap_correction.h).
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
