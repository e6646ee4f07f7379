#include "plugins/overlap/truncate_smooth.h"

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

TruncateSmooth::TruncateSmooth(const Options& options) : options_(options) {
  config::validate_options(options_, "truncate_smooth");
}

MapResult TruncateSmooth::correct(const MapConstraints& constraints, LbsSystems& systems) const {
  CorrectionSettings s;
  s.delta = options_.delta;
  s.max_iterations = options_.max_iterations;
  s.soft_fallback = options_.soft_fallback;
  s.smooth = true;
  s.untangle_rounds = options_.untangle_rounds;
  s.name = "truncate_smooth";
  return correct_overlaps(constraints, systems, s);
}

}  // namespace fdaqc
