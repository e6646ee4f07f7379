#pragma once
// What every task-running subcommand shares: loading the config (with --set), choosing the run
// folder, resolving the plugins, writing the resolved config and provenance, dispatching the
// task, and closing the run.
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fdaqc/config/run_config.h"

namespace fdaqc::cli {

/// The process's command line, recorded in provenance.json.
std::vector<std::string>& command_line();

/// Options common to task subcommands.
struct RunRequest {
  std::string out;                                ///< --out DIR ("" = runs/<name>-<timestamp>)
  std::vector<std::string> sets;                  ///< --set key.path=value
  int threads = -1;                               ///< --threads N (-1 = from the config)
  bool resume = false;                            ///< --resume
  bool force = false;                             ///< --force: replace an earlier run's folder
  std::string shard;                              ///< --shard k/n ("" = everything)
  std::vector<std::filesystem::path> merge_from;  ///< shard folders for `fdaqc merge`
};

/// Runs `loaded` (task from the config) into a run folder; returns the folder. Throws
/// fdaqc::Error for bad input (the folder then records status "failed").
std::filesystem::path execute_run(const LoadedConfig& loaded, const RunRequest& request,
                                  const std::string& default_name);

/// Refuses to write into `dir` when it holds files, unless `resume` (the run continues there) or
/// `force` (the folder of an earlier run, recognised by its provenance.json or
/// config.resolved.yaml, is emptied first; any other non-empty folder is always refused, so a
/// mistyped --out cannot delete someone's files). Throws ConfigError naming the folder and the
/// options; call it before anything is written.
void claim_run_folder(const std::filesystem::path& dir, bool resume, bool force);

/// Adds --out, --set, --threads, --force to a subcommand.
void add_run_options(CLI::App* cmd, RunRequest& request);

/// Adds the repeatable `--set key.path=value` option to `cmd`, each value passed through
/// user_override() (run_config.h): a relative file path is read from the current folder.
CLI::Option* add_set_option(CLI::App* cmd, std::vector<std::string>& sets, const std::string& help);

/// Adds --resume and --shard.
void add_pairwise_options(CLI::App* cmd, RunRequest& request);

}  // namespace fdaqc::cli
