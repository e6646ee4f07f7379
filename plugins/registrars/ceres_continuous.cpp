// ceres_continuous registrar (docs/method.md §3.5.3).
#include "plugins/registrars/ceres_continuous.h"

#include <ceres/ceres.h>

#include <cmath>
#include <vector>

#include "fdaqc/curve/dp_registration.h"
#include "fdaqc/curve/warp.h"
#include "plugins/registrars/full_dp.h"
#include "plugins/registrars/shift_sparse_dp.h"

namespace fdaqc {

namespace {

// x = [unused, m, a_1..a_K, b_1..b_K]; minimises -max_θ F(θ, s0 + m, γ(x)) with the exact gradient
// (chain rule through γ_k = S_k/S, S_k = Σ_{l<k} e_l, e_l = δ0_l exp(u_l)).
class NegativeInnerProduct final : public ceres::FirstOrderFunction {
 public:
  NegativeInnerProduct(const WarpEvaluator& eval, const Eigen::VectorXd& gamma0, double shift0,
                       int terms, bool refine_shift)
      : eval_(eval), n_(eval.size()), k_(terms), shift0_(shift0), refine_shift_(refine_shift) {
    delta0_.resize(n_);
    for (int l = 0; l < n_; ++l) delta0_[l] = std::max(gamma0[l + 1] - gamma0[l], 1e-12);
    basis_cos_.resize(n_, k_);
    basis_sin_.resize(n_, k_);
    for (int l = 0; l < n_; ++l)
      for (int j = 0; j < k_; ++j) {
        const double a = 2.0 * M_PI * (j + 1) * (l + 0.5) / n_;
        basis_cos_(l, j) = std::cos(a);
        basis_sin_(l, j) = std::sin(a);
      }
    e_.resize(n_);
    gamma_.resize(n_ + 1);
    dgamma_.resize(n_ + 1);
  }

  int NumParameters() const override { return 2 + 2 * k_; }

  // γ(x) into gamma_ (and e_, S); false if the slopes overflow.
  bool warp(const double* x, double& total) const {
    total = 0.0;
    for (int l = 0; l < n_; ++l) {
      double u = 0.0;
      for (int j = 0; j < k_; ++j)
        u += x[2 + j] * basis_cos_(l, j) + x[2 + k_ + j] * basis_sin_(l, j);
      if (!(std::abs(u) < 30.0)) return false;
      e_[l] = delta0_[l] * std::exp(u);
      total += e_[l];
    }
    double run = 0.0;
    gamma_[0] = 0.0;
    for (int l = 0; l < n_; ++l) {
      run += e_[l];
      gamma_[l + 1] = run / total;
    }
    gamma_[n_] = 1.0;
    return true;
  }

  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    double total;
    if (!warp(x, total)) return false;
    const double m = refine_shift_ ? x[1] : 0.0;
    // The rotation is not a free parameter: F is maximised over θ in closed form at every
    // evaluation (θ* = -arg C, docs/method.md §3.4), so the objective is max_θ F = |C|/N. Rotating
    // either input multiplies C by a unit complex number and leaves the objective — and hence
    // the whole L-BFGS path — unchanged up to rounding, which is what makes the refinement
    // rotation invariant (conformance suite). By the envelope theorem the gradient of max_θ F
    // with respect to m and γ is the partial gradient of F at θ*.
    const double theta = best_rotation(eval_.correlation(gamma_, shift0_ + m));
    double d_theta = 0.0, d_shift = 0.0;
    const double f =
        eval_.inner_product_and_gradient(gamma_, shift0_ + m, theta, d_theta, d_shift, dgamma_);
    if (!std::isfinite(f)) return false;
    *cost = -f;
    if (gradient) {
      gradient[0] = 0.0;  // x[0] is unused (see above) and stays at 0
      gradient[1] = refine_shift_ ? -d_shift : 0.0;
      // dF/de_l = (1/S)[Σ_{k>l} G_k - Σ_k G_k γ_k]; dF/du_l = e_l dF/de_l.
      double weighted = 0.0;
      for (int k = 0; k <= n_; ++k) weighted += dgamma_[k] * gamma_[k];
      for (int j = 0; j < 2 * k_; ++j) gradient[2 + j] = 0.0;
      double suffix = 0.0;
      for (int l = n_ - 1; l >= 0; --l) {
        suffix += dgamma_[l + 1];
        const double du = e_[l] * (suffix - weighted) / total;
        for (int j = 0; j < k_; ++j) {
          gradient[2 + j] -= du * basis_cos_(l, j);
          gradient[2 + k_ + j] -= du * basis_sin_(l, j);
        }
      }
    }
    return true;
  }

  Eigen::VectorXd gamma_at(const double* x) const {
    double total;
    if (!warp(x, total)) return Eigen::VectorXd();
    return gamma_;
  }

 private:
  const WarpEvaluator& eval_;
  int n_, k_;
  double shift0_;
  bool refine_shift_;
  Eigen::VectorXd delta0_;
  Eigen::MatrixXd basis_cos_, basis_sin_;
  // Scratch of one evaluation (this object lives for one register_pair() call only).
  mutable Eigen::VectorXd e_, gamma_, dgamma_;
};

}  // namespace

std::string CeresContinuousRegistrar::library_version() { return CERES_VERSION_STRING; }

CeresContinuousRegistrar::CeresContinuousRegistrar(const Options& options)
    : options_(options), kernel_(options.max_step) {
  if (options.initializer == "full_dp") {
    FullDpRegistrar::Options o;
    o.max_step = options.max_step;
    o.offset_candidates = options.offset_candidates;
    initializer_ = std::make_unique<FullDpRegistrar>(o);
  } else {
    ShiftSparseDpRegistrar::Options o;
    o.max_step = options.max_step;
    o.offset_candidates = options.offset_candidates;
    initializer_ = std::make_unique<ShiftSparseDpRegistrar>(o);
  }
}

CeresContinuousRegistrar::~CeresContinuousRegistrar() = default;

RegistrationResult CeresContinuousRegistrar::register_pair(const SrvfCurve& source,
                                                           const SrvfCurve& target) const {
  check_registration_inputs(source, target, "ceres_continuous");
  RegistrationResult init = initializer_->register_pair(source, target);
  const int n = init.n_samples;
  // The initialiser's inner product is taken against the target re-sampled at its continuous
  // start point; L-BFGS works against that re-sampled target, m being a change from it.
  const SrvfCurve start_target = srvf_curve_at_offset(target, init.shift);
  const WarpEvaluator eval(source.q_complex, start_target.q_complex);
  const double f0 = init.inner_product;

  auto* fn =
      new NegativeInnerProduct(eval, init.gamma, 0.0, options_.warp_terms, options_.refine_shift);
  ceres::GradientProblem problem(fn);  // takes ownership of fn
  std::vector<double> x(2 + 2 * options_.warp_terms, 0.0);
  // All parameters are changes from the initialiser (x = 0 is its result, up to the nudge
  // below); the rotation is refit in closed form inside the objective.
  x[0] = 0.0;
  // Start just off the DP lattice: at the DP warp every path vertex sits exactly on a cell
  // boundary, where F has kinks and the one-sided gradient misleads the line search.
  x[1] = options_.refine_shift ? 1e-3 / n : 0.0;
  if (options_.warp_terms > 0) x[2] = 1e-3;
  ceres::GradientProblemSolver::Options so;
  so.line_search_direction_type = ceres::LBFGS;
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  // F has kinks wherever a warp vertex crosses a cell boundary; L-BFGS can stall at one with
  // a stale curvature memory. Restarting from where it stopped (fresh memory) until a restart
  // gains nothing lets it converge instead of stopping wherever rounding made it stall, so
  // equivalent inputs (a rotated or rescaled copy) reach the same optimum.
  ceres::GradientProblemSolver::Summary summary;
  int iterations = 0;
  double previous_cost = 0.0;
  for (int restart = 0; restart <= options_.restarts; ++restart) {
    ceres::Solve(so, problem, x.data(), &summary);
    iterations += static_cast<int>(summary.iterations.size());
    if (restart > 0 && !(summary.final_cost < previous_cost - 1e-15)) break;
    previous_cost = summary.final_cost;
  }
  // Kicks: restart from deterministic perturbations of the stall point; keep any that gains.
  std::vector<double> best_x = x;
  double best_cost = previous_cost;
  for (int kick = 0; kick < options_.kicks; ++kick) {
    std::vector<double> y = best_x;
    for (std::size_t j = 1; j < y.size(); ++j)
      y[j] += 2e-3 / n * std::cos(1.7 * (kick + 1) * static_cast<double>(j) + 0.3 * kick);
    ceres::GradientProblemSolver::Summary ks;
    ceres::Solve(so, problem, y.data(), &ks);
    iterations += static_cast<int>(ks.iterations.size());
    if (ks.final_cost < best_cost - 1e-15) {
      best_cost = ks.final_cost;
      best_x = y;
      summary = ks;
    }
  }
  x = best_x;

  RegistrationResult result = init;
  result.message = "ceres_continuous: initialiser kept (" + summary.message + ")";
  const Eigen::VectorXd gamma = fn->gamma_at(x.data());
  if (gamma.size() == n + 1) {
    // The shift m of L-BFGS moves the warp over the piecewise-constant cells of the re-sampled
    // target; the start point is then re-optimised by re-sampling the outline itself at the
    // refined warp (golden-section search, closed-form rotation), the model the result reports.
    DpPairSolver solver(source, target, kernel_);
    const double m = options_.refine_shift ? x[1] : 0.0;
    SeedCandidate line;
    if (options_.offset_candidates > 0) {
      line = solver.best_offset((init.shift + m) * n, gamma);
    } else {  // integer start points: the L-BFGS shift in the one cell model, as it is
      line.score = std::abs(eval.correlation(gamma, m)) / n;
      line.theta = best_rotation(eval.correlation(gamma, m));
      const double off = (init.shift + m) * n, fl = std::floor(off);
      line.seed = static_cast<int>(fl);
      line.fraction = off - fl;
    }
    if (std::isfinite(line.score) && line.score > f0 + 1e-12) {
      double shift = (line.seed + line.fraction) / n;
      shift -= std::floor(shift);
      if (shift >= 1.0) shift = 0.0;
      result.gamma = gamma;
      result.shift = shift;
      result.shift_samples = static_cast<int>(std::lround(shift * n)) % n;
      result.rotation = line.theta;
      result.inner_product = line.score;
      result.message = "ceres_continuous: refined by " + std::to_string(line.score - f0) + " (" +
                       std::to_string(iterations) + " L-BFGS iterations: " + summary.message + ")";
    }
  }
  result.status = Status::kSuccess;
  finish_result(result);
  return result;
}

RegistrationResult CeresContinuousRegistrar::register_constrained(
    const SrvfCurve& source, const SrvfCurve& target, const BoundaryLandmarks& landmarks,
    const std::string& who) const {
  if (landmarks.empty() && landmarks.target.empty()) return register_pair(source, target);
  RegistrationResult result = initializer_->register_constrained(source, target, landmarks, who);
  result.message = "ceres_continuous: boundary landmarks, the constrained result of " +
                   options_.initializer + " without the smooth warp refinement (" + result.message +
                   ")";
  return result;
}

}  // namespace fdaqc
