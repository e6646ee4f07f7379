// `fdaqc template CONFIG [--out DIR]`: template-based FDA-QC of a collection (docs/template.md):
// the elastic mean outline, one map per specimen from it, the morphospace and its statistics.
#include "commands.h"
#include "run_support.h"

namespace fdaqc::cli {

void add_template_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "template",
      "Template-based FDA-QC: elastic mean outline, one map per specimen, morphospace (PCA)");
  static std::string config_path;
  static RunRequest request;
  cmd->add_option("config", config_path, "Run config (YAML); its task is set to template")
      ->required()
      ->check(CLI::ExistingFile);
  add_run_options(cmd, request);
  cmd->add_flag("--resume", request.resume,
                "Continue the Karcher mean of the run in --out DIR from its last mean");
  cmd->callback([] {
    std::vector<std::string> sets = request.sets;
    sets.insert(sets.begin(), "task=template");
    const LoadedConfig loaded = load_run_config(config_path, sets);
    execute_run(loaded, request, std::filesystem::path(config_path).stem().string());
  });
}

}  // namespace fdaqc::cli
