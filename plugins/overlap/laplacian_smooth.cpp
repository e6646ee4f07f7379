#include "plugins/overlap/laplacian_smooth.h"

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

LaplacianSmooth::LaplacianSmooth(const Options& options) : options_(options) {
  config::validate_options(options_, "laplacian_smooth");
}

MapResult LaplacianSmooth::correct(const MapConstraints& constraints, LbsSystems& systems) const {
  CorrectionSettings s;
  s.delta = options_.delta;
  s.max_iterations = options_.max_iterations;
  s.soft_fallback = options_.soft_fallback;
  s.smooth = false;
  s.laplacian_passes = options_.passes;
  s.untangle_rounds = options_.untangle_rounds;
  s.stall_iterations = options_.stall_iterations;
  s.name = "laplacian_smooth";
  return correct_overlaps(constraints, systems, s);
}

}  // namespace fdaqc
