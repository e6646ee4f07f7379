#include "fdaqc/config/yaml_fields.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace fdaqc::config {

namespace {

const std::string kOverrideTagPrefix = "!fdaqc--set:";

}  // namespace

std::string override_tag(const std::string& assignment) { return kOverrideTagPrefix + assignment; }

std::string location(const YAML::Node& node, const std::string& file) {
  if (!node.IsDefined()) return file;
  const std::string& tag = node.Tag();
  if (tag.compare(0, kOverrideTagPrefix.size(), kOverrideTagPrefix) == 0)
    return "--set " + tag.substr(kOverrideTagPrefix.size());
  const YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.line < 0 || mark.pos < 0) return file;
  std::ostringstream s;
  s << file << ":" << mark.line + 1 << ":" << mark.column + 1;
  return s.str();
}

YAML::Node find_path(const YAML::Node& map, const std::string& path) {
  YAML::Node cur = map;
  std::stringstream parts(path);
  for (std::string part; std::getline(parts, part, '.');) {
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& map_node = cur;  // const lookup: never inserts the key
    const YAML::Node next = map_node[part];
    if (!next) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
  }
  return cur;
}

YAML::Node plain_copy(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return YAML::Node(node.Scalar());
    case YAML::NodeType::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& x : node) out.push_back(plain_copy(x));
      out.SetStyle(node.Style());
      return out;
    }
    case YAML::NodeType::Map: {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : node) out[plain_copy(kv.first)] = plain_copy(kv.second);
      out.SetStyle(node.Style());
      return out;
    }
    case YAML::NodeType::Null:
      return YAML::Node(YAML::NodeType::Null);
    default:
      return YAML::Node();
  }
}

void fail(const YAML::Node& node, const std::string& file, const std::string& key_path,
          const std::string& message) {
  throw ConfigError(location(node, file) + ": " + (key_path.empty() ? "" : key_path + ": ") +
                    message);
}

namespace {

const std::string& scalar_of(const YAML::Node& node, const std::string& file,
                             const std::string& key, const char* expected) {
  if (!node.IsScalar()) fail(node, file, key, std::string("expected ") + expected);
  return node.Scalar();
}

}  // namespace

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 bool& out) {
  const std::string& s = scalar_of(node, file, key, "true or false");
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on")
    out = true;
  else if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off")
    out = false;
  else
    fail(node, file, key, "expected true or false, got '" + s + "'");
}

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 int& out) {
  const std::string& s = scalar_of(node, file, key, "an integer");
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max())
    fail(node, file, key, "expected an integer, got '" + s + "'");
  out = static_cast<int>(v);
}

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 double& out) {
  const std::string& s = scalar_of(node, file, key, "a number");
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    fail(node, file, key, "expected a finite number, got '" + s + "'");
  out = v;
}

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::string& out) {
  out = scalar_of(node, file, key, "a string");
}

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::vector<double>& out) {
  if (!node.IsSequence()) fail(node, file, key, "expected a list of numbers");
  out.clear();
  for (size_t i = 0; i < node.size(); ++i) {
    double v = 0;
    read_scalar(node[i], file, key + "[" + std::to_string(i) + "]", v);
    out.push_back(v);
  }
}

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::vector<std::string>& out) {
  if (!node.IsSequence()) fail(node, file, key, "expected a list of strings");
  out.clear();
  for (size_t i = 0; i < node.size(); ++i) {
    std::string v;
    read_scalar(node[i], file, key + "[" + std::to_string(i) + "]", v);
    out.push_back(v);
  }
}

namespace {

// A map key as text; a key that is itself a list or map (`? [a, b] : 1`) is an error.
std::string key_text(const YAML::Node& key, const std::string& file, const std::string& path) {
  if (!key.IsScalar())
    fail(key, file, path.empty() ? "<top level>" : path,
         "a key must be a plain name, not a list or map");
  return key.Scalar();
}

}  // namespace

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 PluginSlot& out) {
  if (node.IsScalar()) {  // shorthand: `registrar: full_dp`
    out.type = node.Scalar();
    out.params = YAML::Node();
    // Seen as {type: NAME} by code that looks up the slot's `type` node (error positions).
    YAML::Node as_map(YAML::NodeType::Map);
    as_map["type"] = node;
    out.node = as_map;
    out.key_path = key;
    return;
  } else if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string k = key_text(kv.first, file, key);
      if (k != "type" && k != "params")
        fail(kv.first, file, join_key(key, k), "unknown key; valid keys here: type, params");
    }
    // Without `type` a slot keeps its default plugin (`overlap_corrector: {params: {...}}`, or
    // `--set overlap_corrector.params.delta=0.8` on a config that names no corrector); a slot
    // with no default (an entry of `metrics`) must name one.
    if (node["type"])
      read_scalar(node["type"], file, join_key(key, "type"), out.type);
    else if (out.type.empty())
      fail(node, file, key, "missing 'type' (the plugin name)");
    // The params node itself (not a copy, which would lose the source marks): the plugin's
    // options are read from it later and their errors point into the file.
    out.params = node["params"] ? node["params"] : YAML::Node();
    if (out.params && !out.params.IsNull() && !out.params.IsMap())
      fail(node["params"], file, join_key(key, "params"), "expected a map of options");
  } else {
    fail(node, file, key, "expected {type: NAME, params: {...}}");
  }
  out.node = node;
  out.key_path = key;
}

void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::vector<PluginSlot>& out) {
  if (!node.IsSequence()) fail(node, file, key, "expected a list of {type: NAME, params: {...}}");
  out.clear();
  for (size_t i = 0; i < node.size(); ++i) {
    PluginSlot slot;
    read_scalar(node[i], file, key + "[" + std::to_string(i) + "]", slot);
    out.push_back(slot);
  }
}

YAML::Node slot_to_yaml(const PluginSlot& slot) {
  YAML::Node n(YAML::NodeType::Map);
  n["type"] = slot.type;
  n["params"] = slot.params && !slot.params.IsNull() ? plain_copy(slot.params)
                                                     : YAML::Node(YAML::NodeType::Map);
  return n;
}

YamlReader::YamlReader(const YAML::Node& map, std::string file, std::string key_path)
    : map_(map), file_(std::move(file)), key_path_(std::move(key_path)) {
  if (map_ && !map_.IsNull() && !map_.IsMap()) fail(map_, file_, key_path_, "expected a map");
}

void YamlReader::choice(const char* name, std::string& value, const char*,
                        const std::vector<std::string>& choices) {
  seen_.insert(name);
  if (!map_ || !map_.IsMap()) return;
  const YAML::Node child = map_[name];
  if (!child) return;
  const std::string key = join_key(key_path_, name);
  std::string v;
  read_scalar(child, file_, key, v);
  if (std::find(choices.begin(), choices.end(), v) == choices.end())
    fail(child, file_, key, "'" + v + "' is not allowed; valid choices: " + join_choices(choices));
  value = v;
}

void YamlReader::finish() const {
  if (!map_ || !map_.IsMap()) return;
  for (const auto& kv : map_) {
    const std::string k = key_text(kv.first, file_, key_path_);
    if (!seen_.count(k)) {
      std::vector<std::string> valid(seen_.begin(), seen_.end());
      fail(kv.first, file_, join_key(key_path_, k),
           "unknown key; valid keys here: " + join_choices(valid));
    }
  }
}

}  // namespace fdaqc::config
