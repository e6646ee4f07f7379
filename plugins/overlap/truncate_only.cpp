#include "plugins/overlap/truncate_only.h"

#include "fdaqc/config/yaml_fields.h"

namespace fdaqc {

PlainTruncation::PlainTruncation(const Options& options) : options_(options) {
  config::validate_options(options_, "truncate_only");
}

bool PlainTruncation::propose(const CorrectionState& state, BeltramiField& next) const {
  truncate_beltrami(state.mu, options_.delta, false, next);
  return true;
}

}  // namespace fdaqc
