#include "fdaqc/config/run_config.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/text.h"

namespace fdaqc {

namespace {

// Tags every node of an override's value (keys too) with the override, so that an error in it
// names `--set key=value` (config::location).
void tag_tree(YAML::Node node, const std::string& tag) {
  node.SetTag(tag);
  if (node.IsSequence()) {
    for (auto child : node) tag_tree(child, tag);
  } else if (node.IsMap()) {
    for (auto kv : node) {
      tag_tree(kv.first, tag);
      tag_tree(kv.second, tag);
    }
  }
}

// Tags the key node `key` of `map` (one that the override created).
void tag_key(const YAML::Node& map, const std::string& key, const std::string& tag) {
  for (auto kv : map)
    if (kv.first.IsScalar() && kv.first.Scalar() == key) kv.first.SetTag(tag);
}

// A plugin slot of `root` as a map ({type: ..., params: ...}), created with `default_type` if
// absent and converted from the `slot: name` form.
YAML::Node slot_map(YAML::Node& root, const std::string& slot, const std::string& default_type) {
  YAML::Node node = root[slot];
  if (!node || node.IsNull()) {
    YAML::Node map(YAML::NodeType::Map);
    map["type"] = default_type;
    root[slot] = map;
  } else if (node.IsScalar()) {
    YAML::Node map(YAML::NodeType::Map);
    map["type"] = node.Scalar();
    root[slot] = map;
  }
  return root[slot];
}

// Sets `node[key]` to `value` unless the config sets it.
void fill(YAML::Node node, const std::string& key, const std::string& value) {
  if (!node[key]) node[key] = value;
}

}  // namespace

void apply_preset(YAML::Node& root, const std::string& file) {
  if (!root || !root.IsMap() || !root["preset"]) return;
  const YAML::Node preset = root["preset"];
  if (!preset.IsScalar())
    config::fail(preset, file, "preset", "expected a preset name (none or paper)");
  const std::string name = preset.Scalar();
  if (name == "none") return;
  if (name != "paper")
    config::fail(preset, file, "preset", "unknown preset '" + name + "' (use none or paper)");
  const RunConfig defaults;
  // The paper's overlap correction (§3.1): truncate_smooth, 100 iterations, no stall test, no
  // infeasibility test, no untangling; soft-landmark fallback as the plugin's default.
  YAML::Node corrector = slot_map(root, "overlap_corrector", "truncate_smooth");
  if (!corrector["type"]) corrector["type"] = "truncate_smooth";
  if (corrector["type"].IsScalar() && corrector["type"].Scalar() == "truncate_smooth") {
    if (!corrector["params"]) corrector["params"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node params = corrector["params"];
    fill(params, "stall_iterations", "0");
    fill(params, "untangle_rounds", "0");
    fill(params, "infeasibility_test", "false");
  }
  // The paper registers both directions of every pair (docs/registration.md).
  if (!root["registration"]) root["registration"] = YAML::Node(YAML::NodeType::Map);
  if (root["registration"].IsMap()) fill(root["registration"], "once_per_pair", "false");
  // The paper's mesh (§3.1, §4): DistMesh with a uniform size, no narrow-part seeds.
  YAML::Node mesher = slot_map(root, "mesher", defaults.mesher.type);
  if (!mesher["type"]) mesher["type"] = defaults.mesher.type;
  if (mesher["type"].IsScalar() &&
      (mesher["type"].Scalar() == "distmesh" || mesher["type"].Scalar() == "cgal_delaunay")) {
    if (!mesher["params"]) mesher["params"] = YAML::Node(YAML::NodeType::Map);
    fill(mesher["params"], "narrow_width", "0");
  }
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected key.path=value");
  if (const auto bad = first_invalid_utf8(assignment))
    throw ConfigError("--set: not valid UTF-8 (byte " + std::to_string(*bad) + " of '" +
                      excerpt(assignment) + "')");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::string tag = config::override_tag(assignment);
  YAML::Node value;
  try {
    value = YAML::Load(text);
    // A plain scalar is rebuilt without the source mark of the override text.
    if (value.IsScalar()) value = YAML::Node(value.Scalar());
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set '" + assignment + "': value is not valid YAML (" + e.msg + ")");
  }
  tag_tree(value, tag);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("--set '" + assignment + "': empty key in path");
    parts.push_back(part);
  }
  if (!root || !root.IsMap()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next;
    if (cur.IsSequence()) {
      size_t index = 0;
      try {
        index = std::stoul(parts[i]);
      } catch (...) {
        throw ConfigError("--set '" + assignment + "': '" + parts[i] +
                          "' must be a list index here");
      }
      if (index >= cur.size())
        throw ConfigError("--set '" + assignment + "': list index " + parts[i] + " out of range");
      next = cur[index];
    } else {
      const YAML::Node existing = cur[parts[i]];
      const bool created = !existing;
      if (!existing || existing.IsNull() || existing.IsScalar()) {
        YAML::Node map(YAML::NodeType::Map);
        map.SetTag(tag);
        // A plugin slot given by name (`registrar: full_dp`) keeps its plugin when the
        // override sets its params: it becomes {type: full_dp, params: {...}}.
        if (existing && existing.IsScalar() && parts[i + 1] == "params")
          map["type"] = existing.Scalar();
        cur[parts[i]] = map;
      }
      if (created) tag_key(cur, parts[i], tag);
      next = cur[parts[i]];
    }
    cur.reset(next);
  }
  const bool created = cur.IsMap() && !cur[parts.back()];
  // A plugin slot switched to another plugin (`--set clusterer.type=spectral`) drops the old
  // plugin's params from the file: they are options of that plugin, not of the new one. Params
  // set by other --set options are kept, whatever their order.
  if (parts.size() > 1 && parts.back() == "type" && cur.IsMap() && cur["params"] &&
      cur["params"].IsMap() && cur["type"] && cur["type"].IsScalar() && value.IsScalar() &&
      cur["type"].Scalar() != value.Scalar()) {
    YAML::Node params = cur["params"];
    std::vector<std::string> from_file;
    for (const auto& kv : params)
      if (config::location(kv.second, "").rfind("--set ", 0) != 0)
        from_file.push_back(kv.first.as<std::string>());
    for (const auto& key : from_file) params.remove(key);
    if (params.size() == 0) cur.remove("params");
  }
  cur[parts.back()] = value;
  if (created) tag_key(cur, parts.back(), tag);
}

LoadedConfig parse_run_config(const std::string& yaml_text, const std::string& file,
                              const std::string& base_dir,
                              const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream s;
    s << file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": invalid YAML: " << e.msg;
    throw ConfigError(s.str());
  }
  if (root && !root.IsNull() && !root.IsMap())
    config::fail(root, file, "", "the top level of a run config must be a map");
  for (const auto& o : overrides) apply_override(root, o);
  apply_preset(root, file);
  LoadedConfig loaded;
  loaded.file = file;
  loaded.base_dir = base_dir;
  loaded.config = config::read_options<RunConfig>(root, file, "");
  // Landmarks that will not be used are neither read nor checked.
  loaded.config.dataset.loading.use_landmarks = loaded.config.dataset.use_landmarks;
  return loaded;
}

LoadedConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot read the config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  require_utf8(buffer.str(), path);
  const std::filesystem::path p(path);
  const std::string base = std::filesystem::absolute(p).parent_path().lexically_normal().string();
  return parse_run_config(buffer.str(), path, base, overrides);
}

std::string user_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) return assignment;  // parse_run_config reports the error
  const std::string key = assignment.substr(0, eq);
  if (key != "dataset.manifest" && key != "template.compare") return assignment;
  // The value is YAML, as in every override: a quoted string (the Python package quotes them)
  // is the path inside the quotes. Anything that is not a plain string is left for the strict
  // reader to report.
  std::string path;
  try {
    const YAML::Node value = YAML::Load(assignment.substr(eq + 1));
    if (!value.IsScalar()) return assignment;
    path = value.Scalar();
  } catch (const YAML::Exception&) {
    return assignment;
  }
  if (path.empty() || std::filesystem::path(path).is_absolute()) return assignment;
  YAML::Emitter out;
  out << YAML::DoubleQuoted << (std::filesystem::current_path() / path).lexically_normal().string();
  return key + "=" + out.c_str();
}

std::vector<std::string> user_overrides(const std::vector<std::string>& assignments) {
  std::vector<std::string> out;
  out.reserve(assignments.size());
  for (const std::string& a : assignments) out.push_back(user_override(a));
  return out;
}

std::string resolve_path(const LoadedConfig& loaded, const std::string& path) {
  if (path.empty()) return path;
  std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(loaded.base_dir) / p).lexically_normal().string();
}

}  // namespace fdaqc
