// Registration benchmarks (SPEC §9): one DP at N × M, and every registrar on ≥ 100 MPEG-7
// pairs (half within-class) from data/fdasrsf_mpeg7_curves, scored against full_dp.
// Usage: fdaqc_bench registration [--pairs P] [--sizes 200,400] [--skip-dp] [--skip-pairs]
//        [--only NAME [--params '{key: value}']]   (full_dp always runs: it is the reference)
// Run it on one core (taskset -c 0) for the figures in docs/benchmarks.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fdaqc/curve/dp.h"
#include "fdaqc/curve/srvf.h"
#include "plugins/register_builtin.h"

#ifndef FDAQC_SOURCE_DIR
#define FDAQC_SOURCE_DIR "."
#endif

namespace {

// Thread CPU time, not wall time: the figures stay meaningful on a loaded machine (the
// benchmark is single-threaded, so CPU time = time on one core).
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }
};
double ms_since(double t0) { return Clock::now() - t0; }

struct Shape {
  int cls = 0;
  int idx = 0;
  fdaqc::ClosedCurve curve;
};

std::vector<Shape> load_mpeg7(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::map<std::pair<int, int>, std::vector<std::pair<double, double>>> pts;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[5];
    for (auto& x : f) std::getline(ss, x, ',');
    const double u0 = std::stod(f[3]), u1 = std::stod(f[4]);
    pts[{std::stoi(f[0]), std::stoi(f[1])}].push_back({u1 - 1.0, -(u0 - 1.0)});
  }
  std::vector<Shape> out;
  for (auto& [key, p] : pts) {
    Shape s;
    s.cls = key.first;
    s.idx = key.second;
    s.curve.points.resize(static_cast<Eigen::Index>(p.size()), 2);
    for (std::size_t i = 0; i < p.size(); ++i) s.curve.points.row(i) << p[i].first, p[i].second;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ',')) v.push_back(std::stoi(x));
  return v;
}

void bench_dp() {
  std::printf("\n### One DP (full grid, float row kernel), ms per DP\n\n");
  std::printf("| N | M=4 | M=7 | M=10 |\n|---|---|---|---|\n");
  std::mt19937 rng(1);
  std::normal_distribution<float> d(0.0f, 1.0f);
  for (int n : {100, 200, 400}) {
    std::vector<float> g(static_cast<std::size_t>(n) * n);
    for (auto& x : g) x = d(rng);
    std::printf("| %d |", n);
    for (int m : {4, 7, 10}) {
      const fdaqc::DpKernel kernel(m);
      fdaqc::DpWorkspace ws;
      fdaqc::DpPath path;
      kernel.solve(g.data(), n, n, nullptr, ws, path);  // warm-up
      const int reps = std::max(3, 2000000 / (n * n * m));
      const auto t0 = Clock::now();
      for (int r = 0; r < reps; ++r) kernel.solve(g.data(), n, n, nullptr, ws, path);
      std::printf(" %.3f |", ms_since(t0) / reps);
    }
    std::printf("\n");
  }
}

void bench_pairs(int n_pairs, const std::vector<int>& sizes, const std::string& only,
                 const std::string& params) {
  const auto shapes =
      load_mpeg7(std::string(FDAQC_SOURCE_DIR) + "/data/fdasrsf_mpeg7_curves/mpeg7_subset.csv");
  std::map<std::pair<int, int>, int> index;
  std::vector<int> classes;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    index[{shapes[i].cls, shapes[i].idx}] = static_cast<int>(i);
    if (classes.empty() || classes.back() != shapes[i].cls) classes.push_back(shapes[i].cls);
  }
  // Pairs: within-class (c,i)→(c,i+1) and between-class (c,i)→(c+1+i, i), alternating.
  std::vector<std::pair<int, int>> pairs;
  const int nc = static_cast<int>(classes.size());
  for (int i = 0; i < 6 && static_cast<int>(pairs.size()) < n_pairs; ++i)
    for (int c = 0; c < nc && static_cast<int>(pairs.size()) < n_pairs; ++c) {
      pairs.push_back({index[{classes[c], i}], index[{classes[c], (i + 1) % 6}]});
      if (static_cast<int>(pairs.size()) < n_pairs)
        pairs.push_back({index[{classes[c], i}], index[{classes[(c + 1 + i) % nc], i}]});
    }
  const auto& reg = fdaqc::builtin_registries().registrars;
  std::vector<std::string> names = reg.names();
  // full_dp first: it is the reference.
  std::stable_partition(names.begin(), names.end(),
                        [](const std::string& s) { return s == "full_dp"; });
  std::printf("\n### Registrars on %zu MPEG-7 pairs (%d within-class), one thread\n\n",
              pairs.size(), static_cast<int>((pairs.size() + 1) / 2));
  std::printf(
      "| N | registrar | ms/pair (mean) | ms/pair (max) | mean d | mean |d - d_full| | "
      "max |d - d_full| | mean (d - d_full) | pairs improved vs init |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    std::vector<fdaqc::SrvfCurve> prepared;
    for (const auto& s : shapes) prepared.push_back(fdaqc::prepare_srvf_curve(s.curve, n));
    std::vector<double> ref;
    for (const auto& name : names) {
      if (!only.empty() && name != only && name != "full_dp") continue;
      auto r = (name == only && !params.empty()) ? reg.create(name, YAML::Load(params))
                                                 : reg.create(name);
      std::vector<double> dist, ms;
      for (auto [a, b] : pairs) {
        const auto t0 = Clock::now();
        const auto res = r->register_pair(prepared[a], prepared[b]);
        ms.push_back(ms_since(t0));
        dist.push_back(res.distance);
      }
      if (name == "full_dp") ref = dist;
      double mean_ms = 0, max_ms = 0, mean_d = 0, mean_err = 0, max_err = 0, mean_signed = 0;
      int improved = 0;
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        mean_ms += ms[p];
        max_ms = std::max(max_ms, ms[p]);
        mean_d += dist[p];
        if (!ref.empty()) {
          const double e = dist[p] - ref[p];
          mean_err += std::abs(e);
          mean_signed += e;
          max_err = std::max(max_err, std::abs(e));
          if (e < -1e-12) ++improved;
        }
      }
      const double np = static_cast<double>(pairs.size());
      std::printf("| %d | %s | %.2f | %.2f | %.5f | %.2e | %.2e | %+.2e | %d/%zu (vs full_dp) |\n",
                  n, name.c_str(), mean_ms / np, max_ms, mean_d / np, mean_err / np, max_err,
                  mean_signed / np, improved, pairs.size());
      std::fflush(stdout);
    }
  }
}

}  // namespace

int bench_registration(int argc, char** argv) {
  int n_pairs = 120;
  std::vector<int> sizes{200, 400};
  bool dp = true, pairs = true;
  std::string only, params;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--pairs" && i + 1 < argc)
      n_pairs = std::stoi(argv[++i]);
    else if (a == "--sizes" && i + 1 < argc)
      sizes = parse_list(argv[++i]);
    else if (a == "--skip-dp")
      dp = false;
    else if (a == "--only" && i + 1 < argc)
      only = argv[++i];
    else if (a == "--params" && i + 1 < argc)
      params = argv[++i];  // YAML map for --only
    else if (a == "--skip-pairs")
      pairs = false;
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 1;
    }
  }
  std::printf("## Registration\n");
  if (dp) bench_dp();
  if (pairs) bench_pairs(n_pairs, sizes, only, params);
  return 0;
}
