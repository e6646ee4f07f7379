// The reverse registration of a pair (see fdaqc/curve/registration_inverse.h).
#include "fdaqc/curve/registration_inverse.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/warp.h"

namespace fdaqc {

namespace {

void check_forward(const RegistrationResult& r) {
  const int n = r.n_samples;
  if (n < 2 || r.gamma.size() != n + 1)
    throw InputError("invert_registration: gamma must have n_samples + 1 values (n_samples = " +
                     std::to_string(n) + ", " + std::to_string(r.gamma.size()) + " values)");
  if (!r.gamma.allFinite() || !std::isfinite(r.shift) || !std::isfinite(r.rotation))
    throw InputError("invert_registration: non-finite warp, shift or rotation");
  if (r.gamma[0] != 0.0 || r.gamma[n] != 1.0)
    throw InputError("invert_registration: gamma must run from 0 to 1");
  for (int k = 0; k < n; ++k)
    if (r.gamma[k + 1] < r.gamma[k])
      throw InputError("invert_registration: gamma decreases at sample " + std::to_string(k));
}

// γ⁻¹(y) for y in [0, 1]: the t in [0, 1] with γ(t) = y, γ linear between t_k = k/N. On a flat
// piece of γ (no DP step is flat) the smallest such t.
double inverse_warp(const Eigen::VectorXd& gamma, double y) {
  const int n = static_cast<int>(gamma.size()) - 1;
  if (y <= 0.0) return 0.0;
  if (y >= 1.0) return 1.0;
  // First knot with γ_k ≥ y; then γ_{k-1} < y ≤ γ_k.
  const double* begin = gamma.data();
  const int k = static_cast<int>(std::lower_bound(begin, begin + n + 1, y) - begin);
  if (k == 0) return 0.0;
  const double g0 = gamma[k - 1], g1 = gamma[k];
  const double f = g1 > g0 ? (y - g0) / (g1 - g0) : 0.0;
  return (k - 1 + f) / n;
}

// G⁻¹ of the periodic extension G(x + 1) = G(x) + 1.
double periodic_inverse_warp(const Eigen::VectorXd& gamma, double y) {
  const double whole = std::floor(y);
  return whole + inverse_warp(gamma, y - whole);
}

}  // namespace

RegistrationResult invert_registration(const RegistrationResult& forward) {
  check_forward(forward);
  const int n = forward.n_samples;
  const double s = forward.shift;
  RegistrationResult r;
  r.n_samples = n;
  // The old target's first sample (parameter 0 ≡ 1) sits at source parameter G⁻¹(-s).
  const double start = periodic_inverse_warp(forward.gamma, -s);
  r.gamma.resize(n + 1);
  r.gamma[0] = 0.0;
  for (int k = 1; k < n; ++k) {
    const double g = periodic_inverse_warp(forward.gamma, static_cast<double>(k) / n - s) - start;
    r.gamma[k] = std::clamp(g, r.gamma[k - 1], 1.0);  // monotone against rounding
  }
  r.gamma[n] = 1.0;
  double shift = start - std::floor(start);
  if (shift >= 1.0) shift = 0.0;
  r.shift = shift;
  r.shift_samples = static_cast<int>(std::lround(shift * n)) % n;
  // R_θ·target ≈ source, so R_-θ·source ≈ target.
  r.rotation = -forward.rotation;
  if (r.rotation <= -M_PI) r.rotation += 2.0 * M_PI;
  r.rotation_matrix = forward.rotation_matrix.transpose();
  r.inner_product = forward.inner_product;
  r.distance = forward.distance;
  r.status = forward.status;
  r.message = "inverse of the reverse registration" +
              (forward.message.empty() ? std::string() : " (" + forward.message + ")");
  r.dp_calls = 0;
  return r;
}

double evaluate_registration(const RegistrationResult& result, const SrvfCurve& source,
                             const SrvfCurve& target) {
  if (source.size() != result.n_samples || target.size() != result.n_samples)
    throw InputError("evaluate_registration: shapes of " + std::to_string(source.size()) + " and " +
                     std::to_string(target.size()) + " samples for a registration of " +
                     std::to_string(result.n_samples));
  const SrvfCurve resampled = srvf_curve_at_offset(target, result.shift);
  const WarpEvaluator eval(source.q_complex, resampled.q_complex);
  return eval.inner_product(result.gamma, 0.0, result.rotation);
}

}  // namespace fdaqc
