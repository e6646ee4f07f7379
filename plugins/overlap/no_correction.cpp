#include "plugins/overlap/no_correction.h"

#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

NoCorrection::NoCorrection(const Options&) {}

MapResult NoCorrection::correct(const MapConstraints& constraints, LbsSystems& systems) const {
  CorrectionSettings s;
  s.max_iterations = 0;
  s.soft_fallback = false;
  s.name = "none";
  return correct_overlaps(constraints, systems, s);
}

}  // namespace fdaqc
