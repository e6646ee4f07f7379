// `fdaqc plugins [--json]`: every family, plugin name, one-line summary and option list with
// defaults, generated from the same field lists that read YAML.
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "plugins/register_builtin.h"

namespace fdaqc::cli {

void add_plugins_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plugins", "List every plugin family, plugin and option");
  static bool json = false;
  cmd->add_flag("--json", json, "Print one JSON object instead of text");
  cmd->callback([] {
    const Registries& regs = builtin_registries();
    nlohmann::json out = nlohmann::json::object();
    regs.for_each([&](const auto& registry) {
      nlohmann::json family = nlohmann::json::array();
      if (!json) std::cout << registry.family() << ":\n";
      for (const auto& name : registry.names()) {
        const auto& e = registry.entry(name);
        nlohmann::json options = nlohmann::json::array();
        if (!json) std::cout << "  " << name << "  -  " << e.summary << "\n";
        for (const auto& o : e.options) {
          options.push_back({{"name", o.name},
                             {"type", o.type},
                             {"default", o.default_value},
                             {"allowed", o.allowed},
                             {"doc", o.doc}});
          if (!json)
            std::cout << "      " << o.name << " (" << o.type << ", default " << o.default_value
                      << (o.allowed.empty() ? "" : ", " + o.allowed) << "): " << o.doc << "\n";
        }
        family.push_back({{"name", name}, {"summary", e.summary}, {"options", options}});
      }
      out[registry.family()] = family;
    });
    if (json) std::cout << out.dump(2) << "\n";
  });
}

}  // namespace fdaqc::cli
