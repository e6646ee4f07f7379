// The ablation config: parsing and checking the YAML (docs/experiments.md), its resolved form,
// and the cartesian grid of variants it describes.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ablation_internal.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/pipeline/ablation.h"
#include "fdaqc/pipeline/resolve.h"

namespace fdaqc {

using ablation_detail::ablation_columns;

namespace {

using config::fail;
using config::location;

const std::vector<std::string> kTopLevelKeys = {"base", "set", "grid", "metrics", "plot"};

std::string emit_flow(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

// Folder-safe text: letters, digits and ._+= kept, runs of anything else become one '_'.
std::string slug(const std::string& text, size_t max_length) {
  std::string out;
  for (char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                      c == '+' || c == '=' || c == '-';
    if (keep)
      out += c;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  if (out.size() > max_length) out.resize(max_length);
  return out.empty() ? "value" : out;
}

std::vector<std::string> read_string_list(const YAML::Node& node, const std::string& file,
                                          const std::string& key) {
  if (!node.IsSequence()) fail(node, file, key, "expected a list of strings");
  std::vector<std::string> out;
  for (size_t k = 0; k < node.size(); ++k) {
    if (!node[k].IsScalar())
      fail(node[k], file, key + "." + std::to_string(k), "expected a string");
    out.push_back(node[k].Scalar());
  }
  return out;
}

LoadedConfig load_with(const AblationConfig& c, const std::vector<std::string>& overrides) {
  return load_run_config(c.base, overrides);
}

// Checks that a run config with these overrides loads and resolves; returns the error text.
std::string config_error(const AblationConfig& c, const std::vector<std::string>& overrides,
                         const Registries& registries) {
  try {
    const LoadedConfig loaded = load_with(c, overrides);
    resolve_pipeline(loaded, registries);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The YAML text as a map whose top-level keys are all known.
YAML::Node load_root(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream s;
    s << file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": invalid YAML: " << e.msg;
    throw ConfigError(s.str());
  }
  if (!root || !root.IsMap()) throw ConfigError(file + ": an ablation config must be a map");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), key) == kTopLevelKeys.end())
      fail(kv.first, file, key, "unknown key; valid keys: " + config::join_choices(kTopLevelKeys));
  }
  return root;
}

// base: the run config every variant starts from (c.base); set: overrides for every variant
// (c.set). Returns the `base` node, for messages about the base.
YAML::Node read_base(YAML::Node root, const std::string& file, const std::string& base_dir,
                     AblationConfig& c) {
  const YAML::Node base = root["base"];
  if (!base) throw ConfigError(file + ": base: missing (the run config to vary)");
  if (!base.IsScalar() || base.Scalar().empty())
    fail(base, file, "base", "expected the path of a run config");
  std::filesystem::path base_path(base.Scalar());
  if (base_path.is_relative()) base_path = std::filesystem::path(base_dir) / base_path;
  c.base = base_path.lexically_normal().string();
  if (const YAML::Node set = root["set"]) {
    c.set = read_string_list(set, file, "set");
    for (size_t k = 0; k < c.set.size(); ++k)
      if (c.set[k].find('=') == std::string::npos || c.set[k].front() == '=')
        fail(set[k], file, "set." + std::to_string(k), "expected key.path=value");
  }
  return base;
}

// A key below a plugin slot (`registrar.params.max_step`) set on a base that leaves the slot
// at its default would create a slot without `type`, which the run config rejects. Such
// keys refer to the base's plugin, so its type is stated first, as if the base spelled it:
// returns those `slot.type=...` assignments. Throws what loading the base throws.
std::vector<std::string> implied_slot_types(const AblationConfig& c, YAML::Node root) {
  const LoadedConfig plain = load_with(c, {});
  std::vector<std::string> keys;
  for (const auto& a : c.set) keys.push_back(a.substr(0, a.find('=')));
  if (const YAML::Node g = root["grid"]; g && g.IsMap())
    for (const auto& kv : g) keys.push_back(kv.first.Scalar());
  const RunConfig& b = plain.config;
  std::vector<std::string> implied;
  for (const auto* slot :
       {&b.registrar, &b.mesher, &b.beltrami_solver, &b.overlap_corrector, &b.clusterer}) {
    const std::string& name = slot->key_path;
    const bool below = std::any_of(keys.begin(), keys.end(), [&](const std::string& k) {
      return k.rfind(name + ".", 0) == 0 && k != name + ".type";
    });
    if (below) implied.push_back(name + ".type=" + slot->type);
  }
  return implied;
}

// Loads the base with c.set (and the implied slot types, prepended to c.set), sets c.task and
// returns the metric names of the base pipeline.
std::vector<std::string> load_base(YAML::Node root, const YAML::Node& base, const std::string& file,
                                   const Registries& registries, AblationConfig& c) {
  LoadedConfig base_loaded;
  std::vector<std::string> base_metrics;
  try {
    const std::vector<std::string> implied = implied_slot_types(c, root);
    c.set.insert(c.set.begin(), implied.begin(), implied.end());
    base_loaded = load_with(c, c.set);
    base_metrics = resolve_pipeline(base_loaded, registries).metric_names();
  } catch (const Error& e) {
    fail(base, file, "base", std::string("the base config does not load: ") + e.what());
  }
  c.task = base_loaded.config.task;
  if (c.task != "map" && c.task != "analyze")
    fail(base, file, "base",
         "task '" + c.task + "' of the base config cannot be ablated; use a map or analyze task");
  return base_metrics;
}

// A grid key must be a key path, not the task, and neither equal nor nested in another.
void check_grid_key(const YAML::Node& key_node, const std::string& key, const std::string& file,
                    const std::vector<AblationAxis>& axes) {
  const std::string where = "grid." + key;
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
    fail(key_node, file, where, "not a key path (a.b.c)");
  if (key == "task" || key.rfind("task.", 0) == 0)
    fail(key_node, file, where, "the task cannot vary (its metrics differ); ablate one task");
  for (const auto& other : axes) {
    if (other.key == key) fail(key_node, file, where, "duplicate grid key");
    const auto& [shorter, longer] =
        other.key.size() < key.size() ? std::pair{other.key, key} : std::pair{key, other.key};
    if (longer.rfind(shorter + ".", 0) == 0)
      fail(key_node, file, where,
           "overlaps grid key '" + other.key + "' (one would overwrite the other)");
  }
}

// The alternatives of grid key `key`: labels, assignments and their positions.
AblationAxis read_axis(const std::string& key, const YAML::Node& values, const std::string& file) {
  const std::string where = "grid." + key;
  if (!values.IsSequence() || values.size() == 0)
    fail(values, file, where, "expected a non-empty list of alternatives");
  AblationAxis axis;
  axis.key = key;
  for (size_t v = 0; v < values.size(); ++v) {
    const YAML::Node value = values[v];
    const std::string text = emit_flow(value);
    axis.labels.push_back(value.IsScalar() ? value.Scalar() : text);
    axis.assignments.push_back(key + "=" + text);
    axis.locations.push_back(location(value, file));
    for (size_t w = 0; w + 1 < axis.labels.size(); ++w)
      if (axis.assignments[w] == axis.assignments.back())
        fail(value, file, where, "duplicate alternative '" + axis.labels.back() + "'");
  }
  return axis;
}

// The YAML nodes of the grid's keys and value lists, one per axis (for messages).
struct GridNodes {
  std::vector<YAML::Node> key_nodes, value_lists;
};

// grid: key path -> list of alternatives (c.axes).
GridNodes read_grid(YAML::Node root, const std::string& file, AblationConfig& c) {
  const YAML::Node grid = root["grid"];
  if (!grid) throw ConfigError(file + ": grid: missing (key path -> list of alternatives)");
  if (!grid.IsMap() || grid.size() == 0)
    fail(grid, file, "grid", "expected a map of key paths to lists of alternatives");
  GridNodes nodes;
  for (const auto& kv : grid) {
    const std::string key = kv.first.Scalar();
    check_grid_key(kv.first, key, file, c.axes);
    c.axes.push_back(read_axis(key, kv.second, file));
    nodes.key_nodes.push_back(kv.first);
    nodes.value_lists.push_back(kv.second);
  }
  return nodes;
}

// metrics: the table columns (c.metrics, defaults by task) and which of them are text.
void read_metrics(YAML::Node root, const std::string& file,
                  const std::vector<std::string>& base_metrics, AblationConfig& c) {
  if (const YAML::Node m = root["metrics"]) {
    c.metrics = read_string_list(m, file, "metrics");
    const auto names = ablation_metric_names(c.task, base_metrics);
    for (size_t k = 0; k < c.metrics.size(); ++k) {
      if (std::find(names.begin(), names.end(), c.metrics[k]) == names.end())
        fail(m[k], file, "metrics." + std::to_string(k),
             "unknown metric '" + c.metrics[k] + "' for a " + c.task +
                 " base; valid choices: " + config::join_choices(names));
      if (std::find(c.metrics.begin(), c.metrics.begin() + static_cast<long>(k), c.metrics[k]) !=
          c.metrics.begin() + static_cast<long>(k))
        fail(m[k], file, "metrics." + std::to_string(k), "duplicate metric '" + c.metrics[k] + "'");
    }
    if (c.metrics.empty()) fail(m, file, "metrics", "expected at least one metric");
  } else {
    c.metrics = default_ablation_metrics(c.task);
  }
  for (const auto& f : ablation_columns(c.task, base_metrics))
    if ((f.kind == FieldKind::kText || f.kind == FieldKind::kBool) &&
        std::count(c.metrics.begin(), c.metrics.end(), f.name))
      c.text_metrics.push_back(f.name);
}

// plot: the measure of the figure (c.plot_metric), always one of the table's columns.
void read_plot(YAML::Node root, const std::string& file, AblationConfig& c) {
  c.plot_metric = c.task == "map" ? "d_qc" : "ari";
  if (const YAML::Node plot = root["plot"]) {
    if (!plot.IsMap()) fail(plot, file, "plot", "expected a map (metric)");
    for (const auto& kv : plot)
      if (kv.first.Scalar() != "metric")
        fail(kv.first, file, "plot." + kv.first.Scalar(), "unknown key; valid keys: metric");
    if (const YAML::Node pm = plot["metric"]) {
      if (!pm.IsScalar()) fail(pm, file, "plot.metric", "expected a metric name");
      c.plot_metric = pm.Scalar();
      if (std::find(c.metrics.begin(), c.metrics.end(), c.plot_metric) == c.metrics.end() ||
          std::count(c.text_metrics.begin(), c.text_metrics.end(), c.plot_metric))
        fail(pm, file, "plot.metric",
             "'" + c.plot_metric + "' is not a numeric column of this ablation; columns: " +
                 config::join_choices(c.metrics));
    }
  }
  if (std::find(c.metrics.begin(), c.metrics.end(), c.plot_metric) == c.metrics.end())
    c.metrics.push_back(c.plot_metric);  // the plotted measure is always tabulated
}

// Each alternative must be acceptable to the run config: alone with the base, or else in at
// least one variant of the grid (a parameter that only exists next to another axis's plugin).
void check_alternatives(const AblationConfig& c, const GridNodes& grid, const std::string& file,
                        const Registries& registries) {
  const std::vector<AblationVariant> variants = expand_grid(c);
  std::vector<std::string> variant_errors;
  for (const auto& v : variants) variant_errors.push_back(config_error(c, v.overrides, registries));
  for (size_t a = 0; a < c.axes.size(); ++a) {
    std::vector<std::string> alone(c.axes[a].assignments.size());
    bool all_fail = true;
    for (size_t k = 0; k < alone.size(); ++k) {
      std::vector<std::string> o = c.set;
      o.push_back(c.axes[a].assignments[k]);
      alone[k] = config_error(c, o, registries);
      bool rescued = false;
      for (size_t vi = 0; vi < variants.size() && !rescued; ++vi)
        rescued = variants[vi].choice[a] == static_cast<int>(k) && variant_errors[vi].empty();
      if (alone[k].empty() || rescued) {
        all_fail = false;
        alone[k].clear();
      }
    }
    if (all_fail)
      fail(grid.key_nodes[a], file, "grid." + c.axes[a].key,
           "the base config rejects this key: " + alone.front());
    for (size_t k = 0; k < alone.size(); ++k)
      if (!alone[k].empty())
        fail(grid.value_lists[a][k], file, "grid." + c.axes[a].key,
             "alternative '" + c.axes[a].labels[k] + "' is rejected in every variant: " + alone[k]);
  }
}

}  // namespace

YAML::Node AblationConfig::resolved() const {
  YAML::Node n(YAML::NodeType::Map);
  n["base"] = base;
  n["task"] = task;
  YAML::Node s(YAML::NodeType::Sequence);
  for (const auto& x : set) s.push_back(x);
  n["set"] = s;
  YAML::Node grid(YAML::NodeType::Map);
  for (const auto& a : axes) {
    YAML::Node values(YAML::NodeType::Sequence);
    for (const auto& as : a.assignments) values.push_back(YAML::Load(as.substr(a.key.size() + 1)));
    values.SetStyle(YAML::EmitterStyle::Flow);
    grid[a.key] = values;
  }
  n["grid"] = grid;
  YAML::Node m(YAML::NodeType::Sequence);
  for (const auto& x : metrics) m.push_back(x);
  m.SetStyle(YAML::EmitterStyle::Flow);
  n["metrics"] = m;
  n["plot"]["metric"] = plot_metric;
  return n;
}

AblationConfig parse_ablation_config(const std::string& yaml_text, const std::string& file,
                                     const std::string& base_dir, const Registries& registries) {
  YAML::Node root = load_root(yaml_text, file);
  AblationConfig c;
  c.file = file;
  const YAML::Node base = read_base(root, file, base_dir, c);
  const std::vector<std::string> base_metrics = load_base(root, base, file, registries, c);
  const GridNodes grid = read_grid(root, file, c);
  read_metrics(root, file, base_metrics, c);
  read_plot(root, file, c);
  check_alternatives(c, grid, file, registries);
  return c;
}

AblationConfig load_ablation_config(const std::string& path, const Registries& registries) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot read the ablation config");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string base =
      std::filesystem::absolute(path).parent_path().lexically_normal().string();
  return parse_ablation_config(buffer.str(), path, base, registries);
}

std::vector<AblationVariant> expand_grid(const AblationConfig& c) {
  size_t total = 1;
  for (const auto& a : c.axes) total *= a.assignments.size();
  std::vector<AblationVariant> out;
  out.reserve(total);
  const int width = total > 1000 ? 4 : 3;
  for (size_t index = 0; index < total; ++index) {
    AblationVariant v;
    v.index = static_cast<int>(index);
    v.overrides = c.set;
    v.choice.assign(c.axes.size(), 0);
    size_t rest = index;
    for (size_t a = c.axes.size(); a-- > 0;) {  // last axis varies fastest
      const size_t n = c.axes[a].assignments.size();
      v.choice[a] = static_cast<int>(rest % n);
      rest /= n;
    }
    char number[32];
    std::snprintf(number, sizeof number, "%0*zu", width, index);
    v.name = number;
    for (size_t a = 0; a < c.axes.size(); ++a) {
      v.overrides.push_back(c.axes[a].assignments[static_cast<size_t>(v.choice[a])]);
      v.name += '-';
      v.name += slug(c.axes[a].labels[static_cast<size_t>(v.choice[a])], 24);
    }
    if (v.name.size() > 100) v.name.resize(100);
    out.push_back(std::move(v));
  }
  return out;
}

LoadedConfig variant_config(const AblationConfig& c, const AblationVariant& v) {
  return load_with(c, v.overrides);
}

}  // namespace fdaqc
