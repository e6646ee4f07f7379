#include "plugins/overlap/laplacian_smooth.h"

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

LaplacianSmooth::LaplacianSmooth(const Options& options) : options_(options) {
  config::validate_options(options_, "laplacian_smooth");
}

MapResult LaplacianSmooth::correct(const MapConstraints& constraints, LbsSystems& systems) const {
  CorrectionSettings s = options_.settings("laplacian_smooth");
  s.laplacian_passes = options_.passes;
  return correct_overlaps(constraints, systems, s);
}

}  // namespace fdaqc
