#include "plugins/beltrami/lbs_iterative.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/qc/lbs.h"

namespace fdaqc {

namespace {

using SparseD = Eigen::SparseMatrix<double>;
using IcholCg = Eigen::ConjugateGradient<
    SparseD, Eigen::Lower | Eigen::Upper,
    Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>;
using JacobiCg = Eigen::ConjugateGradient<SparseD, Eigen::Lower | Eigen::Upper,
                                          Eigen::DiagonalPreconditioner<double>>;

/// One prepared system: reduced pattern, preconditioner pattern (analysed once), warm start.
template <class Cg>
class CgSystem final : public BeltramiSystem {
 public:
  CgSystem(const TriMesh& mesh, const std::vector<int>& constrained,
           const LbsIterative::Options& options)
      : assembly_(mesh, constrained), options_(options) {
    cg_.analyzePattern(assembly_.reduced_matrix());
    cg_.setTolerance(options.tolerance);
    cg_.setMaxIterations(options.max_iterations > 0
                             ? options.max_iterations
                             : static_cast<int>(2 * std::max<Eigen::Index>(assembly_.n_free(), 1)));
    rhs_.resize(assembly_.n_free(), 2);
    solution_ = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(assembly_.n_free(), 2);
    column_.resize(assembly_.n_free());
  }

  Status solve(const BeltramiField& mu, const Points2& values, Points2& mapped) override {
    if (!factored_ || mu.size() != last_mu_.size() || mu != last_mu_) {
      assembly_.refill(mu);  // throws InputError for |μ| ≥ 1
      factored_ = false;
      cg_.factorize(assembly_.reduced_matrix());
      if (cg_.info() != Eigen::Success)
        throw SolverError("lbs_iterative: preconditioner computation failed");
      last_mu_ = mu;
      factored_ = true;
    }
    assembly_.right_hand_side(values, rhs_);
    if (!options_.warm_start) solution_.setZero();
    Status status = Status::kSuccess;
    for (int c = 0; c < 2; ++c) {
      column_ = cg_.solveWithGuess(rhs_.col(c), solution_.col(c));
      if (cg_.info() != Eigen::Success) status = Status::kNoConvergence;
      solution_.col(c) = column_;
    }
    if (!solution_.allFinite()) {
      solution_.setZero();
      throw SolverError("lbs_iterative: CG produced a non-finite solution");
    }
    assembly_.scatter(solution_, values, mapped);
    return status;
  }

 private:
  LbsAssembly assembly_;
  LbsIterative::Options options_;
  Cg cg_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> solution_;
  Eigen::VectorXd column_;
  BeltramiField last_mu_;
  bool factored_ = false;
};

}  // namespace

LbsIterative::LbsIterative(const Options& options) : options_(options) {
  config::validate_options(options_, "lbs_iterative");
}

std::unique_ptr<BeltramiSystem> LbsIterative::prepare(const TriMesh& mesh,
                                                      const std::vector<int>& constrained) const {
  if (options_.preconditioner == "jacobi")
    return std::make_unique<CgSystem<JacobiCg>>(mesh, constrained, options_);
  return std::make_unique<CgSystem<IcholCg>>(mesh, constrained, options_);
}

}  // namespace fdaqc
