// `fdaqc cluster`: the clustering stage of an analysis (β sweep, clusters, scores, PERMANOVA,
// MDS, figures; docs/analysis.md) on labelled matrix CSVs from anywhere.
#include <ceres/version.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "commands.h"
#include "fdaqc/analysis/matrices.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/pipeline/cluster_stage.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"
#include "plugins/register_builtin.h"
#include "run_support.h"

namespace fdaqc::cli {
namespace {

// The column named `name` of a table read with a header; IOError naming the file otherwise.
int column(const io::CsvTable& t, const std::string& name) {
  const int c = t.column(name);
  if (c < 0) throw IOError(t.file + ": no column '" + name + "' in the header");
  return c;
}

const std::string& field(const io::CsvTable& t, const io::CsvRow& row, int c) {
  if (c >= static_cast<int>(row.fields.size()))
    throw IOError(t.where(row) + ": fewer fields than the header");
  return row.fields[static_cast<size_t>(c)];
}

// Labels of `ids` from an `id,label` CSV: every id needs exactly one label.
std::vector<std::string> read_labels(const std::string& path, const std::vector<std::string>& ids) {
  const io::CsvTable t = io::read_csv(path, io::CsvHeader::kYes);
  const int ci = column(t, "id"), cl = column(t, "label");
  std::map<std::string, std::string> by_id;
  for (const auto& row : t.rows) {
    const std::string& id = field(t, row, ci);
    if (!by_id.emplace(id, field(t, row, cl)).second)
      throw InputError(t.where(row) + ": specimen '" + id + "' has a second label");
  }
  std::vector<std::string> out;
  for (const auto& id : ids) {
    const auto it = by_id.find(id);
    if (it == by_id.end())
      throw InputError(path + ": no label for specimen '" + id + "' of the matrix");
    out.push_back(it->second);
  }
  return out;
}

// Ordered pairs whose map kept flipped faces, from a pairs.csv of an analysis run (columns
// source, target, flipped_faces).
std::vector<std::pair<int, int>> read_non_bijective(const std::string& path,
                                                    const std::vector<std::string>& ids) {
  const io::CsvTable t = io::read_csv(path, io::CsvHeader::kYes);
  const int cs = column(t, "source"), ct = column(t, "target"), cf = column(t, "flipped_faces");
  std::map<std::string, int> index;
  for (size_t k = 0; k < ids.size(); ++k) index[ids[k]] = static_cast<int>(k);
  std::vector<std::pair<int, int>> out;
  for (const auto& row : t.rows) {
    const auto s = index.find(field(t, row, cs)), d = index.find(field(t, row, ct));
    if (s == index.end() || d == index.end())
      throw InputError(t.where(row) + ": pair " + field(t, row, cs) + " -> " + field(t, row, ct) +
                       " names a specimen that is not in the matrix");
    double flips = 0;
    if (!io::parse_number(field(t, row, cf), flips) || !(flips >= 0))
      throw InputError(t.where(row) + ": flipped_faces '" + field(t, row, cf) +
                       "' is not a non-negative number");
    if (flips > 0) out.emplace_back(s->second, d->second);
  }
  return out;
}

// `m` with rows and columns in the order of `ids` (same set of ids, else InputError).
Eigen::MatrixXd reorder(const analysis::LabelledMatrix& m, const std::vector<std::string>& ids,
                        const std::string& what) {
  std::map<std::string, Eigen::Index> index;
  for (size_t k = 0; k < m.ids.size(); ++k) index[m.ids[k]] = static_cast<Eigen::Index>(k);
  if (index.size() != ids.size())
    throw InputError(what + ": " + std::to_string(m.ids.size()) + " specimens, the first matrix " +
                     std::to_string(ids.size()));
  std::vector<Eigen::Index> at;
  for (const auto& id : ids) {
    const auto it = index.find(id);
    if (it == index.end()) throw InputError(what + ": no specimen '" + id + "'");
    at.push_back(it->second);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(ids.size());
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) out(i, j) = m.values(at[i], at[j]);
  return out;
}

}  // namespace

void add_cluster_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "cluster",
      "Cluster labelled dissimilarity matrices (β sweep of BOUNDARY and INTERIOR, scores, MDS, "
      "PERMANOVA, figures), as the analyze task does after its pairwise maps");
  static std::vector<std::string> matrices;
  static std::string labels, config_path, pairs;
  static RunRequest request;
  cmd->add_option("matrices", matrices,
                  "BOUNDARY.csv [INTERIOR.csv]: labelled square matrices (header id,<ids...>); "
                  "the first is the β = 1 term, the second the β = 0 term; one matrix is "
                  "clustered as it is")
      ->required()
      ->expected(1, 2)
      ->check(CLI::ExistingFile);
  cmd->add_option("--labels", labels, "id,label CSV (labels are used only for scoring)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", config_path, "Run config whose clusterer.* and analysis.* are used")
      ->check(CLI::ExistingFile);
  cmd->add_option("--pairs", pairs,
                  "pairs.csv of an analysis run: maps with flipped faces are flagged "
                  "(analysis.non_bijective)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", request.out, "Run folder")->required();
  add_set_option(cmd, request.sets, "Override a config key: --set clusterer.type=spectral");
  cmd->add_option("--threads", request.threads,
                  "Worker threads of the nested leave-one-out (0 = all cores; default: the "
                  "config's threads)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--force", request.force, "Replace the earlier run in --out DIR");
  cmd->callback([] {
    claim_run_folder(request.out, false, request.force);
    const LoadedConfig loaded =
        config_path.empty()
            ? parse_run_config("", "<defaults>", std::filesystem::current_path().string(),
                               request.sets)
            : load_run_config(config_path, request.sets);
    ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());

    ClusterStageInput input;
    const analysis::LabelledMatrix boundary = analysis::read_matrix_csv(matrices[0]);
    input.ids = boundary.ids;
    input.boundary = boundary.values;
    input.boundary_name = std::filesystem::path(matrices[0]).stem().string();
    if (matrices.size() == 2) {
      input.interior = reorder(analysis::read_matrix_csv(matrices[1]), input.ids, matrices[1]);
      input.interior_name = std::filesystem::path(matrices[1]).stem().string();
      if (input.interior_name == input.boundary_name) {
        input.boundary_name += "_boundary";
        input.interior_name += "_interior";
      }
    }
    input.labels = read_labels(labels, input.ids);
    input.non_bijective_known = !pairs.empty();
    if (!pairs.empty()) input.non_bijective = read_non_bijective(pairs, input.ids);

    RunFolder folder(request.out);
    folder.write_resolved_config(pipeline.resolved);
    Provenance provenance;
    provenance.command_line = command_line();
    provenance.seed = loaded.config.seed;
    int threads = request.threads >= 0 ? request.threads : loaded.config.threads;
    if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    provenance.threads = threads;
    provenance.extra_dependencies = {{"ceres", CERES_VERSION_STRING}};
    folder.start(provenance);
    try {
      run_cluster_stage(input, loaded.config.analysis, *pipeline.clusterer,
                        loaded.config.clusterer.type, loaded.config.seed, folder, threads,
                        loaded.config.figures);
    } catch (const std::exception& e) {
      folder.log(std::string("error: ") + e.what());
      folder.finish("failed");
      throw;
    }
    folder.finish("success");
    std::cerr << "fdaqc: results in " << request.out << "\n";
  });
}

}  // namespace fdaqc::cli
