#include "fdaqc/pipeline/resolve.h"

#include <algorithm>
#include <limits>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/pipeline/map_task.h"

namespace fdaqc {

namespace {

template <class I>
std::unique_ptr<I> make(const Registry<I>& registry, const config::PluginSlot& slot,
                        const std::string& file, YAML::Node& resolved_root, const char* key) {
  YAML::Node params;
  auto instance = registry.create(slot, file, &params);
  resolved_root[key]["type"] = slot.type;
  resolved_root[key]["params"] = params;
  return instance;
}

}  // namespace

ResolvedPipeline resolve_pipeline(const LoadedConfig& loaded, const Registries& registries) {
  const RunConfig& c = loaded.config;
  ResolvedPipeline out;
  out.resolved = config::write_options(c);
  out.resolved["dataset"]["manifest"] = resolve_path(loaded, c.dataset.manifest);
  if (!c.template_.compare.empty())
    out.resolved["template"]["compare"] = resolve_path(loaded, c.template_.compare);
  if (c.task == "map") {
    // Checked here so that a map config without its pair fails before a run folder exists.
    out.resolved["map"]["source"] = resolve_specimen_reference(loaded, c.map.source, "map.source");
    out.resolved["map"]["target"] = resolve_specimen_reference(loaded, c.map.target, "map.target");
  }
  out.registrar = make(registries.registrars, c.registrar, loaded.file, out.resolved, "registrar");
  out.mesher = make(registries.meshers, c.mesher, loaded.file, out.resolved, "mesher");
  out.beltrami_solver = make(registries.beltrami_solvers, c.beltrami_solver, loaded.file,
                             out.resolved, "beltrami_solver");
  out.overlap_corrector = make(registries.overlap_correctors, c.overlap_corrector, loaded.file,
                               out.resolved, "overlap_corrector");
  out.clusterer = make(registries.clusterers, c.clusterer, loaded.file, out.resolved, "clusterer");
  // d_fda and d_qc are the two terms of the paper's D(β) (§3.3) and always on; the config may
  // list them to set their params, anywhere in its list.
  std::vector<config::PluginSlot> slots;
  for (const char* builtin : {"d_fda", "d_qc"}) {
    config::PluginSlot slot{builtin, {}, {}, "metrics"};
    for (const auto& listed : c.metrics)
      if (listed.type == builtin) slot = listed;
    slots.push_back(slot);
  }
  for (const auto& listed : c.metrics)
    if (listed.type != "d_fda" && listed.type != "d_qc") slots.push_back(listed);
  for (size_t k = 0; k < c.metrics.size(); ++k)
    for (size_t l = 0; l < k; ++l)
      if (c.metrics[l].type == c.metrics[k].type)
        throw ConfigError(config::location(c.metrics[k].node, loaded.file) + ": " +
                          c.metrics[k].key_path + ": metric '" + c.metrics[k].type +
                          "' is listed twice");
  YAML::Node metrics(YAML::NodeType::Sequence);
  for (const auto& slot : slots) {
    YAML::Node params;
    out.metrics.emplace_back(slot.type, registries.metrics.create(slot, loaded.file, &params));
    YAML::Node m;
    m["type"] = slot.type;
    m["params"] = params;
    metrics.push_back(m);
  }
  out.resolved["metrics"] = metrics;
  const std::vector<std::string> names = out.metric_names();
  for (const auto& [key, name] :
       {std::pair<std::string, std::string>{"analysis.fuse.boundary", c.analysis.fuse.boundary},
        {"analysis.fuse.interior", c.analysis.fuse.interior}})
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw ConfigError(loaded.file + ": " + key + ": '" + name +
                        "' is not a metric of this run; valid choices: " +
                        config::join_choices(names) + " (list other metrics under metrics:)");
  return out;
}

std::vector<std::string> ResolvedPipeline::metric_names() const {
  std::vector<std::string> names;
  for (const auto& [name, metric] : metrics) names.push_back(name);
  return names;
}

MetricValues evaluate_metrics(const ResolvedPipeline& pipeline, const PairOutcome& pair,
                              std::string& errors) {
  MetricValues values;
  for (const auto& [name, metric] : pipeline.metrics) {
    MetricValue v{name, std::numeric_limits<double>::quiet_NaN()};
    try {
      v.value = metric->evaluate(pair);
    } catch (const Error& e) {
      errors += (errors.empty() ? "" : "; ") + std::string(e.what());
    }
    values.push_back(v);
  }
  return values;
}

MetricValues missing_metrics(const ResolvedPipeline& pipeline) {
  MetricValues values;
  for (const auto& [name, metric] : pipeline.metrics) values.push_back({name});
  return values;
}

}  // namespace fdaqc
