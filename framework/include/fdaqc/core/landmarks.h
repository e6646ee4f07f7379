#pragma once
// Interior or boundary landmarks of one specimen, in the specimen's own coordinates (y up).
#include <string>
#include <vector>

#include "fdaqc/core/types.h"

namespace fdaqc {

struct Landmarks {
  Points2 points;              ///< #L by 2; rows of missing landmarks hold NaN
  std::vector<bool> missing;   ///< #L; true where the source marked the landmark missing
  std::vector<std::string> names;  ///< optional names, empty or #L

  Eigen::Index size() const { return points.rows(); }
  bool any_missing() const;
};

}  // namespace fdaqc
