// fdaqc: planar morphometry with FDA-QC. `fdaqc --help` lists the subcommands.
#include <iostream>

#include "commands.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/text.h"
#include "fdaqc/mpi/engine.h"
#include "fdaqc/pipeline/interrupt.h"
#include "run_support.h"

int main(int argc, char** argv) {
  // Under mpirun/srun, the ranks of an MPI job (docs/scaling.md); otherwise a plain process.
  const fdaqc::mpi::Session mpi_session(&argc, &argv);
  for (int i = 0; i < argc; ++i) {
    // Arguments become paths, ids and config values written to JSON and CSV: refuse what is
    // not text at the boundary (docs/reliability.md).
    if (const auto bad = fdaqc::first_invalid_utf8(argv[i])) {
      std::cerr << "fdaqc: error: command-line argument " << i << " ('" << fdaqc::excerpt(argv[i])
                << "') is not valid UTF-8 (byte " << *bad << ")\n";
      return 1;
    }
    fdaqc::cli::command_line().push_back(argv[i]);
  }
  CLI::App app{
      "fdaqc: planar morphometry by elastic boundary registration (SRVF) and quasi-conformal "
      "interior maps (FDA-QC)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("fdaqc ") + FDAQC_VERSION_STRING);
  fdaqc::cli::add_run_command(app);
  fdaqc::cli::add_inspect_command(app);
  fdaqc::cli::add_register_command(app);
  fdaqc::cli::add_map_command(app);
  fdaqc::cli::add_morph_command(app);
  fdaqc::cli::add_analyze_command(app);
  fdaqc::cli::add_merge_command(app);
  fdaqc::cli::add_cluster_command(app);
  fdaqc::cli::add_ablate_command(app);
  fdaqc::cli::add_plugins_command(app);
  fdaqc::cli::add_export_outlines_command(app);
  fdaqc::cli::add_template_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 1, like any other bad input
    // (exit codes: README, docs/reliability.md).
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const fdaqc::Interrupted& e) {
    std::cerr << "fdaqc: " << e.what() << "\n";
    return 130;  // 128 + SIGINT, as shells report a run stopped by Ctrl-C
  } catch (const fdaqc::Error& e) {
    std::cerr << "fdaqc: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fdaqc: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
