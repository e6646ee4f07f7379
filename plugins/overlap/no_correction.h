#pragma once
// `none`: the μ = 0 (harmonic) map with all hard constraints, no correction (ablation, SPEC §5).
// Overlaps are reported honestly: flipped_faces, status kNoConvergence, branch "none".
#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

class NoCorrection final : public OverlapCorrector {
 public:
  struct Options {
    template <class V>
    void visit(V&) {}
  };
  explicit NoCorrection(const Options& options);
  /// See OverlapCorrector::correct.
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override;
};

}  // namespace fdaqc
