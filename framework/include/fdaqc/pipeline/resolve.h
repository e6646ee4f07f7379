#pragma once
// Turns a loaded RunConfig into plugin instances and the resolved config (docs/method.md §8): every
// slot's params read strictly by its plugin and written back with all defaults filled in,
// relative paths made absolute. Feeding the resolved config back reproduces the run.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/config/run_config.h"
#include "fdaqc/core/record.h"
#include "fdaqc/registry/registries.h"

namespace fdaqc {

struct ResolvedPipeline {
  std::unique_ptr<CurveRegistrar> registrar;
  std::unique_ptr<Mesher> mesher;
  std::unique_ptr<BeltramiSolver> beltrami_solver;
  std::unique_ptr<OverlapCorrector> overlap_corrector;
  /// name, instance: d_fda and d_qc first (always on), then the config's `metrics` in order.
  std::vector<std::pair<std::string, std::unique_ptr<Metric>>> metrics;
  std::unique_ptr<Clusterer> clusterer;
  YAML::Node resolved;  ///< the whole resolved config

  /// The names of `metrics`, in order: the metric entries of every result record.
  std::vector<std::string> metric_names() const;
};

/// The metric values of one pair or map, in the pipeline's metric order. A metric that cannot
/// be evaluated (it throws fdaqc::Error, e.g. a Teichmüller distance of a folded map) is recorded
/// as missing (NaN) and its message appended to `errors` ("; "-separated).
MetricValues evaluate_metrics(const ResolvedPipeline& pipeline, const PairOutcome& pair,
                              std::string& errors);
/// Every metric of the pipeline, missing (the record of a pair that failed).
MetricValues missing_metrics(const ResolvedPipeline& pipeline);

/// Instantiates every slot of the config. The metrics d_fda and d_qc are always instantiated
/// first (with their params if the config lists them). Throws ConfigError (file:line, key path,
/// valid choices) for an unknown plugin, bad params, or a metric listed twice.
ResolvedPipeline resolve_pipeline(const LoadedConfig& loaded, const Registries& registries);

}  // namespace fdaqc
