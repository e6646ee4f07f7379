#include "plugins/overlap/truncate_only.h"

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

TruncateOnly::TruncateOnly(const Options& options) : options_(options) {
  config::validate_options(options_, "truncate_only");
}

MapResult TruncateOnly::correct(const MapConstraints& constraints, LbsSystems& systems) const {
  CorrectionSettings s;
  s.delta = options_.delta;
  s.max_iterations = options_.max_iterations;
  s.soft_fallback = options_.soft_fallback;
  s.smooth = false;
  s.untangle_rounds = options_.untangle_rounds;
  s.name = "truncate_only";
  return correct_overlaps(constraints, systems, s);
}

}  // namespace fdaqc
