#include "plugins/register_builtin.h"

// Plugin headers, one per plugin.
// (registrars)
// (meshers)
// (beltrami solvers)
// (overlap correctors)
// (metrics)
// (clusterers)

namespace fdaqc {

void register_builtin(Registries& r) {
  // Registrars (SPEC §3.5).
  // Meshers (SPEC §4).
  // Beltrami solvers (SPEC §5).
  // Overlap correctors (SPEC §5).
  // Metrics (SPEC §7).
  // Clusterers (SPEC §7).
  (void)r;
}

const Registries& builtin_registries() {
  static const Registries registries = [] {
    Registries r;
    register_builtin(r);
    return r;
  }();
  return registries;
}

}  // namespace fdaqc
