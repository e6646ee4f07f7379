// `fdaqc run CONFIG` and `fdaqc inspect MANIFEST`.
#include <filesystem>

#include "commands.h"
#include "run_support.h"

namespace fdaqc::cli {

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Run the task a YAML config describes");
  static std::string config_path;
  static RunRequest request;
  cmd->add_option("config", config_path, "Run config (YAML)")->required()->check(CLI::ExistingFile);
  add_run_options(cmd, request);
  add_pairwise_options(cmd, request);
  cmd->callback([] {
    const LoadedConfig loaded = load_run_config(config_path, request.sets);
    execute_run(loaded, request, std::filesystem::path(config_path).stem().string());
  });
}

void add_inspect_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "inspect", "Load and validate a dataset; write a figure per specimen and a summary CSV");
  static std::string manifest;
  static std::string config_path;
  static RunRequest request;
  cmd->add_option("manifest", manifest, "Dataset manifest CSV (id,outline,landmarks,label)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", config_path, "Config whose dataset options to use")
      ->check(CLI::ExistingFile);
  add_run_options(cmd, request);
  cmd->callback([] {
    std::vector<std::string> sets = request.sets;
    sets.insert(sets.begin(), "task=inspect");
    LoadedConfig loaded = config_path.empty() ? parse_run_config("", "<command line>", ".", sets)
                                              : load_run_config(config_path, sets);
    loaded.config.dataset.manifest = std::filesystem::absolute(manifest).string();
    execute_run(loaded, request,
                "inspect-" + std::filesystem::path(manifest).parent_path().filename().string());
  });
}

}  // namespace fdaqc::cli

namespace fdaqc::cli {

void add_analyze_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "analyze", "Pairwise FDA-QC analysis of a collection: matrices, β sweep, clusters, MDS");
  static std::string config_path;
  static RunRequest request;
  cmd->add_option("config", config_path, "Run config (YAML); its task is set to analyze")
      ->required()
      ->check(CLI::ExistingFile);
  add_run_options(cmd, request);
  add_pairwise_options(cmd, request);
  cmd->callback([] {
    std::vector<std::string> sets = request.sets;
    sets.insert(sets.begin(), "task=analyze");
    const LoadedConfig loaded = load_run_config(config_path, sets);
    execute_run(loaded, request, std::filesystem::path(config_path).stem().string());
  });
}

void add_merge_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "merge", "Merge the journals of shard runs (--shard k/n) and finish the analysis");
  static std::string config_path;
  static std::vector<std::string> shards;
  static RunRequest request;
  cmd->add_option("config", config_path,
                  "The config the shards ran (e.g. a shard's "
                  "config.resolved.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("shards", shards, "Shard run folders")->required()->check(CLI::ExistingDirectory);
  add_run_options(cmd, request);
  cmd->callback([] {
    std::vector<std::string> sets = request.sets;
    sets.insert(sets.begin(), "task=analyze");
    const LoadedConfig loaded = load_run_config(config_path, sets);
    request.merge_from.assign(shards.begin(), shards.end());
    execute_run(loaded, request, "merge");
  });
}

}  // namespace fdaqc::cli
