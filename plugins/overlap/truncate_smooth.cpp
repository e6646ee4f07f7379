#include "plugins/overlap/truncate_smooth.h"

#include "fdaqc/config/yaml_fields.h"

namespace fdaqc {

MeanAbsTruncation::MeanAbsTruncation(const Options& options) : options_(options) {
  config::validate_options(options_, "truncate_smooth");
}

bool MeanAbsTruncation::propose(const CorrectionState& state, BeltramiField& next) const {
  truncate_beltrami(state.mu, options_.delta, true, next);
  return true;
}

}  // namespace fdaqc
