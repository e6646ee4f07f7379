#pragma once
// Result of a quasi-conformal map of a source mesh (docs/method.md §5 "MapResult").
#include <string>
#include <vector>

#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/status.h"
#include "fdaqc/core/types.h"

namespace fdaqc {

/// One iteration of an overlap corrector.
struct CorrectionIteration {
  int iteration = 0;      ///< 0 = the first (μ = 0) solve
  int flipped_faces = 0;  ///< faces with |μ| ≥ 1 (non-finite μ counts as flipped)
  double mean_abs_mu = 0.0;
  double max_abs_mu = 0.0;  ///< over faces with finite μ
};

struct MapResult {
  Points2 mapped;         ///< #V by 2 image of every source vertex
  BeltramiField mu;       ///< #F Beltrami coefficient of the final map
  int flipped_faces = 0;  ///< faces with |μ| ≥ 1 in the final map
  double max_abs_mu = 0.0;
  double mean_abs_mu = 0.0;            ///< = d_QC (paper eq. dqc)
  Eigen::VectorXd landmark_residuals;  ///< #L |f(p_k) - target_k| in target units
  int iterations = 0;                  ///< corrector iterations after the first solve
  std::vector<CorrectionIteration> log;
  std::string
      branch;  ///< "no_overlap", "corrected", "untangled", "fallback_soft_landmarks", "cap", "none"
  bool boundary_in_order = true;  ///< the boundary loop's image keeps its cyclic order
  Status status = Status::kSuccess;
  std::string message;

  /// Bijective only if no face is flipped and the boundary is mapped in order (docs/method.md §5).
  bool bijective() const { return flipped_faces == 0 && boundary_in_order; }
};

}  // namespace fdaqc
