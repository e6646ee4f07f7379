#pragma once
// Building blocks of the DP registrars (docs/method.md §3.3–3.5): one object per register_pair()
// call holding the Gram buffer, DP workspace, rigid table and exact evaluator for one pair. Not
// shared between threads (registrars create one per call, so register_pair stays const and
// thread-safe).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/curve/dp.h"
#include "fdaqc/curve/registration_result.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/curve/rigid.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/curve/warp.h"

namespace fdaqc {

/// Throws InputError naming `who` unless both shapes are prepared (SrvfCurve with q_complex)
/// and source.size() == target.size() >= 16.
void check_registration_inputs(const SrvfCurve& source, const SrvfCurve& target,
                               const std::string& who);

/// Golden-section evaluations of the start-offset search: bracket ±1 sample → 2·0.618^19 ≈
/// 2e-4 samples, where F is flat to ~1e-9 (quadratic near its maximum).
constexpr int kOffsetSearchEvaluations = 20;
/// Fewer for the screen of candidates (bracket ≈ 6e-3 samples), which only ranks them.
constexpr int kOffsetScreenEvaluations = 12;
/// Screened candidates are refined with DPs only if their screened F is within this of the
/// best screened F: a DP re-run at a refined offset moves F by far less on the test shapes
/// and MPEG-7, so a candidate further behind cannot win (docs/registration.md).
constexpr double kOffsetRefineMargin = 5e-3;

/// A registration candidate: seed, rotation, warp and its exact score. The target's start point is
/// at seed + fraction samples; fraction != 0 only after refine_offset(), and then the score is
/// taken against the target re-sampled from its outline there (srvf_curve_at_offset()).
struct SeedCandidate {
  int seed = 0;
  double fraction = 0.0;  ///< continuous part of the start offset, in samples, in [0,1)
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
  /// With `band_every_round`, every round is a strip DP in `band` (full grid only if no path
  /// fits), for refinements that stay near a known warp.
  SeedCandidate solve_seed(int seed, double theta, int rounds, const DpBand* band = nullptr,
                           bool band_every_round = false);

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
  /// the best of them; returns the best of all, never worse than `c`. With `half_width` > 0
  /// the offset DPs run on the strip of that half-width around c's warp (a rotation offset of
  /// a few hundredths of a radian moves the optimal warp little) and only the further rounds,
  /// if an offset won, on the full grid.
  SeedCandidate polish_rotation(const SeedCandidate& c, const std::vector<double>& offsets,
                                int rounds, int half_width = 0);

  /// The exact score and refitted rotation of a warp at a seed (no DP).
  SeedCandidate score_warp(int seed, const Eigen::VectorXd& gamma) const;

  /// The exact score and refitted rotation of `gamma` against the target re-sampled from its
  /// outline with the first sample at `offset` samples (any real; docs/registration.md).
  SeedCandidate score_at_offset(double offset, const Eigen::VectorXd& gamma);

  /// The start offset (samples) in [centre - 1, centre + 1] maximising score_at_offset() at the
  /// fixed warp, by golden-section search with `evaluations` ≥ 2 evaluations (final bracket
  /// 2·0.618^(evaluations-1) samples).
  SeedCandidate best_offset(double centre, const Eigen::VectorXd& gamma,
                            int evaluations = kOffsetSearchEvaluations);

  /// Continuous start point (docs/registration.md): from candidate `c`, alternates (1) the
  /// start offset maximised over c's offset ± 1 sample by golden-section search at the fixed
  /// warp, the target re-sampled from its outline at each trial offset (exact on the polygon),
  /// rotation refit in closed form, and (2) solve_seed() at that offset (first DP in a strip of
  /// `strip_half_width` around the warp, up to `rounds` rounds), for at most `iterations`
  /// alternations while the score improves. Never worse than `c`.
  SeedCandidate refine_offset(const SeedCandidate& c, int rounds, int strip_half_width,
                              int iterations = 2);

  /// RegistrationResult of a candidate (shift = (seed + fraction)/N).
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
  std::optional<ArcLengthSampler> target_outline_;  ///< built on the first refine_offset()
};

/// Keeps candidates (best first) whose seeds are more than `min_separation` samples apart
/// (circularly, on N samples), at most `count` of them: the distinct local optima whose start
/// point is refined (the runner-up of a near-symmetric shape may be the true match).
std::vector<SeedCandidate> distinct_candidates(std::vector<SeedCandidate> candidates, int n,
                                               int count, int min_separation);

/// Fills the derived fields of a result: rotation_matrix from rotation (θ wrapped to (-π, π]),
/// distance = arccos(clamp(inner_product, -1, 1)).
void finish_result(RegistrationResult& r);

}  // namespace fdaqc
