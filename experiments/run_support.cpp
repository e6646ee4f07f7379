#include "run_support.h"

#include <iostream>
#include <thread>

#include "fdaqc/core/errors.h"
#include "fdaqc/pipeline/analyze.h"
#include "fdaqc/pipeline/inspect.h"
#include "fdaqc/pipeline/interrupt.h"
#include "fdaqc/pipeline/map_task.h"
#include "fdaqc/pipeline/morph_run.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"
#include "fdaqc/template/template_run.h"
#include "mpi_support.h"
#include "plugins/register_builtin.h"

namespace fdaqc::cli {

std::vector<std::string>& command_line() {
  static std::vector<std::string> line;
  return line;
}

CLI::Option* add_set_option(CLI::App* cmd, std::vector<std::string>& sets,
                            const std::string& help) {
  return cmd->add_option("--set", sets, help + " (relative file paths: from the current folder)")
      ->take_all()
      ->transform([](std::string assignment) { return user_override(assignment); }, "", "");
}

void add_run_options(CLI::App* cmd, RunRequest& request) {
  cmd->add_option("--out", request.out, "Run folder (default: runs/<name>-<UTC time>)");
  add_set_option(cmd, request.sets, "Override a config key: --set registrar.type=full_dp");
  cmd->add_option("--threads", request.threads, "Worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--force", request.force,
                "Replace the earlier run in --out DIR (a non-empty folder is otherwise refused)");
}

void claim_run_folder(const std::filesystem::path& dir, bool resume, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec))
    throw ConfigError(dir.string() + ": exists and is not a folder; choose another --out");
  if (fs::is_empty(dir, ec) || resume) return;
  const bool run_folder =
      fs::exists(dir / "provenance.json", ec) || fs::exists(dir / "config.resolved.yaml", ec);
  if (!force)
    throw ConfigError(dir.string() + ": the run folder is not empty; add --resume to continue " +
                      (run_folder ? "its run" : "a run there") +
                      ", --force to replace it, or choose another --out");
  if (!run_folder)
    throw ConfigError(dir.string() +
                      ": not empty and not an fdaqc run folder (no provenance.json); --force "
                      "replaces only earlier runs, choose another --out");
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    fs::remove_all(entry.path(), ec);
    if (ec)
      throw IOError(entry.path().string() + ": cannot remove it for --force (" + ec.message() +
                    ")");
  }
}

void add_pairwise_options(CLI::App* cmd, RunRequest& request) {
  cmd->add_flag("--resume", request.resume,
                "Resume the run in --out DIR from its journal (finished pairs are kept)");
  cmd->add_option("--shard", request.shard,
                  "Compute only shard k of n (sources i with i mod n = k), e.g. 0/2; finish "
                  "with fdaqc merge");
}

namespace {

std::string compact_timestamp() {
  std::string t = utc_timestamp();  // 2026-12-13T02:10:06Z
  std::string out;
  for (char c : t)
    if (c != '-' && c != ':' && c != 'Z') out += c;
  return out;
}

}  // namespace

std::filesystem::path execute_run(const LoadedConfig& loaded_in, const RunRequest& request,
                                  const std::string& default_name) {
  LoadedConfig loaded = loaded_in;
  if (request.threads >= 0) loaded.config.threads = request.threads;
  int threads = loaded.config.threads;
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // Resolve every plugin before anything is written: a bad config leaves no folder behind.
  ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
  pipeline.resolved["threads"] = loaded.config.threads;

  if (!request.shard.empty()) Shard::parse(request.shard);  // fail before writing anything
  if (!request.shard.empty() && loaded.config.task != "analyze")
    throw ConfigError("--shard " + request.shard + ": only the analyze task runs in shards (" +
                      loaded.file + " has task '" + loaded.config.task + "')");
  if (request.resume && request.out.empty())
    throw ConfigError("--resume needs --out DIR, the folder of the run to resume");
  // Under mpirun, ranks other than 0 compute pairs for rank 0 and write nothing.
  if (serve_as_mpi_rank(loaded, pipeline, request, threads)) return {};
  const std::filesystem::path dir =
      request.out.empty()
          ? std::filesystem::path("runs") / (default_name + "-" + compact_timestamp())
          : std::filesystem::path(request.out);
  // A resume that would reuse pairs of another config or dataset is refused before the folder
  // is touched.
  if (request.resume && loaded.config.task == "analyze" && request.merge_from.empty())
    check_resumable(loaded, pipeline, dir);
  if (request.resume && loaded.config.task == "template")
    check_template_resumable(loaded, pipeline, dir);
  claim_run_folder(dir, request.resume, request.force);
  RunFolder folder(dir);
  Provenance provenance;
  // Paths in config.resolved.yaml are relative to the run folder, so it can be moved with its
  // inputs; provenance.json keeps them absolute.
  folder.write_resolved_config(relocatable_config(pipeline.resolved, dir, &provenance.input_paths));
  provenance.command_line = command_line();
  provenance.seed = loaded.config.seed;
  provenance.threads = threads;
  provenance.extra_dependencies = builtin_plugin_dependency_versions();
  PairEngine* const mpi_engine = mpi_pair_engine(provenance);
  folder.start(provenance);
  install_stop_handlers();
  try {
    const std::string& task = loaded.config.task;
    if (!request.merge_from.empty()) {
      merge_shards(request.merge_from, loaded, pipeline, folder);
    } else if (task == "inspect") {
      run_inspect(loaded, folder);
    } else if (task == "map") {
      const MapTaskSummary m = run_map_task(loaded, pipeline, folder);
      std::cout << m.source << " -> " << m.target << ": d_FDA " << m.metric("d_fda") << ", d_QC "
                << m.metric("d_qc") << ", flipped faces " << m.flipped_faces << " (" << m.branch
                << "), " << m.n_vertices << " vertices\n";
    } else if (task == "analyze") {
      AnalyzeRequest analyze;
      analyze.threads = threads;
      analyze.resume = request.resume;
      analyze.engine = mpi_engine;
      if (!request.shard.empty()) analyze.shard = Shard::parse(request.shard);
      run_analyze(loaded, pipeline, analyze, folder);
    } else if (task == "morph") {
      run_morph(loaded, pipeline, folder);
    } else if (task == "template") {
      const TemplateSummary t = run_template(loaded, pipeline, threads, request.resume, folder);
      std::cout << "template of " << t.specimens << " specimens: " << t.iterations
                << " Karcher updates (" << t.karcher_status << ", |grad| " << t.gradient_norm
                << "), mean d_FDA " << t.mean_d_fda << ", mean d_QC " << t.mean_d_qc
                << ", joint PC1 " << 100 * t.joint_pc1_ratio << " %, " << t.total_seconds << " s\n";
    } else {
      throw ConfigError(loaded.file + ": task '" + task + "' is not available yet");
    }
  } catch (const Interrupted& e) {
    // The journal holds every finished pair; the folder says so and how to continue.
    folder.log(std::string("stopped: ") + e.what());
    try {
      folder.finish("interrupted");
    } catch (const std::exception& f) {
      std::cerr << "fdaqc: warning: " << f.what() << "\n";
    }
    throw Interrupted(std::string(e.what()) + " (run folder " + dir.string() + ")");
  } catch (const std::exception& e) {
    // The first error is the one reported; failing to record it (full disk) must not hide it.
    folder.log(std::string("error: ") + e.what());
    try {
      folder.finish("failed");
    } catch (const std::exception& f) {
      std::cerr << "fdaqc: warning: " << f.what() << "\n";
    }
    throw;
  }
  try {
    folder.finish("success");
  } catch (const std::exception&) {
    try {
      folder.finish("failed");
    } catch (const std::exception&) {
    }
    throw;
  }
  std::cerr << "fdaqc: results in " << dir.string() << "\n";
  return dir;
}

}  // namespace fdaqc::cli
