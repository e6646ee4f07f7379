#pragma once
// `lbs_iterative`: Linear Beltrami Solver by preconditioned conjugate gradients (docs/method.md
// §5), Eigen ConjugateGradient on the SPD reduced system. The preconditioner's pattern analysis is
// done once in prepare(); its numeric part is recomputed when μ changes; each solve is warm-started
// from the previous solution of the same system.
#include <string>

#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/beltrami_solver.h"

namespace fdaqc {

class LbsIterative final : public BeltramiSolver {
 public:
  struct Options {
    // Relative residual |K x - b| / |b| at which CG stops (per coordinate).
    double tolerance = 1e-10;
    // CG iteration cap; 0 = 2·(free vertices). Reaching it gives Status::kNoConvergence.
    int max_iterations = 0;
    // Preconditioner: ichol (incomplete Cholesky with AMD ordering) or jacobi (diagonal).
    std::string preconditioner = "ichol";
    // Start CG from the previous solution of the same system (pairwise runs, corrector loops).
    bool warm_start = true;
    template <class V>
    void visit(V& v) {
      v.field("tolerance", tolerance, "relative residual at which CG stops",
              config::Range{0.0, 1.0, true, true});
      v.field("max_iterations", max_iterations, "CG iteration cap (0 = 2 x free vertices)",
              config::Range{0, 1e9});
      v.choice("preconditioner", preconditioner, "CG preconditioner", {"ichol", "jacobi"});
      v.field("warm_start", warm_start, "start from the previous solution");
    }
  };

  explicit LbsIterative(const Options& options);
  /// See BeltramiSolver::prepare. Throws InputError for bad indices.
  std::unique_ptr<BeltramiSystem> prepare(const TriMesh& mesh,
                                          const std::vector<int>& constrained) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
