#pragma once
// Checks shared by the metric plugins: every number a metric reads must be finite, and |μ| < 1
// where a dilatation is formed (docs/method.md §7; a NaN is never passed on).
#include <string>

#include <Eigen/Core>

#include "fdaqc/interfaces/metric.h"

namespace fdaqc {

/// |μ| per face of pair.map (#F), after checking that μ has one value per face of the source
/// mesh (InputError otherwise) and that every value is finite (SolverError naming the metric,
/// the pair and the face). If `require_below_one`, a face with |μ| ≥ 1 (a flipped face; K is
/// infinite there) is a SolverError too. Also SolverError if the mesh has no face.
Eigen::VectorXd checked_abs_mu(const PairOutcome& pair, const std::string& metric,
                               bool require_below_one);

/// "source 'A' → target 'B'", for messages.
std::string pair_name(const PairOutcome& pair);

/// ½ log((1+m)/(1-m)) for m ∈ [0, 1) (= atanh m); SolverError naming `metric` otherwise.
double half_log_dilatation(double m, const std::string& metric, const PairOutcome& pair);

}  // namespace fdaqc
