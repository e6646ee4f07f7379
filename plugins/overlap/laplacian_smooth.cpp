#include "plugins/overlap/laplacian_smooth.h"

#include "fdaqc/config/yaml_fields.h"

namespace fdaqc {

LaplacianTruncation::LaplacianTruncation(const Options& options) : options_(options) {
  config::validate_options(options_, "laplacian_smooth");
}

bool LaplacianTruncation::propose(const CorrectionState& state, BeltramiField& next) const {
  BeltramiField truncated;
  truncate_beltrami(state.mu, options_.delta, false, truncated);
  smooth_beltrami_laplacian(state.mesh, truncated, options_.passes, next);
  return true;
}

}  // namespace fdaqc
