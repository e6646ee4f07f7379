// `fdaqc export-outlines MANIFEST --out DIR`: the outlines and landmarks as fdaqc loaded them
// (image tracing, orientation, scale), for R: a long CSV that Momocs reads, and a TPS file with
// the outline as a CURVES= block that geomorph's readland.tps(..., readcurves = TRUE) reads.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/options.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/io/tps.h"
#include "fdaqc/pipeline/run_folder.h"
#include "plugins/register_builtin.h"
#include "run_support.h"

namespace fdaqc::cli {

namespace {

std::string num(double x) { return config::shortest_double(x); }

/// outlines.csv: one row per outline point, `id,point,x,y` (Momocs: split the rows by id into
/// coordinate matrices, `Out(lapply(split(df[c("x", "y")], df$id), as.matrix))`).
std::string outlines_csv(const std::vector<Specimen>& specimens) {
  std::ostringstream s;
  s << "id,point,x,y\n";
  for (const auto& sp : specimens)
    for (Eigen::Index k = 0; k < sp.outline.size(); ++k)
      s << io::csv_field(sp.id) << "," << k << "," << num(sp.outline.points(k, 0)) << ","
        << num(sp.outline.points(k, 1)) << "\n";
  return s.str();
}

/// specimens.csv: id, label and the manifest's covariates, one row per specimen (Momocs' $fac).
std::string specimens_csv(const std::vector<Specimen>& specimens) {
  std::ostringstream s;
  s << "id,label,points,landmarks";
  for (const auto& [name, value] : specimens.front().covariates) s << "," << io::csv_field(name);
  s << "\n";
  for (const auto& sp : specimens) {
    s << io::csv_field(sp.id) << "," << io::csv_field(sp.label) << "," << sp.outline.size() << ","
      << sp.landmarks.size();
    for (const auto& [name, value] : sp.covariates) s << "," << io::csv_field(value);
    s << "\n";
  }
  return s.str();
}

std::vector<io::TpsRecord> tps_records(const std::vector<Specimen>& specimens) {
  std::vector<io::TpsRecord> out;
  for (size_t k = 0; k < specimens.size(); ++k) {
    const Specimen& sp = specimens[k];
    io::TpsRecord r;
    r.index = static_cast<int>(k);
    r.landmarks = sp.landmarks;
    if (r.landmarks.points.cols() != 2) r.landmarks.points.resize(0, 2);
    r.curves.push_back(sp.outline.points);
    r.id = sp.id;
    if (sp.frame && !sp.frame->image_path.empty())
      r.image = std::filesystem::path(sp.frame->image_path).filename().string();
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

void add_export_outlines_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "export-outlines",
      "Write the outlines and landmarks of a dataset as loaded (traced from images, CCW, y-up, "
      "scaled): outlines.csv (long, for Momocs), outlines.tps (CURVES=, for geomorph), "
      "specimens.csv");
  static std::string manifest, config_path;
  static int samples = 0;
  static RunRequest request;
  cmd->add_option("manifest", manifest, "Dataset manifest CSV (id,outline,landmarks,label)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", config_path, "Config whose dataset options to use")
      ->check(CLI::ExistingFile);
  cmd->add_option("--samples", samples,
                  "Resample every outline to N points equally spaced by arc length (0 = as "
                  "traced)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--out", request.out, "Folder for the exported files")->required();
  add_set_option(cmd, request.sets,
                 "Override a config key, e.g. dataset.loading.image.preset=bee_wing");
  cmd->add_flag("--force", request.force, "Replace an earlier export in --out DIR");
  cmd->callback([] {
    if (samples > 0 && samples < 3)
      throw ConfigError("--samples " + std::to_string(samples) + ": an outline needs at least 3");
    claim_run_folder(request.out, false, request.force);
    const LoadedConfig loaded = config_path.empty()
                                    ? parse_run_config("", "<command line>", ".", request.sets)
                                    : load_run_config(config_path, request.sets);
    io::DatasetReport report;
    std::vector<Specimen> specimens =
        io::load_dataset(manifest, loaded.config.dataset.loading, &report);
    if (samples > 0)
      for (auto& sp : specimens) sp.outline = resample_arc_length(sp.outline, samples);
    RunFolder folder(request.out);
    Provenance provenance;
    provenance.command_line = command_line();
    provenance.input_paths.emplace_back("dataset.manifest",
                                        std::filesystem::absolute(manifest).string());
    provenance.extra_dependencies = builtin_plugin_dependency_versions();
    folder.start(provenance);
    for (const auto& line : report.lines()) folder.log(line);
    write_file_atomic(folder.file("outlines.csv"), outlines_csv(specimens));
    write_file_atomic(folder.file("specimens.csv"), specimens_csv(specimens));
    io::write_tps(folder.file("outlines.tps"), tps_records(specimens));
    folder.finish("success");
    std::cout << specimens.size() << " outlines"
              << (samples > 0 ? " resampled to " + std::to_string(samples) + " points" : "")
              << " -> " << (std::filesystem::path(request.out) / "outlines.csv").string() << ", "
              << (std::filesystem::path(request.out) / "outlines.tps").string() << "\n";
  });
}

}  // namespace fdaqc::cli
