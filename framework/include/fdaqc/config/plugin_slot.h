#pragma once
// A config slot that picks a plugin: `{type: NAME, params: {...}}`. The params stay raw YAML
// until the registry of the slot's family reads them strictly with the plugin's own options.
#include <string>

#include <yaml-cpp/yaml.h>

namespace fdaqc::config {

struct PluginSlot {
  std::string type;   ///< plugin name in its family's registry
  YAML::Node params;  ///< raw params map (may be null = all defaults)
  YAML::Node node;    ///< the slot's own node, for error locations
  std::string key_path;
};

}  // namespace fdaqc::config
