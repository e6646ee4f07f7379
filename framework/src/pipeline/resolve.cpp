#include "fdaqc/pipeline/resolve.h"

#include "fdaqc/config/yaml_fields.h"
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
  YAML::Node metrics(YAML::NodeType::Sequence);
  for (const auto& slot : c.metrics) {
    YAML::Node params;
    out.metrics.emplace_back(slot.type, registries.metrics.create(slot, loaded.file, &params));
    YAML::Node m;
    m["type"] = slot.type;
    m["params"] = params;
    metrics.push_back(m);
  }
  out.resolved["metrics"] = metrics;
  return out;
}

}  // namespace fdaqc
