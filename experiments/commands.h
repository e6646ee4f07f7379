#pragma once
// Subcommands of the `fdaqc` CLI. Each add_*_command() registers one subcommand on the app;
// its callback does the work and throws fdaqc::Error on bad input (main() turns that into a
// one-line message and exit code 1).
#include <CLI/CLI.hpp>

namespace fdaqc::cli {

void add_plugins_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_analyze_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_register_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_ablate_command(CLI::App& app);
void add_morph_command(CLI::App& app);
void add_cluster_command(CLI::App& app);
void add_export_outlines_command(CLI::App& app);
void add_template_command(CLI::App& app);

}  // namespace fdaqc::cli
