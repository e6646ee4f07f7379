#include "plugins/beltrami/lbs_cholmod.h"

#include <cholmod.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/qc/lbs.h"

namespace fdaqc {

namespace {

bool all_zero(const BeltramiField& mu) {
  for (Eigen::Index t = 0; t < mu.size(); ++t)
    if (mu[t] != Complex(0.0, 0.0)) return false;
  return true;
}

/// One prepared system: the reduced pattern, CHOLMOD's symbolic factor (analysed once), the
/// numeric factor of μ = 0 and the numeric factor of the last other μ. The μ = 0 factor is kept
/// apart because every map of a pairwise run starts with a μ = 0 solve on the same source
/// (docs/method.md §5 "reuse in pairwise runs"): after an overlap correction the next target then
/// needs no refactorisation.
///
/// The reduced matrix is assembled already in CHOLMOD's fill-reducing order and factored with the
/// natural ordering, so cholmod_factorize uses it as it is: with a permutation in the factor it
/// would form triu(P K P') by two transposes (one for a lower-stored matrix) at every
/// refactorisation. Both triangles are stored, so the simplicial factorisation (which reads the
/// upper triangle) gets stype > 0 and the supernodal one (which reads the lower) stype < 0; the
/// factor, its entries and the solutions are those of the permuted factorisation.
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
    if (options.ordering != "best") {
      common_.nmethods = 1;
      common_.method[0].ordering = options.ordering == "metis"    ? CHOLMOD_METIS
                                   : options.ordering == "nesdis" ? CHOLMOD_NESDIS
                                                                  : CHOLMOD_AMD;
      common_.postorder = 1;
    }
    supernodal_ = supernodal;
    view_matrix();
    // The fill-reducing ordering (with its postorder), then the matrix assembled in that order
    // and analysed again with the natural ordering: the same elimination tree and factor pattern.
    factor_ = cholmod_analyze(&matrix_, &common_);
    if (factor_ && common_.status >= CHOLMOD_OK && factor_->ordering != CHOLMOD_NATURAL) {
      const int* perm = static_cast<const int*>(factor_->Perm);
      const std::vector<int> order(perm, perm + factor_->n);
      cholmod_free_factor(&factor_, &common_);
      assembly_ = LbsAssembly(mesh, constrained, order);
      view_matrix();
      common_.nmethods = 1;
      common_.method[0].ordering = CHOLMOD_NATURAL;
      common_.postorder = 0;  // the order is postordered already
      factor_ = cholmod_analyze(&matrix_, &common_);
      if (factor_ && factor_->Perm) {
        const int* p = static_cast<const int*>(factor_->Perm);
        for (size_t k = 0; k < factor_->n; ++k)
          if (p[k] != static_cast<int>(k)) {
            cholmod_free_factor(&factor_, &common_);
            cholmod_finish(&common_);
            throw SolverError("lbs_cholmod: the natural ordering of the permuted matrix is not " +
                              std::string("the identity (CHOLMOD postordered it)"));
          }
      }
    }
    if (factor_) zero_factor_ = cholmod_copy_factor(factor_, &common_);
    if (!factor_ || !zero_factor_ || common_.status < CHOLMOD_OK ||
        factor_->ordering != CHOLMOD_NATURAL) {
      const int status = common_.status;
      if (factor_) cholmod_free_factor(&factor_, &common_);
      if (zero_factor_) cholmod_free_factor(&zero_factor_, &common_);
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
    if (zero_factor_) cholmod_free_factor(&zero_factor_, &common_);
    cholmod_finish(&common_);
  }

  CholmodSystem(const CholmodSystem&) = delete;
  CholmodSystem& operator=(const CholmodSystem&) = delete;

  Status solve(const BeltramiField& mu, const Points2& values, Points2& mapped) override {
    // The right-hand side -K_IC(μ) g must use the K_IC of the factor's μ: both are kept.
    cholmod_factor* use = factor_;
    if (mu.size() == assembly_.n_faces() && all_zero(mu)) {
      if (!zero_factored_) {
        coupling_ = Coupling::kNone;
        assembly_.refill_zero();
        factorize(zero_factor_);
        save_coupling(kic_zero_);
        zero_factored_ = true;
      } else if (coupling_ != Coupling::kZero) {
        restore_coupling(kic_zero_);
      }
      coupling_ = Coupling::kZero;
      use = zero_factor_;
    } else {
      if (!factored_ || mu.size() != last_mu_.size() || mu != last_mu_) {
        factored_ = false;
        coupling_ = Coupling::kNone;
        assembly_.refill(mu);  // throws InputError for |μ| ≥ 1
        factorize(factor_);
        save_coupling(kic_mu_);
        factored_ = true;
        last_mu_ = mu;
      } else if (coupling_ != Coupling::kMu) {
        restore_coupling(kic_mu_);
      }
      coupling_ = Coupling::kMu;
    }
    assembly_.right_hand_side(values, rhs_);
    // cholmod_solve2 reuses x_, y_, e_ between calls: no allocation after the first solve.
    // Both coordinates are one 2-column right-hand side (one pass over the factor).
    if (!cholmod_solve2(CHOLMOD_A, use, &rhs_dense_, nullptr, &x_, nullptr, &y_, &e_, &common_) ||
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
    // Both triangles are stored; the one the factorisation reads (see the class comment).
    matrix_.stype = supernodal_ ? -1 : 1;
    matrix_.itype = CHOLMOD_INT;
    matrix_.xtype = CHOLMOD_REAL;
    matrix_.dtype = CHOLMOD_DOUBLE;
    matrix_.sorted = 1;
    matrix_.packed = 1;
  }

  void save_coupling(std::vector<double>& to) const {
    const auto& k = assembly_.coupling_matrix();
    to.assign(k.valuePtr(), k.valuePtr() + k.nonZeros());
  }
  void restore_coupling(const std::vector<double>& from) {
    std::copy(from.begin(), from.end(), assembly_.coupling_matrix().valuePtr());
  }

  // Numeric factorisation of the current values of the reduced matrix into `factor`.
  void factorize(cholmod_factor* factor) {
    if (!cholmod_factorize(&matrix_, factor, &common_) || common_.status < CHOLMOD_OK)
      throw SolverError("lbs_cholmod: numeric factorisation failed (CHOLMOD status " +
                        std::to_string(common_.status) + ")");
    if (common_.status == CHOLMOD_NOT_POSDEF || factor->minor < factor->n) {
      std::ostringstream s;
      s << "lbs_cholmod: the reduced LBS matrix is not positive definite (column " << factor->minor
        << " of " << factor->n << "); a free vertex is probably not connected to a constrained one";
      throw SolverError(s.str());
    }
  }

  LbsAssembly assembly_;
  bool supernodal_ = false;
  cholmod_common common_{};
  cholmod_sparse matrix_{};
  cholmod_factor* factor_ = nullptr;       ///< numeric factor of last_mu_ (when factored_)
  cholmod_factor* zero_factor_ = nullptr;  ///< numeric factor of μ = 0 (when zero_factored_)
  cholmod_dense rhs_dense_{};
  cholmod_dense* x_ = nullptr;
  cholmod_dense* y_ = nullptr;
  cholmod_dense* e_ = nullptr;
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> solution_;
  BeltramiField last_mu_;
  bool factored_ = false;
  bool zero_factored_ = false;
  /// Which μ the K_IC values in assembly_ belong to.
  enum class Coupling { kNone, kZero, kMu } coupling_ = Coupling::kNone;
  std::vector<double> kic_zero_, kic_mu_;
};

}  // namespace

std::string LbsCholmod::library_version() {
  return std::to_string(CHOLMOD_MAIN_VERSION) + "." + std::to_string(CHOLMOD_SUB_VERSION) + "." +
         std::to_string(CHOLMOD_SUBSUB_VERSION);
}

LbsCholmod::LbsCholmod(const Options& options) : options_(options) {
  config::validate_options(options_, "lbs_cholmod");
}

std::unique_ptr<BeltramiSystem> LbsCholmod::prepare(const TriMesh& mesh,
                                                    const std::vector<int>& constrained) const {
  return std::make_unique<CholmodSystem>(mesh, constrained, options_);
}

}  // namespace fdaqc
