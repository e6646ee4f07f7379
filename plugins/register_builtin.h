#pragma once
#include "fdaqc/registry/registries.h"

namespace fdaqc {

/// Adds every built-in plugin to `registries`, one explicit line each.
void register_builtin(Registries& registries);

/// A process-wide set of registries filled with the built-in plugins (built on first use).
const Registries& builtin_registries();

}  // namespace fdaqc
