#pragma once
// Registry<Interface>: plugin name → factory(params), as g2o's solver factory, but filled by an
// explicit register_builtin() (plugins/register_builtin.h) instead of static initialisers,
// which static libraries silently drop.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/config/fields.h"
#include "fdaqc/config/plugin_slot.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"

namespace fdaqc {

template <class Interface>
class Registry {
 public:
  using Instance = std::unique_ptr<Interface>;
  /// Builds an instance from raw params; writes the resolved params (all defaults) if asked.
  using Factory = std::function<Instance(const YAML::Node& params, const std::string& file,
                                         const std::string& key_path, YAML::Node* resolved)>;
  struct Entry {
    std::string name;
    std::string summary;  ///< one line for `fdaqc plugins`
    std::vector<config::FieldDoc> options;
    Factory make;
  };

  explicit Registry(std::string family) : family_(std::move(family)) {}

  const std::string& family() const { return family_; }

  /// Registers `Plugin`, which must have a nested `Options` (with visit()) and a constructor
  /// `Plugin(const Options&)`. Throws ConfigError if the name is taken.
  template <class Plugin>
  void add(const std::string& name, const std::string& summary) {
    add(Entry{name, summary, config::describe_options<typename Plugin::Options>(),
              [](const YAML::Node& params, const std::string& file, const std::string& key_path,
                 YAML::Node* resolved) -> Instance {
                auto options =
                    config::read_options<typename Plugin::Options>(params, file, key_path);
                if (resolved) *resolved = config::write_options(options);
                return std::make_unique<Plugin>(options);
              }});
  }

  void add(Entry entry) {
    if (entries_.count(entry.name))
      throw ConfigError(family_ + " plugin '" + entry.name + "' registered twice");
    const std::string key = entry.name;
    entries_.emplace(key, std::move(entry));
  }

  bool contains(const std::string& name) const { return entries_.count(name) > 0; }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [name, entry] : entries_) out.push_back(name);
    return out;
  }

  /// Throws ConfigError listing the valid names if `name` is unknown.
  const Entry& entry(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end())
      throw ConfigError("unknown " + family_ + " '" + name +
                        "'; valid choices: " + config::join_choices(names()));
    return it->second;
  }

  /// Instance with default options, or options from `params` (strict).
  Instance create(const std::string& name, const YAML::Node& params = YAML::Node(),
                  const std::string& file = "<code>", const std::string& key_path = "",
                  YAML::Node* resolved = nullptr) const {
    return entry(name).make(params, file, key_path.empty() ? family_ : key_path, resolved);
  }

  /// Instance for a config slot; errors name the file, line and key path of the slot.
  Instance create(const config::PluginSlot& slot, const std::string& file,
                  YAML::Node* resolved = nullptr) const {
    if (!contains(slot.type))
      config::fail(slot.node["type"] ? slot.node["type"] : slot.node, file,
                   config::join_key(slot.key_path, "type"),
                   "unknown " + family_ + " '" + slot.type +
                       "'; valid choices: " + config::join_choices(names()));
    return entry(slot.type).make(slot.params, file, config::join_key(slot.key_path, "params"),
                                 resolved);
  }

 private:
  std::string family_;
  std::map<std::string, Entry> entries_;
};

}  // namespace fdaqc
