#pragma once
// Exact evaluation of the registration objective in the one SRVF model (docs/method.md §1, §3.1):
//
//   F(θ, m, γ) = <q1, R_θ (q2∘(m+γ)) sqrt(γ')>
//              = (1/N) Σ_k Re(e^{iθ} conj(z1_k) (U(x_{k+1}) - U(x_k))) / sqrt(x_{k+1} - x_k),
//
// for γ piecewise linear on the source grid (γ_k = γ(k/N), k = 0..N), x_k = N(m + γ_k) in target
// cell units, U the running integral of the piecewise-constant target SRVF (periodic, U(x+N) =
// U(x) + Σ z2). Cells where γ is flat contribute 0. Used by every registrar for the reported
// numbers, by the rotation refit and by the Ceres refinement, so numbers compare.
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/types.h"

namespace fdaqc {

class WarpEvaluator {
 public:
  /// z1, z2: the complex SRVF cells of source and target (equal sizes N ≥ 2; InputError).
  WarpEvaluator(const std::vector<Complex>& z1, const std::vector<Complex>& z2);

  int size() const { return n_; }

  /// C = Σ_k conj(z1_k) ΔU_k / sqrt(δ_k): F(θ) = Re(e^{iθ} C)/N, maximal (|C|/N) at
  /// θ = -arg C. `gamma`: N+1 non-decreasing values; `shift` m in [0,1) units.
  Complex correlation(const Eigen::VectorXd& gamma, double shift) const;
  /// F(θ, m, γ).
  double inner_product(const Eigen::VectorXd& gamma, double shift, double theta) const;
  /// F and its gradient: d_theta, d_shift (per unit of m), d_gamma (N+1 values; entries 0 and
  /// N are the derivatives w.r.t. the fixed ends and are usually ignored). Requires strictly
  /// increasing gamma (δ_k > 0).
  double inner_product_and_gradient(const Eigen::VectorXd& gamma, double shift, double theta,
                                    double& d_theta, double& d_shift,
                                    Eigen::VectorXd& d_gamma) const;

  /// U(x): running integral of the target cells, x in cell units (any real).
  Complex running_integral(double x) const;
  /// Target cell value at x (cell floor(x) mod N).
  Complex cell_value(double x) const;

 private:
  int n_;
  std::vector<Complex> z1_;
  std::vector<Complex> z2_;
  std::vector<Complex> cum_;  ///< cum_[l] = Σ_{l'<l} z2_l', l = 0..N
};

/// θ maximising Re(e^{iθ} C): -arg C (0 for C = 0).
double best_rotation(Complex c);

}  // namespace fdaqc
