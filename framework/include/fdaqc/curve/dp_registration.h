#pragma once
// Building blocks of the DP registrars (SPEC §3.3–3.5): one object per register_pair() call
// holding the Gram buffer, DP workspace, rigid table and exact evaluator for one pair. Not
// shared between threads (registrars create one per call, so register_pair stays const and
// thread-safe).
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/curve/dp.h"
#include "fdaqc/curve/rigid.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/curve/warp.h"
#include "fdaqc/interfaces/curve_registrar.h"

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
  /// Keeps references to the shapes and the kernel: they must outlive the solver.
  /// Throws InputError as check_registration_inputs().
  DpPairSolver(const SrvfCurve& source, const SrvfCurve& target, const DpKernel& kernel);

  int size() const { return n_; }
  const RigidShiftTable& rigid() const { return rigid_; }
  const WarpEvaluator& evaluator() const { return evaluator_; }
  int dp_calls() const { return dp_calls_; }

  /// `rounds` ≥ 1 DPs at integer seed `seed` starting from rotation `theta`: each DP is
  /// followed by the closed-form rotation refit θ = -arg C(path) (SPEC §3.4), and the next
  /// round reruns the DP at the refitted θ if it moved. Returns the best (exactly scored)
  /// candidate. With `band`, the first DP is the strip variant; if no path fits the strip it
  /// falls back to the full grid.
  SeedCandidate solve_seed(int seed, double theta, int rounds, const DpBand* band = nullptr);

  /// The exact score and refitted rotation of a warp at a seed (no DP).
  SeedCandidate score_warp(int seed, const Eigen::VectorXd& gamma) const;

  /// RegistrationResult of a candidate with an integer seed (shift = seed/N).
  RegistrationResult make_result(const SeedCandidate& c) const;

 private:
  void build_gram(int seed, double theta);

  const SrvfCurve& source_;
  const SrvfCurve& target_;
  const DpKernel& kernel_;
  int n_;
  RigidShiftTable rigid_;
  WarpEvaluator evaluator_;
  std::vector<float> gram_;  ///< N×N row-major
  std::vector<float> rot_x_, rot_y_;
  DpWorkspace workspace_;
  DpPath path_;
  int dp_calls_ = 0;
};

/// Fills the derived fields of a result: rotation_matrix from rotation (θ wrapped to (-π, π]),
/// distance = arccos(clamp(inner_product, -1, 1)).
void finish_result(RegistrationResult& r);

}  // namespace fdaqc
