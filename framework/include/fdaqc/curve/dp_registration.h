#pragma once
// Building blocks of the DP registrars (docs/method.md §3.3–3.5): one object per register_pair()
// call holding the Gram buffer, DP workspace, rigid table and exact evaluator for one pair. Not
// shared between threads (registrars create one per call, so register_pair stays const and
// thread-safe).
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/curve/dp.h"
#include "fdaqc/curve/registration_result.h"
#include "fdaqc/curve/rigid.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/curve/warp.h"

namespace fdaqc {

/// Throws InputError naming `who` unless both shapes are prepared (SrvfCurve with q_complex)
/// and source.size() == target.size() >= 16.
void check_registration_inputs(const SrvfCurve& source, const SrvfCurve& target,
                               const std::string& who);

/// A registration candidate: integer seed, rotation, warp and its exact score.
struct SeedCandidate {
  int seed = 0;
  double theta = 0.0;
  Eigen::VectorXd gamma;                                    ///< N+1 samples
  double score = -std::numeric_limits<double>::infinity();  ///< exact F (one SRVF model)
  bool valid() const { return gamma.size() > 0; }
};

class DpPairSolver {
 public:
  /// Score gain (in F = inner product) below which the refit rounds stop.
  static constexpr double kRoundTolerance = 1e-10;
  /// Cap of the secant (Aitken) step of the rotation rounds, in multiples of the plain step.
  static constexpr double kMaxExtrapolation = 8.0;

  /// Keeps references to the shapes and the kernel: they must outlive the solver.
  /// Throws InputError as check_registration_inputs().
  DpPairSolver(const SrvfCurve& source, const SrvfCurve& target, const DpKernel& kernel);

  int size() const { return n_; }
  const RigidShiftTable& rigid() const { return rigid_; }
  const WarpEvaluator& evaluator() const { return evaluator_; }
  int dp_calls() const { return dp_calls_; }

  /// Up to `rounds` ≥ 1 DPs at integer seed `seed` starting from rotation `theta`: each DP is
  /// followed by the closed-form rotation refit θ = -arg C(path) (docs/method.md §3.4), and the
  /// next round reruns the DP at a new θ (the refitted θ, or a secant step towards the fixed point
  /// of the refit, see dp_registration.cpp) while θ moves and the exact score improves by
  /// more than kRoundTolerance. Returns the best (exactly scored) candidate. With `band`, the first
  /// DP is the strip variant; if no path fits the strip it falls back to the full grid.
  SeedCandidate solve_seed(int seed, double theta, int rounds, const DpBand* band = nullptr);

  /// Coarse level for coarse-to-fine seed ranking (docs/method.md §3.5.2): the source SRVF
  /// projected in L2 onto `coarse_n` cells (block averages of the fine cells). Throws InputError
  /// unless 2 ≤ coarse_n ≤ N.
  void set_coarse(int coarse_n);
  int coarse_size() const { return nc_; }

  /// One DP at the coarse level for the integer fine seed `seed` (the target rolled by `seed`,
  /// then block-averaged like the source) at rotation `theta`, followed by the closed-form
  /// rotation refit in the coarse model. Returns seed, refitted θ, the coarse refitted score
  /// |C|/Nc (comparable between seeds, not with fine scores) and the coarse warp interpolated
  /// to the N+1 fine samples (a centre for a fine strip DP). Requires set_coarse().
  SeedCandidate solve_coarse(int seed, double theta);

  /// Rotation polish of a converged candidate: the rotation rounds stop at a fixed point of the
  /// refit, and on MPEG-7 a seed often has several, ~1e-4 rad apart, reached from different
  /// starting θ. One DP + refit from each c.theta + offset, then `rounds` further rounds from
  /// the best of them; returns the best of all, never worse than `c`.
  SeedCandidate polish_rotation(const SeedCandidate& c, const std::vector<double>& offsets,
                                int rounds);

  /// The exact score and refitted rotation of a warp at a seed (no DP).
  SeedCandidate score_warp(int seed, const Eigen::VectorXd& gamma) const;

  /// RegistrationResult of a candidate with an integer seed (shift = seed/N).
  RegistrationResult make_result(const SeedCandidate& c) const;

 private:
  void build_gram(int seed, double theta, const DpBand* band);

  const SrvfCurve& source_;
  const SrvfCurve& target_;
  const DpKernel& kernel_;
  int n_;
  RigidShiftTable rigid_;
  WarpEvaluator evaluator_;
  std::vector<float> rot_x_, rot_y_;  ///< rotated, shifted target cells of the current Gram
  std::vector<float> src_x_, src_y_;  ///< source cells in float
  DpWorkspace workspace_;
  DpPath path_;
  // Coarse level (set_coarse): block-averaged source cells, the current coarse target cells
  // and their running integral, the coarse DP workspace and path.
  int nc_ = 0;
  std::vector<int> block_start_;  ///< fine cell where coarse cell K starts, K = 0..Nc
  std::vector<Complex> src_c_, tgt_c_, tgt_c_cum_;
  std::vector<float> src_cx_, src_cy_, rot_cx_, rot_cy_;
  DpWorkspace workspace_c_;
  DpPath path_c_;
  int dp_calls_ = 0;
};

/// Fills the derived fields of a result: rotation_matrix from rotation (θ wrapped to (-π, π]),
/// distance = arccos(clamp(inner_product, -1, 1)).
void finish_result(RegistrationResult& r);

}  // namespace fdaqc
