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
#include "fdaqc/io/csv.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/fingerprint.h"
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

void write_pairs_csv(const std::vector<Specimen>& specimens, const std::vector<PairRecord>& records,
                     const ResolvedPipeline& pipeline, const std::filesystem::path& path) {
  std::ostringstream s;
  s << "i,j,source,target,d_fda,d_qc";
  for (const auto& [name, metric] : pipeline.metrics) s << "," << name;
  s << ",flipped_faces,iterations,landmark_residual_max,status,branch,ms,error\n";
  for (const auto& r : records) {
    s << r.i << "," << r.j << "," << io::csv_field(specimens[static_cast<size_t>(r.i)].id) << ","
      << io::csv_field(specimens[static_cast<size_t>(r.j)].id) << "," << num(r.d_fda) << ","
      << num(r.d_qc);
    for (size_t m = 0; m < pipeline.metrics.size(); ++m)
      s << "," << (m < r.metrics.size() && std::isfinite(r.metrics[m]) ? num(r.metrics[m]) : "");
    s << "," << r.flipped_faces << "," << r.iterations << "," << num(r.landmark_residual_max) << ","
      << r.status << "," << io::csv_field(r.branch) << "," << num(std::round(r.ms * 1000) / 1000)
      << "," << io::csv_field(r.error) << "\n";
  }
  write_file_atomic(path, s.str());
}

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
  write_pairs_csv(specimens, records, pipeline, folder.file("pairs.csv"));

  std::vector<std::pair<int, int>> filled;
  const Eigen::MatrixXd fda_dir = directed_matrix(records, n, &PairRecord::d_fda, &filled);
  const Eigen::MatrixXd qc_dir = directed_matrix(records, n, &PairRecord::d_qc);
  for (const auto& [i, j] : filled)
    folder.log("pair " + ids[static_cast<size_t>(i)] + " -> " + ids[static_cast<size_t>(j)] +
               " failed; its entries use the reverse direction");
  auto write = [&](const std::string& name, const Eigen::MatrixXd& m) {
    analysis::write_matrix_csv({ids, m}, folder.file("matrices/" + name + ".csv"));
  };
  write("d_fda_directed", fda_dir);
  write("d_qc_directed", qc_dir);
  const Eigen::MatrixXd fda = analysis::symmetrise(fda_dir);
  const Eigen::MatrixXd qc = analysis::symmetrise(qc_dir);
  write("d_fda", fda);
  write("d_qc", qc);
  const Eigen::MatrixXd fda_n = analysis::robust_normalise(fda);
  const Eigen::MatrixXd qc_n = analysis::robust_normalise(qc);
  write("d_fda_normalised", fda_n);
  write("d_qc_normalised", qc_n);
  for (size_t m = 0; m < pipeline.metrics.size(); ++m) {
    try {
      const Eigen::MatrixXd dir = directed_metric_matrix(records, n, m);
      write(pipeline.metrics[m].first + "_directed", dir);
      write(pipeline.metrics[m].first, analysis::symmetrise(dir));
    } catch (const SolverError& e) {
      folder.log("metric " + pipeline.metrics[m].first + ": no matrix written (" + e.what() + ")");
    }
  }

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
      analysis::beta_sweep(fda_n, qc_n, *pipeline.clusterer, labels, sweep_options);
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
  // PERMANOVA needs at least 2 groups and more specimens than groups (some group with 2 or
  // more members); without them the rest of the analysis still stands.
  const bool several_groups = label_names.size() > 1;
  const bool replicated = label_names.size() < labels.size();
  if (several_groups && !replicated)
    folder.log("permanova: skipped, every specimen has its own label (" +
               std::to_string(labels.size()) + " groups of 1)");
  if (several_groups && replicated) {
    add_perm("d_combined_best_beta", sweep.best_beta, sweep.best_dissimilarity);
    add_perm("d_fda_normalised", 1.0, fda_n);
    add_perm("d_qc_normalised", 0.0, qc_n);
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
  // A clusterer that cannot handle this many specimens (spectral k > n) must fail now, not
  // after every map is computed: it is tried on a small valid dissimilarity of the same size
  // (d_ij = |i - j|).
  if (specimens.size() >= 2) {  // fewer: run_pairwise names the problem
    const auto n = static_cast<Eigen::Index>(specimens.size());
    Eigen::MatrixXd line(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) line(i, j) = std::abs(static_cast<double>(i - j));
    try {
      (void)pipeline.clusterer->cluster(line);
    } catch (const InputError& e) {
      throw ConfigError(loaded.file + ": clusterer " + loaded.config.clusterer.type +
                        " cannot cluster the " + std::to_string(n) + " specimens: " + e.what());
    }
  }
  PairwiseOptions options;
  options.n_samples = loaded.config.dataset.n_samples;
  options.use_landmarks = loaded.config.dataset.use_landmarks;
  options.threads = request.threads;
  options.shard = request.shard;
  options.resume = request.resume;
  options.journal = folder.file("pairs.journal.jsonl");
  const RunFingerprint fingerprint = make_run_fingerprint(pipeline.resolved, specimens);
  options.fingerprint = &fingerprint;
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

void check_resumable(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                     const std::filesystem::path& dir) {
  const std::string manifest = resolve_path(loaded, loaded.config.dataset.manifest);
  if (manifest.empty()) throw ConfigError(loaded.file + ": dataset.manifest is not set");
  const auto specimens = io::load_dataset(manifest, loaded.config.dataset.loading);
  check_journal(dir / "pairs.journal.jsonl", make_run_fingerprint(pipeline.resolved, specimens));
}

void merge_shards(const std::vector<std::filesystem::path>& shard_folders,
                  const LoadedConfig& loaded, const ResolvedPipeline& pipeline, RunFolder& folder) {
  const std::vector<Specimen> specimens = load_specimens(loaded, folder);
  const int n = static_cast<int>(specimens.size());
  std::map<std::pair<int, int>, PairRecord> by_pair;
  // Every shard must have computed its pairs with this config and this dataset.
  const RunFingerprint fingerprint = make_run_fingerprint(pipeline.resolved, specimens);
  for (const auto& dir : shard_folders) {
    const auto journal = dir / "pairs.journal.jsonl";
    if (!std::filesystem::exists(journal))
      throw InputError(journal.string() + ": no journal in this shard folder");
    check_journal(journal, fingerprint,
                  "merge shards computed with the config and dataset given to fdaqc merge; "
                  "recompute this shard otherwise");
    for (const auto& r : read_journal(journal)) {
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
