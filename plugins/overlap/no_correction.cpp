#include "plugins/overlap/no_correction.h"

namespace fdaqc {

NoUpdate::NoUpdate(const Options&) {}

CorrectionLoop NoUpdate::loop() const {
  CorrectionLoop l;
  l.max_iterations = 0;
  l.soft_fallback = false;
  l.name = "none";
  return l;
}

bool NoUpdate::propose(const CorrectionState&, BeltramiField&) const { return false; }

}  // namespace fdaqc
