#pragma once
// Strict YAML ⇄ options structs through their visit() field list (see config/fields.h).
// Reading is strict both ways: unknown keys, wrong types and out-of-range values are
// ConfigErrors that name the file, line, column, key path and the valid choices. A value that
// came from a `--set key=value` override (apply_override) is named by that override instead
// of a file position: its nodes carry the tag override_tag(assignment).
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/config/fields.h"
#include "fdaqc/config/plugin_slot.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::config {

/// Where a YAML node came from: "--set key=value" for a node of an override (tagged by
/// apply_override), else "file:line:col" from the node's source mark, else `file` alone (a
/// node built in code has no mark).
std::string location(const YAML::Node& node, const std::string& file);
/// The tag apply_override puts on the nodes of the override `assignment` ("key.path=value").
std::string override_tag(const std::string& assignment);
/// The node at the dotted `path` below `map` ("inner.tolerance"), or an undefined node.
YAML::Node find_path(const YAML::Node& map, const std::string& path);
/// A deep copy without source marks or override tags (for output).
YAML::Node plain_copy(const YAML::Node& node);
/// Throws ConfigError "<location>: <key_path>: <message>".
[[noreturn]] void fail(const YAML::Node& node, const std::string& file, const std::string& key_path,
                       const std::string& message);

// Scalar conversions with strict type checks (throw ConfigError naming the key).
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 bool& out);
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key, int& out);
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 double& out);
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::string& out);
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::vector<double>& out);
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::vector<std::string>& out);
/// A plugin slot `{type: NAME, params: {...}}` (params kept raw for the registry to read).
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 PluginSlot& out);
void read_scalar(const YAML::Node& node, const std::string& file, const std::string& key,
                 std::vector<PluginSlot>& out);
YAML::Node slot_to_yaml(const PluginSlot& slot);

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else if constexpr (std::is_same_v<T, int>)
    return "int";
  else if constexpr (std::is_same_v<T, double>)
    return "double";
  else if constexpr (std::is_same_v<T, std::string>)
    return "string";
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return "list<double>";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>)
    return "list<string>";
  else if constexpr (std::is_same_v<T, PluginSlot>)
    return "plugin";
  else if constexpr (std::is_same_v<T, std::vector<PluginSlot>>)
    return "list<plugin>";
  else
    return "map";
}

template <class T>
YAML::Node to_yaml(const T& value) {
  YAML::Node n;
  if constexpr (std::is_same_v<T, PluginSlot>) {
    n = slot_to_yaml(value);
  } else if constexpr (std::is_same_v<T, std::vector<PluginSlot>>) {
    n = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& x : value) n.push_back(slot_to_yaml(x));
  } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                       std::is_same_v<T, std::vector<std::string>>) {
    n = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& x : value) n.push_back(x);
    n.SetStyle(YAML::EmitterStyle::Flow);
    if constexpr (std::is_same_v<T, std::vector<double>>)
      for (size_t i = 0; i < value.size(); ++i) n[i] = shortest_double(value[i]);
  } else if constexpr (std::is_same_v<T, double>) {
    n = shortest_double(value);
  } else {
    n = value;
  }
  return n;
}

/// Calls `options.validate()` if it has one, reporting a failure at `node` (the options' map),
/// or, for a FieldError, at the value of the field it names when the map gives it.
template <class Options>
void validate_read(const Options& options, const YAML::Node& node, const std::string& file,
                   const std::string& key_path) {
  if constexpr (HasValidate<Options>::value) {
    try {
      options.validate();
    } catch (const FieldError& e) {
      const YAML::Node at = node && node.IsMap() ? find_path(node, e.field()) : YAML::Node();
      fail(at ? at : node, file, join_key(key_path, e.field()), e.message());
    } catch (const ConfigError& e) {
      fail(node, file, key_path, e.what());
    }
  }
}

/// Reads the fields of one map node into an options struct.
class YamlReader {
 public:
  YamlReader(const YAML::Node& map, std::string file, std::string key_path);

  template <class T>
  void field(const char* name, T& value, const char* /*doc*/) {
    read_field(name, value, nullptr);
  }
  template <class T>
  void field(const char* name, T& value, const char* /*doc*/, const Range& range) {
    read_field(name, value, &range);
  }
  void choice(const char* name, std::string& value, const char* doc,
              const std::vector<std::string>& choices);

  /// Throws on any key of the map that no field claimed.
  void finish() const;

 private:
  template <class T>
  void read_field(const char* name, T& value, const Range* range) {
    seen_.insert(name);
    if (!map_ || !map_.IsMap()) return;
    const YAML::Node child = map_[name];
    if (!child) return;
    const std::string key = join_key(key_path_, name);
    if constexpr (HasVisit<T>::value) {
      YamlReader sub(child, file_, key);
      value.visit(sub);
      sub.finish();
      validate_read(value, child, file_, key);
    } else {
      read_scalar(child, file_, key, value);
      if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        if (range && !range->contains(static_cast<double>(value)))
          fail(child, file_, key,
               "value " + child.Scalar() + " is outside the allowed range " + range->describe());
      }
    }
  }

  YAML::Node map_;
  std::string file_;
  std::string key_path_;
  std::set<std::string> seen_;
  std::vector<std::string> names_;
};

/// Writes an options struct as a YAML map (every field, defaults included).
class YamlWriter {
 public:
  YAML::Node node{YAML::NodeType::Map};
  template <class T>
  void field(const char* name, T& value, const char* /*doc*/, const Range& = {}) {
    if constexpr (HasVisit<T>::value) {
      YamlWriter sub;
      value.visit(sub);
      node[name] = sub.node;
    } else {
      node[name] = to_yaml(value);
    }
  }
  void choice(const char* name, std::string& value, const char*, const std::vector<std::string>&) {
    node[name] = value;
  }
};

/// Collects FieldDocs (with defaults) for `fdaqc plugins` and --help.
class DocCollector {
 public:
  explicit DocCollector(std::string prefix = "") : prefix_(std::move(prefix)) {}
  std::vector<FieldDoc> docs;
  template <class T>
  void field(const char* name, T& value, const char* doc) {
    add(name, value, doc, "");
  }
  template <class T>
  void field(const char* name, T& value, const char* doc, const Range& range) {
    add(name, value, doc, range.describe());
  }
  void choice(const char* name, std::string& value, const char* doc,
              const std::vector<std::string>& choices) {
    docs.push_back(
        {join_key(prefix_, name), "string", doc, value, "one of " + join_choices(choices)});
  }

 private:
  template <class T>
  void add(const char* name, T& value, const char* doc, const std::string& allowed) {
    if constexpr (HasVisit<T>::value) {
      DocCollector sub(join_key(prefix_, name));
      value.visit(sub);
      docs.insert(docs.end(), sub.docs.begin(), sub.docs.end());
    } else {
      YAML::Emitter e;
      e << YAML::Flow << to_yaml(value);
      docs.push_back({join_key(prefix_, name), type_name<T>(), doc, e.c_str(), allowed});
    }
  }
  std::string prefix_;
};

/// Reads options from a YAML map (null/undefined node = all defaults); strict. Throws
/// ConfigError at the location of the offending node: an unknown key, a wrong type, a value
/// outside its Range or choices, or a validate() failure (at the field a FieldError names).
template <class Options>
Options read_options(const YAML::Node& node, const std::string& file, const std::string& key_path) {
  Options options;
  if (node && !node.IsNull() && !node.IsMap())
    fail(node, file, key_path, "expected a map of options");
  YamlReader reader(node, file, key_path);
  options.visit(reader);
  reader.finish();
  validate_read(options, node, file, key_path);
  return options;
}

/// Every field of the options as a YAML map.
template <class Options>
YAML::Node write_options(const Options& options) {
  Options copy = options;
  YamlWriter writer;
  copy.visit(writer);
  return writer.node;
}

/// Field docs (with the defaults of a default-constructed Options).
template <class Options>
std::vector<FieldDoc> describe_options() {
  Options defaults;
  DocCollector collector;
  defaults.visit(collector);
  return collector.docs;
}

}  // namespace fdaqc::config
