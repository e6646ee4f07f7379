#pragma once
// `truncate_only`: ablation of `truncate_smooth` without the mean-|μ| smoothing (SPEC §5).
#include "fdaqc/interfaces/overlap_corrector.h"
#include "plugins/overlap/truncation_options.h"

namespace fdaqc {

class TruncateOnly final : public OverlapCorrector {
 public:
  struct Options : TruncationOptions {};
  explicit TruncateOnly(const Options& options);
  /// See OverlapCorrector::correct and correct_overlaps() (qc/overlap_correction.h).
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
