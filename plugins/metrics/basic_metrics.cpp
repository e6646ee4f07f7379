#include "plugins/metrics/basic_metrics.h"

#include <cmath>
#include <sstream>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/qc/beltrami.h"
#include "plugins/metrics/mu_checks.h"

namespace fdaqc {

double DFdaMetric::evaluate(const PairOutcome& pair) const {
  const double d = pair.registration.distance;
  if (!std::isfinite(d) || d < 0.0) {
    std::ostringstream s;
    s << "d_fda: " << pair_name(pair) << ": registration distance " << d
      << " is not a finite non-negative number";
    throw SolverError(s.str());
  }
  return d;
}

double DQcMetric::evaluate(const PairOutcome& pair) const {
  const Eigen::Index f = pair.source_mesh.n_faces();
  if (pair.map.mu.size() != f)
    throw InputError("d_qc: " + pair_name(pair) + ": map has " +
                     std::to_string(pair.map.mu.size()) + " Beltrami values for " +
                     std::to_string(f) + " faces of the source mesh");
  return d_qc(pair.map.mu);
}

double TeichmullerSupMetric::evaluate(const PairOutcome& pair) const {
  const Eigen::VectorXd a = checked_abs_mu(pair, "teichmuller_sup", true);
  return half_log_dilatation(a.maxCoeff(), "teichmuller_sup", pair);
}

double TeichmullerMeanMetric::evaluate(const PairOutcome& pair) const {
  const Eigen::VectorXd a = checked_abs_mu(pair, "teichmuller_mean", true);
  return half_log_dilatation(a.mean(), "teichmuller_mean", pair);
}

LandmarkResidualMetric::LandmarkResidualMetric(const Options& options) : options_(options) {
  config::validate_options(options_, "landmark_residual");
}

double LandmarkResidualMetric::evaluate(const PairOutcome& pair) const {
  const Eigen::VectorXd& r = pair.map.landmark_residuals;
  if (r.size() == 0) return 0.0;
  for (Eigen::Index k = 0; k < r.size(); ++k)
    if (!std::isfinite(r[k]) || r[k] < 0.0) {
      std::ostringstream s;
      s << "landmark_residual: " << pair_name(pair) << ": residual of landmark " << k << " is "
        << r[k];
      throw SolverError(s.str());
    }
  return options_.reduce == "mean" ? r.mean() : r.maxCoeff();
}

}  // namespace fdaqc
