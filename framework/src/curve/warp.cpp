// Exact objective of the one SRVF model (see fdaqc/curve/warp.h).
#include "fdaqc/curve/warp.h"

#include <cmath>
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc {

WarpEvaluator::WarpEvaluator(const std::vector<Complex>& z1, const std::vector<Complex>& z2)
    : n_(static_cast<int>(z1.size())), z1_(z1), z2_(z2) {
  if (z1.size() != z2.size() || z1.size() < 2)
    throw InputError("WarpEvaluator: source and target need the same size >= 2 (" +
                     std::to_string(z1.size()) + " vs " + std::to_string(z2.size()) + ")");
  cum_.resize(n_ + 1);
  cum_[0] = 0.0;
  for (int l = 0; l < n_; ++l) cum_[l + 1] = cum_[l] + z2_[l];
}

Complex WarpEvaluator::running_integral(double x) const {
  const double periods = std::floor(x / n_);
  double r = x - periods * n_;
  int cell = static_cast<int>(std::floor(r));
  if (cell >= n_) cell = n_ - 1;  // r rounded up to N
  if (cell < 0) cell = 0;
  const double frac = r - cell;
  return periods * cum_[n_] + cum_[cell] + frac * z2_[cell];
}

Complex WarpEvaluator::cell_value(double x) const {
  long cell = static_cast<long>(std::floor(x)) % n_;
  if (cell < 0) cell += n_;
  return z2_[cell];
}

Complex WarpEvaluator::correlation(const Eigen::VectorXd& gamma, double shift) const {
  if (gamma.size() != n_ + 1)
    throw InputError("WarpEvaluator: gamma must have N+1 = " + std::to_string(n_ + 1) +
                     " samples, got " + std::to_string(gamma.size()));
  Complex c = 0.0;
  double x0 = n_ * (shift + gamma[0]);
  Complex u0 = running_integral(x0);
  for (int k = 0; k < n_; ++k) {
    const double x1 = n_ * (shift + gamma[k + 1]);
    const Complex u1 = running_integral(x1);
    const double d = x1 - x0;
    if (d > 0.0) c += std::conj(z1_[k]) * (u1 - u0) / std::sqrt(d);
    x0 = x1;
    u0 = u1;
  }
  return c;
}

double WarpEvaluator::inner_product(const Eigen::VectorXd& gamma, double shift,
                                    double theta) const {
  return (std::polar(1.0, theta) * correlation(gamma, shift)).real() / n_;
}

double WarpEvaluator::inner_product_and_gradient(const Eigen::VectorXd& gamma, double shift,
                                                 double theta, double& d_theta, double& d_shift,
                                                 Eigen::VectorXd& d_gamma) const {
  if (gamma.size() != n_ + 1) throw InputError("WarpEvaluator: gamma must have N+1 samples");
  const Complex rot = std::polar(1.0, theta);
  d_gamma.setZero(n_ + 1);
  double f = 0.0, ft = 0.0;
  double x0 = n_ * (shift + gamma[0]);
  Complex u0 = running_integral(x0);
  for (int k = 0; k < n_; ++k) {
    const double x1 = n_ * (shift + gamma[k + 1]);
    const Complex u1 = running_integral(x1);
    const double d = x1 - x0;
    if (d > 0.0) {
      const Complex a = rot * std::conj(z1_[k]);
      const double inv_sqrt = 1.0 / std::sqrt(d);
      const double p = (a * (u1 - u0)).real();
      f += p * inv_sqrt;
      ft += (Complex(0.0, 1.0) * a * (u1 - u0)).real() * inv_sqrt;
      // dF/dx: right end uses the cell just left of x1, left end the cell at x0.
      const double half = 0.5 * p * inv_sqrt / d;
      const double g1 = (a * cell_value(x1 - 1e-12)).real() * inv_sqrt - half;
      const double g0 = -(a * cell_value(x0)).real() * inv_sqrt + half;
      d_gamma[k + 1] += g1 * n_;  // dx/dγ = N
      d_gamma[k] += g0 * n_;
    }
    x0 = x1;
    u0 = u1;
  }
  d_gamma /= n_;
  d_shift = d_gamma.sum();
  d_theta = ft / n_;
  return f / n_;
}

double best_rotation(Complex c) { return std::abs(c) > 0.0 ? -std::arg(c) : 0.0; }

}  // namespace fdaqc
