#pragma once
// One specimen of a collection: its outline, optional landmarks, label and where it came from.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/landmarks.h"

namespace fdaqc {

/// How the specimen's coordinates relate to the pixels of its source image, so results can be
/// drawn back over the image: x_img = x / scale, y_img = (image_height - 1) - y / scale.
struct ImageFrame {
  int width = 0;
  int height = 0;
  double scale = 1.0;  ///< units per pixel applied to the coordinates (1 = pixels)
  std::string image_path;
};

struct Specimen {
  std::string id;
  std::string label;              ///< group label, used only for scoring
  std::string source;             ///< file (and record) the outline came from
  ClosedCurve outline;            ///< counter-clockwise after loading
  bool outline_reversed = false;  ///< true if loading reversed the outline to make it CCW
  Landmarks landmarks;            ///< interior landmarks (may be empty)
  std::vector<int> outline_landmark_indices;  ///< landmarks given as outline indices (0-based)
  /// #B by 2 landmarks ON the outline (dataset.boundary_landmarks), in the specimen's coordinates:
  /// constraints of the boundary registration (docs/registration.md), not interior landmarks.
  Points2 boundary_landmarks = Points2(0, 2);
  double scale = 1.0;  ///< units per pixel already applied (TPS SCALE=, pixel size)
  /// Manifest columns other than the reserved ones (sex, side, site, ...), in column order.
  std::vector<std::pair<std::string, std::string>> covariates;
  std::optional<ImageFrame> frame;
};

}  // namespace fdaqc
