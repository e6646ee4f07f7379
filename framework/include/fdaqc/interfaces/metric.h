#pragma once
// Interface of the pairwise dissimilarity metrics (docs/method.md §7). Each metric adds one matrix
// to a pairwise run. Plugins: d_fda, d_qc, teichmuller_sup, teichmuller_mean, landmark_residual,
// ...
#include <string>

#include "fdaqc/core/map_result.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

/// What a metric sees of one ordered pair (source i → target j).
struct PairOutcome {
  const Specimen& source;
  const Specimen& target;
  const TriMesh& source_mesh;
  const RegistrationResult& registration;
  const MapResult& map;
};

class Metric {
 public:
  virtual ~Metric() = default;
  /// The directed dissimilarity of the pair; finite and ≥ 0 (SolverError otherwise: a NaN is
  /// never passed on). const, thread-safe.
  virtual double evaluate(const PairOutcome& pair) const = 0;
};

}  // namespace fdaqc
