#include "plugins/overlap/truncate_smooth.h"

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

TruncateSmooth::TruncateSmooth(const Options& options) : options_(options) {
  config::validate_options(options_, "truncate_smooth");
}

MapResult TruncateSmooth::correct(const MapConstraints& constraints, LbsSystems& systems) const {
  CorrectionSettings s = options_.settings("truncate_smooth");
  s.smooth = true;
  return correct_overlaps(constraints, systems, s);
}

}  // namespace fdaqc
