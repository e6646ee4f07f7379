// Whole pairwise analysis benchmark (docs/method.md §9: "the whole 48-shape pairwise analysis
// (2,256 maps, β sweep, clustering) ≤ 30 s on 2 cores, and time ∝ pairs"). Runs what `fdaqc
// analyze` runs — load, shape preparation (resampling, SRVF, meshing), every ordered pair
// (registration, LBS, overlap correction, metrics), then matrices, β sweep, clustering,
// PERMANOVA, MDS and figures — on
//   * 12, 24 and 48 Kew leaves (configs/examples/kew_leaves_analysis.yaml; 2 leaves of every
//     other species, 2 and 4 leaves of each of the 12 species), to show time ∝ pairs;
//   * the 28 bee wings with their 19 IdentiFly vein landmarks as hard constraints (image preset
//     bee_wing as configs/examples/bee_wings_inspect.yaml, the Kew pipeline otherwise).
// Wall time and process CPU time (all threads) per stage; the load average is printed with
// each row because the machine is shared. Run folders go to a temporary directory (kept with
// --keep). Usage:
//   fdaqc_bench analysis [--threads T] [--sizes 12,24,48] [--datasets kew,bee] [--keep]
//                        [--set key=value]...   (config overrides, as `fdaqc analyze --set`)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/analyze.h"
#include "fdaqc/pipeline/pairwise.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"
#include "plugins/register_builtin.h"

#ifndef FDAQC_SOURCE_DIR
#define FDAQC_SOURCE_DIR "."
#endif

using namespace fdaqc;

namespace {

namespace fs = std::filesystem;

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU time of the whole process (every thread).
double cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

std::string loadavg() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f / %.1f / %.1f", a, b, c);
  return buf;
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ',')) v.push_back(std::stoi(x));
  return v;
}

// A copy of a manifest with `per_label` specimens (the first ones, in manifest order) of every
// `label_step`-th label, and absolute outline paths, so it can live in the run's temporary
// folder.
fs::path subset_manifest(const fs::path& manifest, int per_label, int label_step,
                         const fs::path& out_dir) {
  std::ifstream in(manifest);
  if (!in) throw std::runtime_error("cannot read " + manifest.string());
  std::string header, line;
  std::getline(in, header);
  // The label is the column named "label" (the manifest has more columns after it, e.g. the
  // loading preset), the outline the column named "outline".
  std::vector<std::string> columns;
  {
    std::stringstream hs(header);
    std::string c;
    while (std::getline(hs, c, ',')) columns.push_back(c);
  }
  const auto column = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end())
      throw std::runtime_error(manifest.string() + ": no column '" + name + "'");
    return static_cast<size_t>(it - columns.begin());
  };
  const size_t label_column = column("label");
  const size_t outline_column = column("outline");
  std::ostringstream out;
  out << header << "\n";
  std::map<std::string, int> taken;
  std::map<std::string, int> label_index;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (f.size() <= std::max(label_column, outline_column)) continue;
    const std::string label = f[label_column];
    const int index =
        label_index.emplace(label, static_cast<int>(label_index.size())).first->second;
    if (index % label_step != 0 || taken[label]++ >= per_label) continue;
    f[outline_column] = (manifest.parent_path() / f[outline_column]).string();
    for (size_t k = 0; k < f.size(); ++k) out << (k ? "," : "") << f[k];
    out << "\n";
  }
  fs::create_directories(out_dir);
  const fs::path path = out_dir / "manifest.csv";
  std::ofstream(path) << out.str();
  return path;
}

struct Row {
  std::string dataset;
  int shapes = 0;
  long maps = 0;
  double wall = 0, cpu = 0, load = 0, prep = 0, pairs_wall = 0, pairs_cpu = 0, finish = 0;
  int flips_left_maps = 0, cap = 0, fallback = 0, failed = 0;
  long flipped_faces = 0;
  double mean_iterations = 0;
  std::string scores;
  std::string load_average;
};

Row run_one(const std::string& name, const LoadedConfig& loaded, int threads, const fs::path& dir) {
  Row row;
  row.dataset = name;
  const double w0 = wall_s(), c0 = cpu_s();
  const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
  RunFolder folder(dir);
  folder.write_resolved_config(pipeline.resolved);
  const std::vector<Specimen> specimens = io::load_dataset(
      resolve_path(loaded, loaded.config.dataset.manifest), loaded.config.dataset.loading);
  row.load = wall_s() - w0;
  row.shapes = static_cast<int>(specimens.size());

  PairwiseOptions options;
  options.n_samples = loaded.config.dataset.n_samples;
  options.use_landmarks = loaded.config.dataset.use_landmarks;
  options.threads = threads;
  options.journal = folder.file("pairs.journal.jsonl");
  options.registration = pair_registration_options(loaded.config.registration);
  const double w1 = wall_s(), c1 = cpu_s();
  const PairwiseResult result = run_pairwise(specimens, pipeline, options, nullptr, &folder);
  // Shape preparation runs inside run_pairwise, threaded over shapes (its wall time).
  row.prep = result.shape_prep_ms / 1e3;
  row.pairs_wall = wall_s() - w1 - row.prep;
  row.pairs_cpu = cpu_s() - c1;
  row.maps = static_cast<long>(result.records.size());
  row.failed = result.failed;
  double iterations = 0;
  for (const auto& r : result.records) {
    iterations += r.iterations;
    row.flipped_faces += r.flipped_faces;
    if (r.flipped_faces > 0) ++row.flips_left_maps;
    if (r.branch == "cap") ++row.cap;
    if (r.branch == "fallback_soft_landmarks") ++row.fallback;
  }
  row.mean_iterations = row.maps ? iterations / static_cast<double>(row.maps) : 0.0;

  const double w2 = wall_s();
  finish_analysis(specimens, result.records, loaded, pipeline, folder);
  row.finish = wall_s() - w2;
  row.wall = wall_s() - w0;
  row.cpu = cpu_s() - c0;
  row.load_average = loadavg();
  std::ifstream scores(dir / "scores.csv");
  std::string header, values;
  std::getline(scores, header);
  std::getline(scores, values);
  // beta_star,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,clusterer
  std::vector<std::string> f;
  std::stringstream ss(values);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  if (f.size() >= 6) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "β*=%s, %s clusters, ARI %.3f, NMI %.3f", f[0].c_str(),
                  f[1].c_str(), std::stod(f[3]), std::stod(f[4]));
    row.scores = buf;
  }
  return row;
}

}  // namespace

int bench_analysis(int argc, char** argv) {
  int threads = 2;
  std::vector<int> sizes = {12, 24, 48};
  std::string datasets = "kew,bee";
  bool keep = false;
  std::vector<std::string> overrides;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    const bool has_value = i + 1 < argc;
    if (key == "--threads" && has_value)
      threads = std::max(1, std::atoi(argv[++i]));
    else if (key == "--sizes" && has_value)
      sizes = parse_list(argv[++i]);
    else if (key == "--datasets" && has_value)
      datasets = argv[++i];
    else if (key == "--set" && has_value)
      overrides.push_back(argv[++i]);
    else if (key == "--keep")
      keep = true;
    else {
      std::fprintf(stderr, "fdaqc_bench analysis: unknown or incomplete option '%s'\n",
                   key.c_str());
      return 1;
    }
  }
  const fs::path source = FDAQC_SOURCE_DIR;
  char tmpl[] = "/tmp/fdaqc-bench-analysis-XXXXXX";
  if (!mkdtemp(tmpl)) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path work = tmpl;

  std::printf(
      "| dataset | shapes | maps | threads | wall s | CPU s (all threads) | load + resolve s | "
      "shape prep s (wall) | pairs s (wall) | finish s (β sweep, clustering, PERMANOVA, MDS, "
      "figures) | ms per map (pairs wall) | CPU ms per map | maps with flips left | flipped faces "
      "| cap | fallback | failed | iterations (mean) | result | load average at end |\n");
  std::printf(
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
      "---|---|\n");
  auto print = [](const Row& r, int threads) {
    std::printf(
        "| %s | %d | %ld | %d | %.1f | %.1f | %.2f | %.2f | %.1f | %.2f | %.2f | %.2f | %d | %ld "
        "| %d | %d | %d | %.1f | %s | %s |\n",
        r.dataset.c_str(), r.shapes, r.maps, threads, r.wall, r.cpu, r.load, r.prep, r.pairs_wall,
        r.finish, r.maps ? 1e3 * r.pairs_wall / static_cast<double>(r.maps) : 0.0,
        r.maps ? 1e3 * r.pairs_cpu / static_cast<double>(r.maps) : 0.0, r.flips_left_maps,
        r.flipped_faces, r.cap, r.fallback, r.failed, r.mean_iterations, r.scores.c_str(),
        r.load_average.c_str());
    std::fflush(stdout);
  };

  if (datasets.find("kew") != std::string::npos) {
    const fs::path config = source / "configs/examples/kew_leaves_analysis.yaml";
    for (int size : sizes) {
      // 12 species × 4 leaves in the shipped set. At least 2 leaves per species (PERMANOVA needs
      // more specimens than groups): 12 = 6 species × 2, 24 = 12 × 2, 48 = 12 × 4.
      const int per_label = std::max(2, size / 12);
      const int label_step = std::max(1, 12 / std::max(1, size / per_label));
      const fs::path dir = work / ("kew_" + std::to_string(size));
      const fs::path manifest = subset_manifest(source / "data/kew_leaves/manifest.csv", per_label,
                                                label_step, dir / "input");
      std::vector<std::string> o = overrides;
      o.push_back("dataset.manifest=" + manifest.string());
      const LoadedConfig loaded = load_run_config(config.string(), o);
      print(run_one("Kew leaves", loaded, threads, dir / "run"), threads);
    }
  }
  if (datasets.find("bee") != std::string::npos) {
    // The Kew pipeline on the bee wings, their landmarks as hard constraints.
    std::ostringstream yaml;
    yaml << "task: analyze\n"
         << "dataset:\n  manifest: " << (source / "data/bee_wings/manifest.csv").string() << "\n"
         << "  n_samples: 200\n  use_landmarks: true\n  loading:\n    image: {preset: bee_wing}\n"
         << "registrar: {type: shift_sparse_dp}\nmesher: {type: distmesh}\n"
         << "beltrami_solver: {type: lbs_cholmod}\noverlap_corrector: {type: truncate_smooth}\n"
         << "clusterer: {type: gen_communities}\nmetrics:\n  - {type: teichmuller_mean}\n"
         << "analysis:\n  permutations: 999\n";
    const LoadedConfig loaded =
        parse_run_config(yaml.str(), "<bench_analysis bee wings>", source.string(), overrides);
    print(run_one("bee wings (19 landmarks)", loaded, threads, work / "bee_wings"), threads);
  }
  if (keep)
    std::printf("\nrun folders kept in %s\n", work.c_str());
  else
    fs::remove_all(work);
  return 0;
}
