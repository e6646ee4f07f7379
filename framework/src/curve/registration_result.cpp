// RegistrationResult methods (docs/method.md §3.2): the correspondence u(t) = (s + γ(t)) mod 1.
#include <cmath>
#include <string>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/registration_result.h"

namespace fdaqc {

double RegistrationResult::correspondence(double t) const {
  const int n = n_samples;
  if (n < 1 || gamma.size() != n + 1)
    throw InputError("RegistrationResult::correspondence: gamma must have n_samples+1 values");
  t -= std::floor(t);  // source parameter on the circle [0,1)
  const double x = t * n;
  int k = static_cast<int>(std::floor(x));
  if (k >= n) k = n - 1;
  const double f = x - k;
  const double g = gamma[k] + f * (gamma[k + 1] - gamma[k]);
  const double u = shift + g;
  return u - std::floor(u);
}

Eigen::VectorXd RegistrationResult::correspondence_at_samples() const {
  if (n_samples < 1 || gamma.size() != n_samples + 1)
    throw InputError(
        "RegistrationResult::correspondence_at_samples: gamma must have "
        "n_samples+1 values");
  Eigen::VectorXd u(n_samples);
  for (int i = 0; i < n_samples; ++i) {
    const double v = shift + gamma[i];
    u[i] = v - std::floor(v);
  }
  return u;
}

}  // namespace fdaqc
