// Template-based FDA-QC benchmark (docs/template.md): the whole `template` task — load, Karcher
// mean, template mesh, one map per specimen, morphospace, statistics and the group-mean morph
// (figures off) — on 50, 100 and 200 Kew leaves (data/kew_leaves/manifest_200.csv: 5 leaves of
// every other species, 5 and 10 leaves of each of the 20 species), to show that the time is linear
// in the number of specimens, and on the 28 bee wings with their landmarks. Wall time and process
// CPU time (all threads), since the machine may be shared. Usage:
//   fdaqc_bench template [--threads T] [--sizes 50,100,200] [--datasets kew,bee] [--keep]
//                        [--set key=value]...
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"
#include "fdaqc/template/template_run.h"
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

// The first `per_label` rows of every `label_step`-th label (label = last column), with
// absolute outline paths (column 2).
fs::path subset_manifest(const fs::path& manifest, int per_label, int label_step,
                         const fs::path& out_dir) {
  std::ifstream in(manifest);
  if (!in) throw std::runtime_error("cannot read " + manifest.string());
  std::string header, line;
  std::getline(in, header);
  std::ostringstream out;
  out << header << "\n";
  std::map<std::string, int> taken, label_index;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (f.size() < 3) continue;
    const std::string label = f[2];
    const int index =
        label_index.emplace(label, static_cast<int>(label_index.size())).first->second;
    if (index % label_step != 0 || taken[label]++ >= per_label) continue;
    f[1] = (manifest.parent_path() / f[1]).string();
    for (size_t k = 0; k < f.size(); ++k) out << (k ? "," : "") << f[k];
    out << "\n";
  }
  fs::create_directories(out_dir);
  const fs::path path = out_dir / "manifest.csv";
  std::ofstream(path) << out.str();
  return path;
}

void run_row(const std::string& name, const LoadedConfig& loaded, int threads,
             const fs::path& dir) {
  const double w0 = wall_s(), c0 = cpu_s();
  const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
  RunFolder folder(dir);
  folder.write_resolved_config(pipeline.resolved);
  const TemplateSummary s = run_template(loaded, pipeline, threads, false, folder);
  const double wall = wall_s() - w0, cpu = cpu_s() - c0;
  std::printf(
      "| %s | %d | %d | %.1f | %.1f | %.1f | %.1f | %.0f | %.0f | %d | %s | %.4f | %.4f | %d | "
      "%.0f %% | %s |\n",
      name.c_str(), s.specimens, threads, wall, cpu, s.karcher_seconds, s.maps_seconds,
      1e3 * wall / s.specimens, 1e3 * cpu / s.specimens, s.iterations, s.karcher_status.c_str(),
      s.mean_d_fda, s.mean_d_qc, s.non_bijective_maps, 100 * s.joint_pc1_ratio, loadavg().c_str());
  std::fflush(stdout);
}

}  // namespace

int bench_template(int argc, char** argv) {
  int threads = 2;
  std::vector<int> sizes = {50, 100, 200};
  std::string datasets = "kew,bee";
  bool keep = false;
  std::vector<std::string> overrides = {"template.figures=false"};
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    const bool has_value = i + 1 < argc;
    if (key == "--threads" && has_value) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else if (key == "--sizes" && has_value) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      std::string x;
      while (std::getline(ss, x, ',')) sizes.push_back(std::stoi(x));
    } else if (key == "--datasets" && has_value) {
      datasets = argv[++i];
    } else if (key == "--set" && has_value) {
      overrides.push_back(argv[++i]);
    } else if (key == "--keep") {
      keep = true;
    } else {
      std::fprintf(stderr, "fdaqc_bench template: unknown or incomplete option '%s'\n",
                   key.c_str());
      return 1;
    }
  }
  const fs::path source = FDAQC_SOURCE_DIR;
  char tmpl[] = "/tmp/fdaqc-bench-template-XXXXXX";
  if (!mkdtemp(tmpl)) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path work = tmpl;
  std::printf(
      "| dataset | specimens | threads | wall s | CPU s (all threads) | Karcher mean s (wall) | "
      "maps s (wall) | wall ms per specimen | CPU ms per specimen | Karcher updates | Karcher end "
      "| "
      "mean d_FDA | mean d_QC | non-bijective maps | joint PC1 | load average at end |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---|\n");
  try {
    if (datasets.find("kew") != std::string::npos) {
      const fs::path config = source / "configs/examples/kew_leaves_template.yaml";
      for (int size : sizes) {
        // 20 species × 10 leaves: 50 = 10 species × 5, 100 = 20 × 5, 200 = 20 × 10.
        const int per_label = size <= 100 ? 5 : 10;
        const int label_step = size <= 50 ? 2 : 1;
        const fs::path dir = work / ("kew_" + std::to_string(size));
        const fs::path manifest = subset_manifest(source / "data/kew_leaves/manifest_200.csv",
                                                  per_label, label_step, dir / "input");
        std::vector<std::string> o = overrides;
        o.push_back("dataset.manifest=" + manifest.string());
        o.push_back("template.groups=[]");
        run_row("Kew leaves", load_run_config(config.string(), o), threads, dir / "run");
      }
    }
    if (datasets.find("bee") != std::string::npos) {
      const fs::path config = source / "configs/examples/bee_wings_template.yaml";
      run_row("bee wings (19 landmarks)", load_run_config(config.string(), overrides), threads,
              work / "bee");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fdaqc_bench template: %s\n", e.what());
    return 1;
  }
  if (!keep)
    fs::remove_all(work);
  else
    std::fprintf(stderr, "run folders kept in %s\n", work.c_str());
  return 0;
}
