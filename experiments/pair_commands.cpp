// `fdaqc register SOURCE TARGET` and `fdaqc map SOURCE TARGET`: one pair, from outline files,
// images or `manifest.csv#id`.
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/stopwatch.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/figures.h"
#include "fdaqc/pipeline/map_pair.h"
#include "fdaqc/pipeline/map_task.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"
#include "plugins/register_builtin.h"
#include "run_support.h"

namespace fdaqc::cli {

namespace {

struct PairRequest {
  std::string source, target, config, registrar, out;
  std::vector<std::string> sets;
  bool json = false;
  bool force = false;
};

LoadedConfig pair_config(const PairRequest& r) {
  std::vector<std::string> sets;
  if (!r.registrar.empty()) sets.push_back("registrar.type=" + r.registrar);
  sets.insert(sets.end(), r.sets.begin(), r.sets.end());
  return r.config.empty() ? parse_run_config("", "<command line>", ".", sets)
                          : load_run_config(r.config, sets);
}

std::string num(double x) { return config::shortest_double(x); }

/// The points of `curve`'s outline at the arc parameters `t` (boundary landmarks, for figures).
Points2 on_outline(const SrvfCurve& curve, const std::vector<double>& t) {
  Points2 p(static_cast<Eigen::Index>(t.size()), 2);
  for (size_t k = 0; k < t.size(); ++k)
    p.row(static_cast<Eigen::Index>(k)) = point_at_arc_parameter(curve.outline, t[k]).transpose();
  return p;
}

}  // namespace

void add_register_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("register", "Elastic (SRVF) registration of two outlines");
  static PairRequest r;
  cmd->add_option("source", r.source, "Outline file, image, or manifest.csv#id")->required();
  cmd->add_option("target", r.target, "Outline file, image, or manifest.csv#id")->required();
  cmd->add_option("--registrar", r.registrar, "Registrar plugin (default shift_sparse_dp)");
  cmd->add_option("--config", r.config, "Config to take the registrar and dataset options from")
      ->check(CLI::ExistingFile);
  add_set_option(cmd, r.sets, "Override a config key, e.g. registrar.params.max_step=4");
  cmd->add_flag("--json", r.json, "Print one JSON object");
  cmd->add_option("--out", r.out, "Folder for the correspondence figure and CSV");
  cmd->add_flag("--force", r.force, "Replace the earlier run in --out DIR");
  cmd->callback([] {
    if (!r.out.empty()) claim_run_folder(r.out, false, r.force);
    const LoadedConfig loaded = pair_config(r);
    const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
    const int n = loaded.config.dataset.n_samples;
    const Specimen a = io::load_specimen(r.source, loaded.config.dataset.loading);
    const Specimen b = io::load_specimen(r.target, loaded.config.dataset.loading);
    const SrvfCurve ca = prepare_srvf_curve(a.outline, n);
    const SrvfCurve cb = prepare_srvf_curve(b.outline, n);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<double> la = boundary_arc_parameters(a, ca);
    const std::vector<double> lb = boundary_arc_parameters(b, cb);
    const RegistrationResult res = register_specimens(*pipeline.registrar, a, ca, la, b, cb, lb);
    const double ms = ms_since(start);
    const Points2 matched = boundary_targets(res, cb);
    const Eigen::VectorXd u = res.correspondence_at_samples();
    if (r.json) {
      nlohmann::json j;
      j["registrar"] = loaded.config.registrar.type;
      j["source"] = a.id;
      j["target"] = b.id;
      j["n_samples"] = n;
      j["shift"] = res.shift;
      j["shift_samples"] = res.shift_samples;
      j["rotation_deg"] = res.rotation * 180.0 / M_PI;
      j["inner_product"] = res.inner_product;
      j["distance"] = res.distance;
      j["status"] = to_string(res.status);
      j["boundary_landmarks"] = la.size();
      j["time_ms"] = ms;
      nlohmann::json corr = nlohmann::json::array();
      for (int i = 0; i < n; ++i)
        corr.push_back({{"t", static_cast<double>(i) / n},
                        {"u", u(i)},
                        {"source", {ca.original.points(i, 0), ca.original.points(i, 1)}},
                        {"target", {matched(i, 0), matched(i, 1)}}});
      j["correspondence"] = corr;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "registrar      " << loaded.config.registrar.type << "\n"
                << "source/target  " << a.id << " -> " << b.id << " (" << n << " samples)\n"
                << "distance       " << num(res.distance) << " rad (inner product "
                << num(res.inner_product) << ")\n"
                << "shift          " << res.shift_samples << " samples (" << num(res.shift) << ")\n"
                << "rotation       " << num(res.rotation * 180.0 / M_PI) << " deg\n"
                << "status         " << to_string(res.status) << "\n";
      if (!la.empty()) std::cout << "constraints    " << la.size() << " boundary landmark pairs\n";
      std::cout << "time           " << num(std::round(ms * 1000) / 1000) << " ms\n";
    }
    if (!r.out.empty()) {
      RunFolder folder(r.out);
      folder.write_resolved_config(pipeline.resolved);
      std::ostringstream csv;
      csv << "i,t,u,source_x,source_y,target_x,target_y\n";
      for (int i = 0; i < n; ++i)
        csv << i << "," << num(static_cast<double>(i) / n) << "," << num(u(i)) << ","
            << num(ca.original.points(i, 0)) << "," << num(ca.original.points(i, 1)) << ","
            << num(matched(i, 0)) << "," << num(matched(i, 1)) << "\n";
      write_file_atomic(folder.file("correspondence.csv"), csv.str());
      write_correspondence_figure(ca, cb, res,
                                  a.id + " → " + b.id + " (" + loaded.config.registrar.type + ")",
                                  folder.file("figures/correspondence"), loaded.config.figures,
                                  on_outline(ca, la), on_outline(cb, lb));
      folder.log("register " + a.id + " -> " + b.id + ": d_FDA " + num(res.distance));
      if (!r.json) std::cerr << "fdaqc: results in " << r.out << "\n";
    }
  });
}

void add_map_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "map", "FDA-QC map of one shape onto another: registration, mesh, LBS, overlap correction");
  static PairRequest r;
  cmd->add_option("source", r.source, "Outline file, image, or manifest.csv#id")->required();
  cmd->add_option("target", r.target, "Outline file, image, or manifest.csv#id")->required();
  cmd->add_option("--config", r.config, "Config choosing the plugins (registrar, mesher, ...)")
      ->check(CLI::ExistingFile);
  add_set_option(cmd, r.sets, "Override a config key, e.g. dataset.use_landmarks=false");
  cmd->add_flag("--json", r.json, "Print a JSON summary");
  cmd->add_option("--out", r.out, "Run folder for meshes, fields and figures")->required();
  cmd->add_flag("--force", r.force, "Replace the earlier run in --out DIR");
  cmd->callback([] {
    claim_run_folder(r.out, false, r.force);
    const LoadedConfig loaded = pair_config(r);
    const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
    const RunConfig& c = loaded.config;
    const Specimen a = io::load_specimen(r.source, c.dataset.loading);
    const Specimen b = io::load_specimen(r.target, c.dataset.loading);
    RunFolder folder(r.out);
    folder.write_resolved_config(pipeline.resolved);
    Provenance provenance;
    provenance.command_line = command_line();
    provenance.seed = c.seed;
    provenance.threads = 1;
    provenance.extra_dependencies = builtin_plugin_dependency_versions();
    folder.start(provenance);
    // The same outputs as a `task: map` run config (pipeline/map_task.h).
    const MapTaskSummary s = map_specimens(loaded, pipeline, a, b, folder);
    folder.finish(s.status);
    if (r.json) {
      std::ifstream in(folder.file("summary.json"));
      std::cout << in.rdbuf();
    } else {
      std::cout << s.source << " -> " << s.target << ": d_FDA " << num(s.metric("d_fda"))
                << ", d_QC " << num(s.metric("d_qc")) << ", flipped faces " << s.flipped_faces
                << " (" << s.branch << "), " << s.n_vertices << " vertices\n";
      std::cerr << "fdaqc: results in " << r.out << "\n";
    }
  });
}

}  // namespace fdaqc::cli
