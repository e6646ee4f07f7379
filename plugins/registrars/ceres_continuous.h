#pragma once
// ceres_continuous (docs/method.md §3.5.3): starts from a DP registrar's result and refines the
// rotation θ, a continuous seed shift m and a smooth warp correction
//   γ' = γ0'·exp(u) / ∫γ0'·exp(u),   u(t) = Σ_{j=1..K} a_j cos 2πjt + b_j sin 2πjt,
// by L-BFGS (Ceres GradientProblemSolver) on the EXACT inner product of the one SRVF model
// (WarpEvaluator; γ piecewise linear on the source grid), i.e. it optimises the quantity it
// reports (docs/method.md §3.5 caution). The refinement is accepted only if that inner product
// improves, so the result is never worse than the initialiser's. It cannot fix a wrong seed.
// The target is taken re-sampled from its outline at the initialiser's continuous start point,
// and after L-BFGS the start offset is re-optimised by re-sampling (docs/registration.md).
#include <memory>
#include <string>

#include "fdaqc/config/fields.h"
#include "fdaqc/curve/dp.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

class CeresContinuousRegistrar : public CurveRegistrar {
 public:
  struct Options {
    std::string initializer = "shift_sparse_dp";  // DP registrar giving seed, θ and γ0
    int max_step = 7;          // DP step-set size M of the initialiser (docs/method.md §3.3)
    int warp_terms = 12;       // K: Fourier terms of the log-slope correction u
    int max_iterations = 200;  // L-BFGS iteration cap
    double function_tolerance = 1e-12;  // relative change of the objective that stops L-BFGS
    int kicks = 8;
    int restarts = 8;           // L-BFGS restarts from where it stopped, while they still gain
    bool refine_shift = true;   // optimise the continuous seed shift m
    int offset_candidates = 3;  // initialiser's continuous start-point candidates (0: off, and
                                // no start-offset search after L-BFGS either)
    template <class V>
    void visit(V& v) {
      v.choice("initializer", initializer, "DP registrar that provides the starting point",
               {"shift_sparse_dp", "full_dp"});
      v.field("max_step", max_step, "DP step-set size M of the initialiser", config::Range{1, 20});
      v.field("warp_terms", warp_terms, "Fourier terms K of the warp correction",
              config::Range{0, 200});
      v.field("max_iterations", max_iterations, "L-BFGS iteration cap", config::Range{0, 100000});
      v.field("kicks", kicks, "L-BFGS runs from perturbations of the stall point",
              config::Range{0, 1000});
      v.field("restarts", restarts,
              "L-BFGS restarts (fresh memory) from where the previous run stopped, while a restart "
              "still lowers the objective",
              config::Range{0, 1000});
      v.field("function_tolerance", function_tolerance,
              "relative objective change that stops L-BFGS", config::Range{0, 1});
      v.field("refine_shift", refine_shift, "optimise the continuous seed shift");
      v.field("offset_candidates", offset_candidates,
              "distinct best candidates of the initialiser whose start point is refined "
              "continuously; 0: integer start points and no start-offset search after L-BFGS",
              config::Range{0, 1000});
    }
  };

  explicit CeresContinuousRegistrar(const Options& options);
  /// Ceres' version, for provenance.json.
  static std::string library_version();
  ~CeresContinuousRegistrar() override;
  RegistrationResult register_pair(const SrvfCurve& source, const SrvfCurve& target) const override;
  /// Boundary landmarks: the initialiser's constrained registration (its segment-wise DP),
  /// returned as it is. The smooth warp correction is not run: its log-slope u(t) is
  /// normalised over the whole curve and would move the correspondence off the landmark pairs.
  RegistrationResult register_constrained(const SrvfCurve& source, const SrvfCurve& target,
                                          const BoundaryLandmarks& landmarks,
                                          const std::string& who) const override;

 private:
  Options options_;
  std::unique_ptr<CurveRegistrar> initializer_;
  DpKernel kernel_;  ///< only for DpPairSolver's start-offset search (no DP is run)
};

}  // namespace fdaqc
