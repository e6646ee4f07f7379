#pragma once
#include <string>
#include <utility>
#include <vector>

#include "fdaqc/registry/registries.h"

namespace fdaqc {

/// Adds every built-in plugin to `registries`, one explicit line each.
void register_builtin(Registries& registries);

/// A process-wide set of registries filled with the built-in plugins (built on first use).
const Registries& builtin_registries();

/// {name, version} of each library that only built-in plugins link (CHOLMOD, and Ceres when
/// ceres_continuous is built), for provenance.json next to framework_dependency_versions().
std::vector<std::pair<std::string, std::string>> builtin_plugin_dependency_versions();

}  // namespace fdaqc
