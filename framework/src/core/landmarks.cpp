#include "fdaqc/core/landmarks.h"

#include <algorithm>

namespace fdaqc {

bool Landmarks::any_missing() const {
  return std::any_of(missing.begin(), missing.end(), [](bool m) { return m; });
}

}  // namespace fdaqc
