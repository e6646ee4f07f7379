#include "plugins/beltrami/lbs_cholmod.h"

#include <cholmod.h>

#include <sstream>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/qc/lbs.h"

namespace fdaqc {

namespace {

/// One prepared system: the reduced pattern, CHOLMOD's symbolic factor (analysed once) and the
/// numeric factor of the last μ.
class CholmodSystem final : public BeltramiSystem {
 public:
  CholmodSystem(const TriMesh& mesh, const std::vector<int>& constrained,
                const LbsCholmod::Options& options)
      : assembly_(mesh, constrained) {
    cholmod_start(&common_);
    common_.print = 0;
    common_.error_handler = nullptr;  // errors surface through common_.status
    const bool supernodal =
        options.mode == "supernodal" ||
        (options.mode == "auto" && assembly_.n_free() >= options.supernodal_above);
    common_.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    common_.final_ll = supernodal ? 1 : 0;  // simplicial stays LDLᵀ
    if (options.ordering == "amd") {
      common_.nmethods = 1;
      common_.method[0].ordering = CHOLMOD_AMD;
      common_.postorder = 1;
    }
    view_matrix();
    factor_ = cholmod_analyze(&matrix_, &common_);
    if (!factor_ || common_.status < CHOLMOD_OK) {
      const int status = common_.status;
      cholmod_finish(&common_);
      throw SolverError("lbs_cholmod: symbolic analysis failed (CHOLMOD status " +
                        std::to_string(status) + ")");
    }
    const Eigen::Index n = assembly_.n_free();
    rhs_.resize(n, 2);
    solution_.resize(n, 2);
    rhs_dense_ = cholmod_dense{};
    rhs_dense_.nrow = static_cast<size_t>(n);
    rhs_dense_.ncol = 2;
    rhs_dense_.nzmax = static_cast<size_t>(2 * n);
    rhs_dense_.d = static_cast<size_t>(n);
    rhs_dense_.x = rhs_.data();
    rhs_dense_.xtype = CHOLMOD_REAL;
    rhs_dense_.dtype = CHOLMOD_DOUBLE;
  }

  ~CholmodSystem() override {
    if (x_) cholmod_free_dense(&x_, &common_);
    if (y_) cholmod_free_dense(&y_, &common_);
    if (e_) cholmod_free_dense(&e_, &common_);
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }

  CholmodSystem(const CholmodSystem&) = delete;
  CholmodSystem& operator=(const CholmodSystem&) = delete;

  Status solve(const BeltramiField& mu, const Points2& values, Points2& mapped) override {
    if (!factored_ || mu.size() != last_mu_.size() || mu != last_mu_) {
      assembly_.refill(mu);  // throws InputError for |μ| ≥ 1
      factorize();
      last_mu_ = mu;
    }
    assembly_.right_hand_side(values, rhs_);
    // cholmod_solve2 reuses x_, y_, e_ between calls: no allocation after the first solve.
    if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs_dense_, nullptr, &x_, nullptr, &y_, &e_,
                        &common_) ||
        common_.status < CHOLMOD_OK)
      throw SolverError("lbs_cholmod: solve failed (CHOLMOD status " +
                        std::to_string(common_.status) + ")");
    const double* x = static_cast<const double*>(x_->x);
    const Eigen::Index n = assembly_.n_free();
    for (Eigen::Index k = 0; k < n; ++k) {
      solution_(k, 0) = x[k];
      solution_(k, 1) = x[k + static_cast<Eigen::Index>(x_->d)];
    }
    assembly_.scatter(solution_, values, mapped);
    return Status::kSuccess;
  }

 private:
  void view_matrix() {
    auto& k = assembly_.reduced_matrix();
    matrix_ = cholmod_sparse{};
    matrix_.nrow = static_cast<size_t>(k.rows());
    matrix_.ncol = static_cast<size_t>(k.cols());
    matrix_.nzmax = static_cast<size_t>(k.nonZeros());
    matrix_.p = k.outerIndexPtr();
    matrix_.i = k.innerIndexPtr();
    matrix_.x = k.valuePtr();
    matrix_.stype = 1;  // symmetric, upper triangle used (both are stored)
    matrix_.itype = CHOLMOD_INT;
    matrix_.xtype = CHOLMOD_REAL;
    matrix_.dtype = CHOLMOD_DOUBLE;
    matrix_.sorted = 1;
    matrix_.packed = 1;
  }

  void factorize() {
    factored_ = false;
    if (!cholmod_factorize(&matrix_, factor_, &common_) || common_.status < CHOLMOD_OK)
      throw SolverError("lbs_cholmod: numeric factorisation failed (CHOLMOD status " +
                        std::to_string(common_.status) + ")");
    if (common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n) {
      std::ostringstream s;
      s << "lbs_cholmod: the reduced LBS matrix is not positive definite (column " << factor_->minor
        << " of " << factor_->n
        << "); a free vertex is probably not connected to a constrained one";
      throw SolverError(s.str());
    }
    factored_ = true;
  }

  LbsAssembly assembly_;
  cholmod_common common_{};
  cholmod_sparse matrix_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense rhs_dense_{};
  cholmod_dense* x_ = nullptr;
  cholmod_dense* y_ = nullptr;
  cholmod_dense* e_ = nullptr;
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> solution_;
  BeltramiField last_mu_;
  bool factored_ = false;
};

}  // namespace

LbsCholmod::LbsCholmod(const Options& options) : options_(options) {
  config::validate_options(options_, "lbs_cholmod");
}

std::unique_ptr<BeltramiSystem> LbsCholmod::prepare(const TriMesh& mesh,
                                                    const std::vector<int>& constrained) const {
  return std::make_unique<CholmodSystem>(mesh, constrained, options_);
}

}  // namespace fdaqc
