#include "fdaqc/pipeline/analyze.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "fdaqc/analysis/beta_sweep.h"
#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/mds.h"
#include "fdaqc/analysis/permanova.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/progress.h"
#include "fdaqc/viz/figure.h"

namespace fdaqc {

namespace {

std::vector<Specimen> load_specimens(const LoadedConfig& loaded, RunFolder& folder) {
  const std::string manifest = resolve_path(loaded, loaded.config.dataset.manifest);
  if (manifest.empty()) throw ConfigError(loaded.file + ": dataset.manifest is not set");
  io::DatasetReport report;
  auto specimens = io::load_dataset(manifest, loaded.config.dataset.loading, &report);
  for (const auto& line : report.lines()) folder.log(line);
  return specimens;
}

std::string num(double x) { return config::shortest_double(x); }

void write_beta_figure(const analysis::BetaSweepResult& sweep, const std::string& title,
                       const std::filesystem::path& stem) {
  const Eigen::Index n = static_cast<Eigen::Index>(sweep.rows.size());
  Eigen::VectorXd beta(n), ari(n), nmi(n), pur(n), loo(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& r = sweep.rows[static_cast<size_t>(k)];
    beta(k) = r.beta;
    ari(k) = r.ari;
    nmi(k) = r.nmi;
    pur(k) = r.purity;
    loo(k) = r.loo_1nn;
  }
  viz::Figure fig({.width = 900, .height = 520, .title = title});
  viz::Panel& p = fig.panel(0);
  p.set_axes(true).set_grid(true).set_x_label("β (weight of the boundary term D_FDA)");
  p.set_y_label("score").set_x_range(0, 1).set_y_range(std::min(0.0, ari.minCoeff()) - 0.02, 1.02);
  p.line(beta, ari, {.color = viz::category_color(0), .width = 2.0}, "ARI");
  p.line(beta, nmi, {.color = viz::category_color(1), .width = 2.0}, "NMI");
  p.line(beta, pur, {.color = viz::category_color(2), .width = 2.0}, "purity");
  p.line(beta, loo, {.color = viz::category_color(3), .width = 1.5, .dash = {4, 3}},
         "LOO 1-NN accuracy");
  char label[64];
  std::snprintf(label, sizeof label, "β* = %.2f", sweep.best_beta);
  p.vline(sweep.best_beta, {.color = viz::colors::dark_grey, .dash = {5, 3}}, label);
  p.set_legend(viz::LegendPosition::OutsideRight);
  fig.save_png_and_svg(stem);
}

void write_mds_figure(const analysis::MdsResult& mds, const std::vector<int>& labels,
                      const std::vector<std::string>& label_names, const std::vector<int>& clusters,
                      const std::string& title, const std::filesystem::path& stem) {
  viz::Figure fig({.width = 900, .height = 640, .title = title});
  viz::Panel& p = fig.panel(0);
  p.set_axes(true).set_grid(true).set_equal_aspect(true).set_x_label("MDS 1").set_y_label("MDS 2");
  Points2 xy(mds.coordinates.rows(), 2);
  xy.col(0) = mds.coordinates.col(0);
  xy.col(1) = mds.coordinates.cols() > 1 ? Eigen::VectorXd(mds.coordinates.col(1))
                                         : Eigen::VectorXd::Zero(mds.coordinates.rows());
  int n_clusters = 0;
  for (int c : clusters) n_clusters = std::max(n_clusters, c + 1);
  std::vector<std::string> cluster_names;
  for (int c = 0; c < n_clusters; ++c) cluster_names.push_back("cluster " + std::to_string(c));
  viz::scatter_by_category(p, xy, labels, clusters, label_names, cluster_names, "label", "cluster");
  fig.save_png_and_svg(stem);
}

}  // namespace

void finish_analysis(const std::vector<Specimen>& specimens, const std::vector<PairRecord>& records,
                     const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                     RunFolder& folder) {
  const int n = static_cast<int>(specimens.size());
  std::vector<std::string> ids, label_strings;
  for (const auto& s : specimens) {
    ids.push_back(s.id);
    label_strings.push_back(s.label);
  }
  // pairs.csv: one row per ordered pair, the columns of PairRecord's field list.
  write_file_atomic(folder.file("pairs.csv"), io::records_csv(records));

  // Every metric gets its directed and symmetrised matrix; the two that D(β) fuses
  // (analysis.fuse, checked by resolve_pipeline) must exist and are also normalised (§3.3).
  const FuseOptions& fuse = loaded.config.analysis.fuse;
  auto write = [&](const std::string& name, const Eigen::MatrixXd& m) {
    analysis::write_matrix_csv({ids, m}, folder.file("matrices/" + name + ".csv"));
  };
  std::map<std::string, Eigen::MatrixXd> symmetric;
  for (const std::string& name : pipeline.metric_names()) {
    const bool fused = name == fuse.boundary || name == fuse.interior;
    std::vector<std::pair<int, int>> filled;
    Eigen::MatrixXd dir;
    try {
      dir = directed_matrix(records, n, name, &filled);
    } catch (const SolverError& e) {
      if (fused) throw;
      folder.log("metric " + name + ": no matrix written (" + e.what() + ")");
      continue;
    }
    if (name == fuse.boundary)
      for (const auto& [i, j] : filled)
        folder.log("pair " + ids[static_cast<size_t>(i)] + " -> " + ids[static_cast<size_t>(j)] +
                   " failed; its entries use the reverse direction");
    write(name + "_directed", dir);
    symmetric[name] = analysis::symmetrise(dir);
    write(name, symmetric[name]);
  }
  const Eigen::MatrixXd boundary_n = analysis::robust_normalise(symmetric.at(fuse.boundary));
  const Eigen::MatrixXd interior_n = analysis::robust_normalise(symmetric.at(fuse.interior));
  write(fuse.boundary + "_normalised", boundary_n);
  write(fuse.interior + "_normalised", interior_n);

  const std::vector<int> labels = analysis::encode_labels(label_strings);
  std::vector<std::string> label_names;
  {
    std::map<int, std::string> by_code;
    for (size_t k = 0; k < labels.size(); ++k) by_code[labels[k]] = label_strings[k];
    for (const auto& [code, name] : by_code) label_names.push_back(name);
  }
  analysis::BetaSweepOptions sweep_options;
  sweep_options.steps = loaded.config.analysis.beta_steps;
  const analysis::BetaSweepResult sweep =
      analysis::beta_sweep(boundary_n, interior_n, *pipeline.clusterer, labels, sweep_options);
  analysis::write_beta_sweep_csv(sweep, folder.file("beta_sweep.csv"));
  write("d_combined_best_beta", sweep.best_dissimilarity);
  const auto& best = sweep.rows[static_cast<size_t>(sweep.best)];

  std::ostringstream clusters;
  clusters << "index,id,label,cluster\n";
  for (int k = 0; k < n; ++k)
    clusters << k << "," << io::csv_field(ids[static_cast<size_t>(k)]) << ","
             << io::csv_field(label_strings[static_cast<size_t>(k)]) << ","
             << sweep.best_clustering.labels[static_cast<size_t>(k)] << "\n";
  write_file_atomic(folder.file("clusters.csv"), clusters.str());

  analysis::PermanovaOptions perm_options;
  perm_options.permutations = loaded.config.analysis.permutations;
  perm_options.seed = static_cast<std::uint64_t>(loaded.config.seed);
  std::ostringstream perm;
  perm << "matrix,beta,groups,permutations,seed,pseudo_f,r_squared,p_value\n";
  auto add_perm = [&](const std::string& name, double beta, const Eigen::MatrixXd& d) {
    const auto r = analysis::permanova(d, labels, perm_options);
    perm << name << "," << num(beta) << "," << r.n_groups << "," << r.permutations << ","
         << perm_options.seed << "," << num(r.pseudo_f) << "," << num(r.r_squared) << ","
         << num(r.p_value) << "\n";
  };
  const bool several_groups = label_names.size() > 1;
  if (several_groups) {
    add_perm("d_combined_best_beta", sweep.best_beta, sweep.best_dissimilarity);
    add_perm(fuse.boundary + "_normalised", 1.0, boundary_n);
    add_perm(fuse.interior + "_normalised", 0.0, interior_n);
    write_file_atomic(folder.file("permanova.csv"), perm.str());
  }

  std::ostringstream scores;
  scores << "beta_star,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,clusterer\n";
  scores << num(best.beta) << "," << best.n_clusters << "," << best.n_singletons << ","
         << num(best.ari) << "," << num(best.nmi) << "," << num(best.purity) << ","
         << num(best.loo_1nn) << "," << loaded.config.clusterer.type << "\n";
  write_file_atomic(folder.file("scores.csv"), scores.str());

  const analysis::MdsResult mds = analysis::classical_mds(sweep.best_dissimilarity, 2);
  std::ostringstream mds_csv;
  mds_csv << "index,id,label,cluster,mds1,mds2\n";
  for (int k = 0; k < n; ++k)
    mds_csv << k << "," << io::csv_field(ids[static_cast<size_t>(k)]) << ","
            << io::csv_field(label_strings[static_cast<size_t>(k)]) << ","
            << sweep.best_clustering.labels[static_cast<size_t>(k)] << ","
            << num(mds.coordinates(k, 0)) << ","
            << num(mds.coordinates.cols() > 1 ? mds.coordinates(k, 1) : 0.0) << "\n";
  write_file_atomic(folder.file("mds.csv"), mds_csv.str());

  if (loaded.config.analysis.figures) {
    char title[200];
    std::snprintf(title, sizeof title, "β sweep (%s): β* = %.2f, ARI %.3f, NMI %.3f",
                  loaded.config.clusterer.type.c_str(), best.beta, best.ari, best.nmi);
    write_beta_figure(sweep, title, folder.file("figures/beta_sweep"));
    std::snprintf(title, sizeof title, "classical MDS of D(β* = %.2f): %d clusters", best.beta,
                  best.n_clusters);
    write_mds_figure(mds, labels, label_names, sweep.best_clustering.labels, title,
                     folder.file("figures/mds"));
  }
  folder.log("analysis: beta* = " + num(best.beta) + ", ARI " + num(best.ari) + ", NMI " +
             num(best.nmi) + ", purity " + num(best.purity) + ", " +
             std::to_string(best.n_clusters) + " clusters");
}

void run_analyze(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                 const AnalyzeRequest& request, RunFolder& folder) {
  const std::vector<Specimen> specimens = load_specimens(loaded, folder);
  PairwiseOptions options;
  options.n_samples = loaded.config.dataset.n_samples;
  options.use_landmarks = loaded.config.dataset.use_landmarks;
  options.threads = request.threads;
  options.shard = request.shard;
  options.resume = request.resume;
  options.journal = folder.file("pairs.journal.jsonl");
  const long n = static_cast<long>(specimens.size());
  long total = 0;
  for (long i = 0; i < n; ++i)
    if (request.shard.owns_source(static_cast<int>(i))) total += n - 1;
  ProgressReporter progress("pairs", total);
  const PairwiseResult result = run_pairwise(specimens, pipeline, options, &progress, &folder);
  progress.finish();
  folder.log("pairwise: " + std::to_string(result.records.size()) + " pairs, " +
             std::to_string(result.failed) + " failed, shape preparation " +
             num(std::round(result.shape_prep_ms)) + " ms");
  if (request.shard.count > 1) {
    folder.log("shard " + std::to_string(request.shard.index) + "/" +
               std::to_string(request.shard.count) + " done; finish with fdaqc merge");
    return;
  }
  finish_analysis(specimens, result.records, loaded, pipeline, folder);
}

void merge_shards(const std::vector<std::filesystem::path>& shard_folders,
                  const LoadedConfig& loaded, const ResolvedPipeline& pipeline, RunFolder& folder) {
  const std::vector<Specimen> specimens = load_specimens(loaded, folder);
  const int n = static_cast<int>(specimens.size());
  std::map<std::pair<int, int>, PairRecord> by_pair;
  for (const auto& dir : shard_folders) {
    const auto journal = dir / "pairs.journal.jsonl";
    if (!std::filesystem::exists(journal))
      throw InputError(journal.string() + ": no journal in this shard folder");
    for (const auto& r : read_journal(journal, pipeline.metric_names())) {
      if (r.i < 0 || r.i >= n || r.j < 0 || r.j >= n)
        throw InputError(journal.string() + ": pair outside the dataset");
      by_pair.emplace(std::make_pair(r.i, r.j), r);
    }
  }
  std::vector<PairRecord> records;
  for (const auto& [key, r] : by_pair) records.push_back(r);
  const size_t expected = static_cast<size_t>(n) * static_cast<size_t>(n - 1);
  if (records.size() != expected)
    throw InputError("merge: the shards hold " + std::to_string(records.size()) + " of " +
                     std::to_string(expected) + " pairs; run the missing shards first");
  folder.log("merge: " + std::to_string(shard_folders.size()) + " shards, " +
             std::to_string(records.size()) + " pairs");
  finish_analysis(specimens, records, loaded, pipeline, folder);
}

}  // namespace fdaqc
