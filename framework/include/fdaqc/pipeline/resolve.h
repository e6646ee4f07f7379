#pragma once
// Turns a loaded RunConfig into plugin instances and the resolved config (SPEC §8): every
// slot's params read strictly by its plugin and written back with all defaults filled in,
// relative paths made absolute. Feeding the resolved config back reproduces the run.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/config/run_config.h"
#include "fdaqc/registry/registries.h"

namespace fdaqc {

struct ResolvedPipeline {
  std::unique_ptr<CurveRegistrar> registrar;
  std::unique_ptr<Mesher> mesher;
  std::unique_ptr<BeltramiSolver> beltrami_solver;
  std::unique_ptr<OverlapCorrector> overlap_corrector;
  std::vector<std::pair<std::string, std::unique_ptr<Metric>>> metrics;  ///< name, instance
  std::unique_ptr<Clusterer> clusterer;
  YAML::Node resolved;  ///< the whole resolved config
};

/// Instantiates every slot of the config. Throws ConfigError (file:line, key path, valid
/// choices) for an unknown plugin or bad params.
ResolvedPipeline resolve_pipeline(const LoadedConfig& loaded, const Registries& registries);

}  // namespace fdaqc
