#include "plugins/metrics/mu_checks.h"

#include <cmath>
#include <sstream>

#include "fdaqc/core/errors.h"

namespace fdaqc {

std::string pair_name(const PairOutcome& pair) {
  return "source '" + pair.source.id + "' -> target '" + pair.target.id + "'";
}

Eigen::VectorXd checked_abs_mu(const PairOutcome& pair, const std::string& metric,
                               bool require_below_one) {
  const Eigen::Index f = pair.source_mesh.n_faces();
  if (f == 0) throw SolverError(metric + ": " + pair_name(pair) + ": source mesh has no face");
  if (pair.map.mu.size() != f)
    throw InputError(metric + ": " + pair_name(pair) + ": map has " +
                     std::to_string(pair.map.mu.size()) + " Beltrami values for " +
                     std::to_string(f) + " faces of the source mesh");
  Eigen::VectorXd a(f);
  for (Eigen::Index t = 0; t < f; ++t) {
    a[t] = std::abs(pair.map.mu[t]);
    if (!std::isfinite(a[t]))
      throw SolverError(metric + ": " + pair_name(pair) + ": Beltrami coefficient of face " +
                        std::to_string(t) + " is not finite");
    if (require_below_one && a[t] >= 1.0) {
      std::ostringstream s;
      s << metric << ": " << pair_name(pair) << ": face " << t << " has |mu| = " << a[t]
        << " >= 1 (flipped face; the dilatation K is infinite)";
      throw SolverError(s.str());
    }
  }
  return a;
}

double half_log_dilatation(double m, const std::string& metric, const PairOutcome& pair) {
  if (!(m >= 0.0 && m < 1.0)) {
    std::ostringstream s;
    s << metric << ": " << pair_name(pair) << ": |mu| = " << m
      << " is outside [0, 1); K = (1+|mu|)/(1-|mu|) is undefined";
    throw SolverError(s.str());
  }
  return std::atanh(m);  // = ½ log((1+m)/(1-m)), accurate near 0
}

}  // namespace fdaqc
