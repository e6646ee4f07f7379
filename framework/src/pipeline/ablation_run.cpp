// Running an ablation: every variant in its own run folder, its row kept in a done marker so
// that --resume skips the variants that finished with the same resolved config.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "ablation_internal.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/stopwatch.h"
#include "fdaqc/pipeline/ablation.h"
#include "fdaqc/pipeline/analyze.h"
#include "fdaqc/pipeline/interrupt.h"
#include "fdaqc/pipeline/map_task.h"
#include "fdaqc/pipeline/resolve.h"

namespace fdaqc {

using ablation_detail::analyze_metrics;
using ablation_detail::map_metrics;

namespace {

// Resolved config without `threads`, which changes speed but not results: a variant run with
// other --threads is still the same variant on --resume.
std::string comparable_resolved(const YAML::Node& resolved) {
  YAML::Node copy = YAML::Clone(resolved);
  copy.remove("threads");
  return YAML::Dump(copy);
}

// ---- the done marker of a variant: its row, written last and atomically ----

nlohmann::json row_to_json(const AblationConfig& c, const AblationRow& row,
                           const std::string& resolved) {
  nlohmann::json j;
  j["index"] = row.index;
  j["name"] = row.name;
  j["values"] = row.values;
  j["status"] = row.ok ? "ok" : "failed";
  j["reason"] = row.reason;
  nlohmann::json m = nlohmann::json::object();
  for (size_t k = 0; k < c.metrics.size() && k < row.metrics.size(); ++k)
    m[c.metrics[k]] = row.metrics[k];
  j["metrics"] = m;
  j["time_ms"] = row.time_ms;
  j["resolved_config"] = resolved;
  return j;
}

// A finished variant's row if its marker holds every metric asked for and was made from the
// same resolved config; nullopt otherwise (then the variant is run again).
std::optional<AblationRow> read_marker(const AblationConfig& c, const std::filesystem::path& path,
                                       const std::string& resolved) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  nlohmann::json j;
  try {
    in >> j;
    if (j.at("resolved_config").get<std::string>() != resolved) return std::nullopt;
    AblationRow row;
    row.index = j.at("index").get<int>();
    row.name = j.at("name").get<std::string>();
    row.values = j.at("values").get<std::vector<std::string>>();
    row.ok = j.at("status").get<std::string>() == "ok";
    row.reason = j.at("reason").get<std::string>();
    row.time_ms = j.at("time_ms").get<double>();
    const auto& m = j.at("metrics");
    for (const auto& name : c.metrics) {
      if (row.ok && !m.contains(name)) return std::nullopt;  // a column added since
      row.metrics.push_back(m.contains(name) ? m.at(name).get<std::string>() : "");
    }
    row.reused = true;
    return row;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable marker: redo the variant
  }
}

// ---- one variant ----

// A variant's run config and pipeline, resolved; a variant whose combination the config
// rejects has the reason in config_problem instead.
struct VariantSetup {
  LoadedConfig loaded;
  ResolvedPipeline pipeline;
  std::string resolved_text, config_problem;
};

// Resolve first: a variant whose combination the config rejects is a failed variant.
VariantSetup resolve_variant(const AblationConfig& c, const AblationVariant& v,
                             const Registries& registries, const AblationRequest& request) {
  VariantSetup s;
  try {
    s.loaded = variant_config(c, v);
    if (request.threads >= 0) s.loaded.config.threads = request.threads;
    s.pipeline = resolve_pipeline(s.loaded, registries);
    s.pipeline.resolved["threads"] = s.loaded.config.threads;
    s.resolved_text = comparable_resolved(s.pipeline.resolved);
  } catch (const ConfigError& e) {
    s.config_problem = e.what();
    s.resolved_text = "config error: " + s.config_problem;
  }
  return s;
}

// Removes a variant's folder (to run it afresh); throws IOError if that fails.
void clear_variant_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (ec) throw IOError(dir.string() + ": cannot clear the variant folder (" + ec.message() + ")");
}

// Runs a resolved variant in its run folder `dir` and fills the row's metrics, time and status;
// a failing run is recorded in the row and the folder's log, not thrown.
void run_variant(const AblationConfig& c, const AblationRequest& request,
                 const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                 const std::filesystem::path& dir, AblationRow& row) {
  RunFolder folder(dir);
  folder.write_resolved_config(pipeline.resolved);
  Provenance provenance = request.provenance;
  provenance.seed = loaded.config.seed;
  provenance.threads = loaded.config.threads > 0
                           ? loaded.config.threads
                           : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  folder.start(provenance);
  const auto start = std::chrono::steady_clock::now();
  try {
    if (c.task == "map") {
      const MapTaskSummary s = run_map_task(loaded, pipeline, folder);
      row.time_ms = ms_since(start);
      row.metrics = map_metrics(s, c.metrics);
    } else {
      AnalyzeRequest analyze;
      analyze.threads = provenance.threads;
      run_analyze(loaded, pipeline, analyze, folder);
      row.time_ms = ms_since(start);
      row.metrics = analyze_metrics(dir, c.metrics);
    }
    row.ok = true;
    folder.finish("success");
  } catch (const Interrupted& e) {
    // Ctrl-C: not a failed variant. The ablation stops; --resume redoes this variant.
    folder.log(std::string("stopped: ") + e.what());
    folder.finish("interrupted");
    throw;
  } catch (const std::exception& e) {
    row.time_ms = ms_since(start);
    row.ok = false;
    row.reason = e.what();
    row.metrics.assign(c.metrics.size(), "");
    folder.log(std::string("error: ") + e.what());
    folder.finish("failed");
  }
}

}  // namespace

AblationResult run_ablation(const AblationConfig& c, const Registries& registries,
                            const AblationRequest& request) {
  RunFolder top(request.out);
  write_file_atomic(top.file("ablation.resolved.yaml"), YAML::Dump(c.resolved()) + "\n");
  top.start(request.provenance);
  const std::vector<AblationVariant> variants = expand_grid(c);
  top.log("ablation of " + c.base + ": " + std::to_string(variants.size()) + " variants" +
          (request.resume ? " (resume)" : ""));
  AblationResult result;
  const auto say = [&](const std::string& line) {
    top.log(line);
    if (!request.quiet) std::cerr << "ablate: " << line << "\n";
  };
  for (const auto& v : variants) {
    if (stop_requested()) {
      top.log("interrupted by " + stop_signal_name() + "; continue with --resume");
      top.finish("interrupted");
      throw Interrupted(
          "interrupted by " + stop_signal_name() + " after " + std::to_string(result.rows.size()) +
          " of " + std::to_string(variants.size()) +
          " variants; continue with fdaqc ablate ... --resume --out " + request.out.string());
    }
    AblationRow row;
    row.index = v.index;
    row.name = v.name;
    for (size_t a = 0; a < c.axes.size(); ++a)
      row.values.push_back(c.axes[a].labels[static_cast<size_t>(v.choice[a])]);
    const std::filesystem::path dir = request.out / "variants" / v.name;
    const std::string progress =
        "[" + std::to_string(v.index + 1) + "/" + std::to_string(variants.size()) + "] " + v.name;

    const VariantSetup s = resolve_variant(c, v, registries, request);

    if (request.resume) {
      if (auto done = read_marker(c, dir / "variant.json", s.resolved_text)) {
        say(progress + ": finished before, kept");
        ++result.reused;
        if (!done->ok) ++result.failed;
        result.rows.push_back(*done);
        continue;
      }
    }
    // Not finished (interrupted, changed since, or no --resume): start the variant afresh.
    clear_variant_folder(dir);

    if (!s.config_problem.empty()) {
      row.ok = false;
      row.reason = s.config_problem;
      row.metrics.assign(c.metrics.size(), "");
    } else {
      try {
        run_variant(c, request, s.loaded, s.pipeline, dir, row);
      } catch (const Interrupted& e) {
        top.log(std::string("stopped in variant ") + v.name + ": " + e.what());
        top.finish("interrupted");
        throw Interrupted(std::string(e.what()) + " (variant " + v.name +
                          "; continue the ablation with --resume --out " + request.out.string() +
                          ")");
      }
    }
    write_file_atomic(dir / "variant.json", row_to_json(c, row, s.resolved_text).dump(2) + "\n");
    if (!row.ok) ++result.failed;
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.2f s", row.time_ms / 1000.0);
    say(progress + (row.ok ? ": ok, " + std::string(secs) : ": failed (" + row.reason + ")"));
    result.rows.push_back(std::move(row));
  }
  write_ablation_outputs(c, result.rows, request.out);
  top.log("ablation: " + std::to_string(result.rows.size()) + " variants, " +
          std::to_string(result.failed) + " failed, " + std::to_string(result.reused) +
          " kept from before");
  top.finish(result.failed == 0 ? "success" : "success_with_failed_variants");
  return result;
}

}  // namespace fdaqc
