// `fdaqc ablate CONFIG`: every variant of a grid over a base run config, one table and figure
// (framework/include/fdaqc/pipeline/ablation.h has the schema).
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/pipeline/ablation.h"
#include "fdaqc/pipeline/interrupt.h"
#include "fdaqc/pipeline/run_folder.h"
#include "plugins/register_builtin.h"
#include "run_support.h"

namespace fdaqc::cli {

namespace {

std::string compact_utc() {
  std::string out;
  for (char c : utc_timestamp())
    if (c != '-' && c != ':' && c != 'Z') out += c;
  return out;
}

}  // namespace

void add_ablate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "ablate",
      "Run every variant of a grid over a base config (plugins, parameters, any key) and "
      "tabulate quality and time");
  static std::string config_path;
  static std::string out;
  static bool resume = false;
  static int threads = -1;
  static bool force = false;
  cmd->add_option("config", config_path, "Ablation config (YAML: base, grid, metrics, plot)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", out, "Ablation folder (default: runs/<name>-<UTC time>)");
  cmd->add_flag("--resume", resume,
                "Keep the variants already finished in --out DIR (unchanged resolved config); "
                "redo the others");
  cmd->add_option("--threads", threads, "Worker threads of each variant (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--force", force, "Replace the earlier ablation in --out DIR");
  cmd->callback([] {
    const Registries& registries = builtin_registries();
    // The whole grid is checked before anything is written: a bad key leaves no folder.
    const AblationConfig config = load_ablation_config(config_path, registries);
    if (resume && out.empty())
      throw ConfigError("--resume needs --out DIR, the folder of the ablation to resume");
    AblationRequest request;
    request.out =
        out.empty() ? std::filesystem::path("runs") /
                          (std::filesystem::path(config_path).stem().string() + "-" + compact_utc())
                    : std::filesystem::path(out);
    claim_run_folder(request.out, resume, force);
    install_stop_handlers();
    request.resume = resume;
    request.threads = threads;
    request.provenance.command_line = command_line();
    request.provenance.threads = threads;
    request.provenance.extra_dependencies = builtin_plugin_dependency_versions();
    const AblationResult result = run_ablation(config, registries, request);
    std::cout << result.rows.size() << " variants, " << result.failed << " failed, "
              << result.reused
              << " kept from before; table: " << (request.out / "ablation.md").string() << "\n";
    std::cerr << "fdaqc: results in " << request.out.string() << "\n";
  });
}

}  // namespace fdaqc::cli
