#include "fdaqc/pipeline/analyze.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/cluster_stage.h"
#include "fdaqc/pipeline/fingerprint.h"
#include "fdaqc/pipeline/progress.h"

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
  // (analysis.fuse, checked by resolve_pipeline) must exist, and the clustering stage writes
  // their symmetrised and normalised forms (paper §3.3).
  const FuseOptions& fuse = loaded.config.analysis.fuse;
  auto write = [&](const std::string& name, const Eigen::MatrixXd& m) {
    analysis::write_matrix_csv({ids, m}, folder.file("matrices/" + name + ".csv"));
  };
  std::map<std::string, Eigen::MatrixXd> directed;
  for (const std::string& name : pipeline.metric_names()) {
    const bool fused = name == fuse.boundary || name == fuse.interior;
    std::vector<std::pair<int, int>> filled;
    try {
      directed[name] = directed_matrix(records, n, name, &filled);
    } catch (const SolverError& e) {
      if (fused) throw;
      report_warning(folder, "metric " + name + ": no matrix written (" + e.what() + ")");
      continue;
    }
    if (name == fuse.boundary)
      for (const auto& [i, j] : filled)
        folder.log("pair " + ids[static_cast<size_t>(i)] + " -> " + ids[static_cast<size_t>(j)] +
                   " failed; its entries use the reverse direction");
    write(name + "_directed", directed[name]);
    if (!fused) write(name, analysis::symmetrise(directed[name]));
  }

  // Everything after the matrices (docs/analysis.md): the stage `fdaqc cluster` also runs.
  ClusterStageInput stage;
  stage.ids = ids;
  stage.labels = label_strings;
  stage.boundary = directed.at(fuse.boundary);
  stage.interior = directed.at(fuse.interior);
  stage.boundary_name = fuse.boundary;
  stage.interior_name = fuse.interior;
  for (const auto& r : records)
    if (r.flipped_faces > 0) stage.non_bijective.emplace_back(r.i, r.j);
  const int threads = loaded.config.threads > 0
                          ? loaded.config.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run_cluster_stage(stage, loaded.config.analysis, *pipeline.clusterer,
                    loaded.config.clusterer.type, loaded.config.seed, folder, threads,
                    loaded.config.figures);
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
  options.engine = request.engine;
  options.registration = pair_registration_options(loaded.config.registration);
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
  if (!result.pairs_per_process.empty()) {
    std::string counts;
    for (const long c : result.pairs_per_process)
      counts += (counts.empty() ? "" : ", ") + std::to_string(c);
    folder.log("pairwise: pairs computed per MPI rank: " + counts);
    folder.set_mpi_pairs_per_rank(result.pairs_per_process);
  }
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
