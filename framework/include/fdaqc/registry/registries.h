#pragma once
// One registry per plugin family. Filled by register_builtin() (plugins/register_builtin.h).
#include "fdaqc/interfaces/beltrami_solver.h"
#include "fdaqc/interfaces/clusterer.h"
#include "fdaqc/interfaces/curve_registrar.h"
#include "fdaqc/interfaces/mesher.h"
#include "fdaqc/interfaces/metric.h"
#include "fdaqc/interfaces/overlap_corrector.h"
#include "fdaqc/registry/registry.h"

namespace fdaqc {

struct Registries {
  Registry<CurveRegistrar> registrars{"registrar"};
  Registry<Mesher> meshers{"mesher"};
  Registry<BeltramiSolver> beltrami_solvers{"beltrami_solver"};
  Registry<OverlapCorrector> overlap_correctors{"overlap_corrector"};
  Registry<Metric> metrics{"metric"};
  Registry<Clusterer> clusterers{"clusterer"};

  /// Calls f(registry) for each family, in the order above.
  template <class F>
  void for_each(F&& f) const {
    f(registrars);
    f(meshers);
    f(beltrami_solvers);
    f(overlap_correctors);
    f(metrics);
    f(clusterers);
  }
};

}  // namespace fdaqc
