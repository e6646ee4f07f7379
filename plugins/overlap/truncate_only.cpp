#include "plugins/overlap/truncate_only.h"

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

TruncateOnly::TruncateOnly(const Options& options) : options_(options) {
  config::validate_options(options_, "truncate_only");
}

MapResult TruncateOnly::correct(const MapConstraints& constraints, LbsSystems& systems) const {
  return correct_overlaps(constraints, systems, options_.settings("truncate_only"));
}

}  // namespace fdaqc
