// Registration benchmarks (docs/method.md §9): one DP at N × M, and every registrar on ≥ 100 MPEG-7
// pairs (half within-class) from data/fdasrsf_mpeg7_curves, scored against full_dp.
// Usage: fdaqc_bench registration [--pairs P] [--sizes 200,400] [--skip-dp] [--skip-pairs]
//        [--only NAME[,NAME...] [--params '{key: value}']] [--ref-params '{key: value}']
//        [--repeat R] [--start-point] [--search-ablation [--shapes K]]
//        (--params applies when --only names one registrar; --start-point adds the before/after
//        tables of the continuous start point, --only selects its registrars too;
//        --search-ablation times shift_sparse_dp with each stage of its seed search switched
//        off or narrowed alone, on the K(K-1)/2 pairs of K Kew leaves, against its defaults)
// full_dp (with --ref-params if given) always runs first: it is the reference. --repeat R
// times each pair R times and keeps the minimum (less disturbed on a shared machine).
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

#include <Eigen/Geometry>

#include "fdaqc/curve/dp.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/io/dataset.h"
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

// Minimum over batches of the mean time per call: on a shared machine the minimum is the least
// disturbed estimate (each batch is ~20–50 ms of work).
template <class F>
double min_ms_per_call(int reps, int batches, F&& f) {
  double best = 1e300;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) f();
    best = std::min(best, ms_since(t0) / reps);
  }
  return best;
}

void bench_dp() {
  std::printf("\n### One DP (full grid, float row kernel), ms per DP (min of 5 batches)\n\n");
  std::vector<fdaqc::DpIsa> isas;
  for (auto isa : {fdaqc::DpIsa::kAvx512, fdaqc::DpIsa::kAvx2, fdaqc::DpIsa::kGeneric})
    if (fdaqc::DpKernel::isa_available(isa)) isas.push_back(isa);
  std::printf("| kernel | N | M=4 | M=7 | M=10 | strip w=10, M=7 |\n|---|---|---|---|---|---|\n");
  std::mt19937 rng(1);
  std::normal_distribution<float> d(0.0f, 1.0f);
  for (auto isa : isas) {
    for (int n : {100, 200, 400}) {
      std::vector<float> g(static_cast<std::size_t>(n) * n);
      for (auto& x : g) x = d(rng);
      std::printf("| %s | %d |", fdaqc::DpKernel::isa_name(isa), n);
      for (int m : {4, 7, 10}) {
        const fdaqc::DpKernel kernel(m, isa);
        fdaqc::DpWorkspace ws;
        fdaqc::DpPath path;
        kernel.solve(g.data(), n, n, nullptr, ws, path);  // warm-up
        const int reps = std::max(3, 400000 / (n * n * m));
        std::printf(" %.3f |",
                    min_ms_per_call(reps, 5, [&] { kernel.solve_prepared(n, nullptr, ws, path); }));
      }
      // Strip DP around the diagonal, the hill-climbing workload (Gram already in place).
      const fdaqc::DpKernel kernel(7, isa);
      fdaqc::DpWorkspace ws;
      fdaqc::DpPath path;
      kernel.solve(g.data(), n, n, nullptr, ws, path);
      const auto band = fdaqc::band_around(Eigen::VectorXd::LinSpaced(n + 1, 0.0, 1.0), 0, 10);
      std::printf(" %.3f |\n", min_ms_per_call(std::max(3, 2000000 / (n * 7 * 30)), 5,
                                               [&] { kernel.solve_prepared(n, &band, ws, path); }));
    }
  }
}

void bench_pairs(int n_pairs, const std::vector<int>& sizes, const std::string& only,
                 const std::string& params, const std::string& ref_params, int repeat) {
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
  // full_dp first: with the same options as the reference its row is the reference itself.
  std::stable_partition(names.begin(), names.end(),
                        [](const std::string& s) { return s == "full_dp"; });
  std::printf("\n### Registrars on %zu MPEG-7 pairs (%d within-class), one thread\n\n",
              pairs.size(), static_cast<int>((pairs.size() + 1) / 2));
  std::printf("Reference: full_dp %s; times: min of %d run(s) per pair.\n\n",
              ref_params.empty() ? "(defaults)" : ref_params.c_str(), repeat);
  std::printf(
      "| N | registrar | ms/pair (mean) | ms/pair (max) | mean d | mean |d - d_ref| | "
      "max |d - d_ref| | mean (d - d_ref) | pairs with d < d_ref |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  auto run = [&](const fdaqc::CurveRegistrar& r, const std::vector<fdaqc::SrvfCurve>& prepared,
                 std::vector<double>& dist, std::vector<double>& ms) {
    dist.clear();
    ms.clear();
    for (auto [a, b] : pairs) {
      double best_ms = 1e300;
      for (int k = 0; k < repeat; ++k) {
        const auto t0 = Clock::now();
        const auto res = r.register_pair(prepared[a], prepared[b]);
        best_ms = std::min(best_ms, ms_since(t0));
        if (k == 0) dist.push_back(res.distance);
      }
      ms.push_back(best_ms);
    }
  };
  for (int n : sizes) {
    std::vector<fdaqc::SrvfCurve> prepared;
    for (const auto& s : shapes) prepared.push_back(fdaqc::prepare_srvf_curve(s.curve, n));
    std::vector<double> ref, ref_ms;
    {
      auto r = ref_params.empty() ? reg.create("full_dp")
                                  : reg.create("full_dp", YAML::Load(ref_params));
      run(*r, prepared, ref, ref_ms);
      if (!ref_params.empty()) {
        double mean_ms = 0, max_ms = 0, mean_d = 0;
        for (std::size_t p = 0; p < pairs.size(); ++p) {
          mean_ms += ref_ms[p];
          max_ms = std::max(max_ms, ref_ms[p]);
          mean_d += ref[p];
        }
        const double np = static_cast<double>(pairs.size());
        std::printf("| %d | full_dp (reference) | %.2f | %.2f | %.5f | 0 | 0 | 0 | – |\n", n,
                    mean_ms / np, max_ms, mean_d / np);
      }
    }
    for (const auto& name : names) {
      if (!only.empty() && ("," + only + ",").find("," + name + ",") == std::string::npos) continue;
      std::vector<double> dist, ms;
      const bool same_as_ref = name == "full_dp" && params.empty() && ref_params.empty();
      if (same_as_ref) {
        dist = ref;
        ms = ref_ms;
      } else {
        auto r = (name == only && !params.empty()) ? reg.create(name, YAML::Load(params))
                                                   : reg.create(name);
        run(*r, prepared, dist, ms);
      }
      double mean_ms = 0, max_ms = 0, mean_d = 0, mean_err = 0, max_err = 0, mean_signed = 0;
      int better = 0;
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        mean_ms += ms[p];
        max_ms = std::max(max_ms, ms[p]);
        mean_d += dist[p];
        const double e = dist[p] - ref[p];
        mean_err += std::abs(e);
        mean_signed += e;
        max_err = std::max(max_err, std::abs(e));
        if (e < -1e-12) ++better;
      }
      const double np = static_cast<double>(pairs.size());
      std::printf("| %d | %s | %.2f | %.2f | %.5f | %.2e | %.2e | %+.2e | %d/%zu |\n", n,
                  name.c_str(), mean_ms / np, max_ms, mean_d / np, mean_err / np, max_err,
                  mean_signed / np, better, pairs.size());
      std::fflush(stdout);
    }
  }
}

// Dense similar copies (the conformance suite's shapes): radius at polar angle a, stretched.
fdaqc::Vec2 dense_point(int shape, double phi) {
  const double a = 2.0 * M_PI * phi;
  if (shape == 0) {  // smooth blob
    const double r =
        1.0 + 0.22 * std::cos(2 * a + 0.3) + 0.1 * std::sin(3 * a) + 0.05 * std::cos(5 * a + 1.1);
    return fdaqc::Vec2(1.2 * r * std::cos(a), r * std::sin(a));
  }
  if (shape == 1) {  // lobed leaf with a pointed apex
    const double r = 1.0 + 0.5 * std::exp(-8.0 * (1.0 - std::cos(a))) + 0.08 * std::cos(7 * a) +
                     0.15 * std::cos(a);
    return fdaqc::Vec2(1.6 * r * std::cos(a), 0.8 * r * std::sin(a));
  }
  if (shape == 2) {  // elongated wing
    const double r =
        1.0 + 0.12 * std::cos(a + 0.5) + 0.06 * std::sin(2 * a) + 0.03 * std::cos(4 * a + 0.2);
    return fdaqc::Vec2(3.0 * r * std::cos(a), 0.7 * r * std::sin(a) + 0.15 * std::cos(2 * a));
  }
  // near-symmetric five lobes (tip radii 0.4 % apart)
  const double r = 1.0 + 0.35 * std::cos(5 * a) + 0.003 * std::cos(a) * (1.0 + std::cos(5 * a));
  return fdaqc::Vec2(r * std::cos(a), r * std::sin(a));
}

fdaqc::ClosedCurve dense_curve(int shape, int m, double alpha, double scale, double start,
                               double warp) {
  fdaqc::ClosedCurve c;
  c.points.resize(m, 2);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(alpha).toRotationMatrix();
  for (int k = 0; k < m; ++k) {
    const double u = static_cast<double>(k) / m;
    const fdaqc::Vec2 p = dense_point(shape, start + u + warp * std::sin(2.0 * M_PI * u));
    c.points.row(k) = (scale * R * p + fdaqc::Vec2(3.0, -1.0)).transpose();
  }
  return c;
}

// Before/after of the continuous start point (docs/registration.md): every registrar with
// offset_candidates: 0 (integer start points) and with its defaults.
void bench_start_point(const std::vector<int>& sizes, int n_pairs, const std::string& only) {
  auto selected = [&](const std::string& name) {
    return only.empty() || ("," + only + ",").find("," + name + ",") != std::string::npos;
  };
  const auto& reg = fdaqc::builtin_registries().registrars;
  const char* shape_names[] = {"blob", "lobed leaf", "wing", "five lobes"};
  std::printf(
      "\n### Continuous start point: dense similar copies (2,500 vs 3,000 input points, "
      "target non-uniform, other start, rotated, scaled), 6 starts per shape\n\n");
  std::printf(
      "| N | registrar | start point | ms/pair (mean) | mean d | max d | mean corr. error "
      "(samples) | max corr. error (samples) | rotation off by > 0.1 rad |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    std::vector<std::pair<fdaqc::SrvfCurve, fdaqc::SrvfCurve>> pairs;
    const double alpha = 2.2;
    for (int shape = 0; shape < 4; ++shape)
      for (int k = 0; k < 6; ++k) {
        const double start = shape == 3 ? 0.2 * (k % 5) + 0.0013 * (k + 1) : 0.1 + 0.1371 * k;
        pairs.push_back(
            {fdaqc::prepare_srvf_curve(dense_curve(shape, 2500, 0, 1, 0, 0), n),
             fdaqc::prepare_srvf_curve(dense_curve(shape, 3000, alpha, 3.5, start, 0.05), n)});
      }
    for (const auto& name : reg.names()) {
      if (!selected(name)) continue;
      for (int variant = 0; variant < 2; ++variant) {
        auto r = variant == 0 ? reg.create(name, YAML::Load("{offset_candidates: 0}"))
                              : reg.create(name);
        double ms = 0, mean_d = 0, max_d = 0, mean_e = 0, max_e = 0;
        int wrong_rotation = 0;
        for (const auto& [a, b] : pairs) {
          const auto t0 = Clock::now();
          const auto res = r->register_pair(a, b);
          ms += ms_since(t0);
          mean_d += res.distance;
          max_d = std::max(max_d, res.distance);
          if (std::abs(std::remainder(res.rotation + alpha, 2 * M_PI)) > 0.1) ++wrong_rotation;
          // Correspondence error: source sample i ↦ the target outline at u_i, mapped back.
          const Eigen::VectorXd u = res.correspondence_at_samples();
          const Eigen::Matrix2d Rinv = Eigen::Rotation2Dd(-alpha).toRotationMatrix();
          double e = 0.0;
          for (int i = 0; i < n; ++i) {
            const fdaqc::Vec2 y = fdaqc::point_at_arc_parameter(b.outline, u[i]);
            // Both inputs carry the offset (3, -1); the target also the rotation and scale.
            const fdaqc::Vec2 back =
                Rinv * (y - fdaqc::Vec2(3.0, -1.0)) / 3.5 + fdaqc::Vec2(3.0, -1.0);
            e += (back - a.original.points.row(i).transpose()).norm() / (a.length / n);
          }
          e /= n;
          mean_e += e;
          max_e = std::max(max_e, e);
        }
        const double np = static_cast<double>(pairs.size());
        std::printf("| %d | %s | %s | %.2f | %.2e | %.2e | %.3f | %.3f | %d/%zu |\n", n,
                    name.c_str(), variant == 0 ? "integer" : "continuous", ms / np, mean_d / np,
                    max_d, mean_e / np, max_e, wrong_rotation, pairs.size());
        std::fflush(stdout);
      }
    }
  }
  (void)shape_names;

  // MPEG-7: the continuous start point is a refinement, so the new distance must not exceed
  // the old on any pair.
  const auto shapes =
      load_mpeg7(std::string(FDAQC_SOURCE_DIR) + "/data/fdasrsf_mpeg7_curves/mpeg7_subset.csv");
  std::map<std::pair<int, int>, int> index;
  std::vector<int> classes;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    index[{shapes[i].cls, shapes[i].idx}] = static_cast<int>(i);
    if (classes.empty() || classes.back() != shapes[i].cls) classes.push_back(shapes[i].cls);
  }
  std::vector<std::pair<int, int>> pairs;
  const int nc = static_cast<int>(classes.size());
  for (int i = 0; i < 6 && static_cast<int>(pairs.size()) < n_pairs; ++i)
    for (int c = 0; c < nc && static_cast<int>(pairs.size()) < n_pairs; ++c) {
      pairs.push_back({index[{classes[c], i}], index[{classes[c], (i + 1) % 6}]});
      if (static_cast<int>(pairs.size()) < n_pairs)
        pairs.push_back({index[{classes[c], i}], index[{classes[(c + 1 + i) % nc], i}]});
    }
  if (pairs.empty()) return;
  std::printf("\n### Continuous start point on %zu MPEG-7 pairs, one thread\n\n", pairs.size());
  std::printf(
      "| N | registrar | ms/pair integer | ms/pair continuous | mean d integer | mean d "
      "continuous | pairs new <= old | max (new - old) | mean (new - old) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    std::vector<fdaqc::SrvfCurve> prepared;
    for (const auto& s : shapes) prepared.push_back(fdaqc::prepare_srvf_curve(s.curve, n));
    for (const auto& name : reg.names()) {
      if (!selected(name)) continue;
      double ms[2] = {0, 0}, mean_d[2] = {0, 0};
      std::vector<double> d[2];
      for (int variant = 0; variant < 2; ++variant) {
        auto r = variant == 0 ? reg.create(name, YAML::Load("{offset_candidates: 0}"))
                              : reg.create(name);
        for (auto [a, b] : pairs) {
          const auto t0 = Clock::now();
          const auto res = r->register_pair(prepared[a], prepared[b]);
          ms[variant] += ms_since(t0);
          d[variant].push_back(res.distance);
          mean_d[variant] += res.distance;
        }
      }
      int not_worse = 0;
      double max_diff = -1e300, mean_diff = 0;
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        const double diff = d[1][p] - d[0][p];
        if (diff <= 1e-12) ++not_worse;
        max_diff = std::max(max_diff, diff);
        mean_diff += diff;
      }
      const double np = static_cast<double>(pairs.size());
      std::printf("| %d | %s | %.2f | %.2f | %.5f | %.5f | %d/%zu | %+.2e | %+.2e |\n", n,
                  name.c_str(), ms[0] / np, ms[1] / np, mean_d[0] / np, mean_d[1] / np, not_worse,
                  pairs.size(), max_diff, mean_diff / np);
      std::fflush(stdout);
    }
  }
}

// shift_sparse_dp with one stage of its search (docs/registration.md) switched off or narrowed
// at a time, on every pair of `shapes` Kew leaves (every (48/shapes)-th of the manifest, loaded
// as configs/examples/kew_leaves_analysis.yaml does), N = 200: what each stage costs and what
// dropping it loses. The defaults run first and last, so the table shows the timing noise too.
void bench_search_ablation(int shapes) {
  fdaqc::io::DatasetOptions loading;
  loading.image.open_radius = 3;
  const auto specimens = fdaqc::io::load_dataset(
      std::string(FDAQC_SOURCE_DIR) + "/data/kew_leaves/manifest.csv", loading);
  const int step = std::max<int>(1, static_cast<int>(specimens.size()) / std::max(2, shapes));
  std::vector<fdaqc::SrvfCurve> curves;
  for (std::size_t k = 0; k < specimens.size() && static_cast<int>(curves.size()) < shapes;
       k += static_cast<std::size_t>(step))
    curves.push_back(fdaqc::prepare_srvf_curve(specimens[k].outline, 200));
  const auto& reg = fdaqc::builtin_registries().registrars;
  const std::vector<std::string> variants = {"",
                                             "{coarse_candidates: 0}",
                                             "{climb_candidates: 1}",
                                             "{climb_reach: 1}",
                                             "{offset_screen: 4}",
                                             "{offset_candidates: 0}",
                                             "{final_rounds: 0}",
                                             "{polish_offsets: []}",
                                             "{coarse_factor: 8}",
                                             "{rounds: 1}",
                                             ""};
  std::printf(
      "\n### shift_sparse_dp search stages on %zu Kew leaves (%zu pairs), N = 200, one thread\n\n",
      curves.size(), curves.size() * (curves.size() - 1) / 2);
  std::printf(
      "| registrar.params | ms/pair | mean Δd (rad) | max Δd (rad) | pairs worse |\n"
      "|---|---:|---:|---:|---:|\n");
  std::vector<double> reference;
  for (const std::string& v : variants) {
    auto r =
        v.empty() ? reg.create("shift_sparse_dp") : reg.create("shift_sparse_dp", YAML::Load(v));
    std::vector<double> d;
    double ms = 0.0;
    for (std::size_t a = 0; a < curves.size(); ++a)
      for (std::size_t b = a + 1; b < curves.size(); ++b) {
        const double t0 = Clock::now();
        d.push_back(r->register_pair(curves[a], curves[b]).distance);
        ms += ms_since(t0);
      }
    if (reference.empty()) reference = d;
    double mean = 0.0, worst = 0.0;
    int worse = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      const double delta = d[k] - reference[k];
      mean += delta;
      worst = std::max(worst, delta);
      if (delta > 1e-9) ++worse;
    }
    const double np = static_cast<double>(d.size());
    std::printf("| %s | %.1f | %+.1e | %+.1e | %d |\n", v.empty() ? "(defaults)" : v.c_str(),
                ms / np, mean / np, worst, worse);
    std::fflush(stdout);
  }
}

}  // namespace

int bench_registration(int argc, char** argv) {
  int n_pairs = 120;
  std::vector<int> sizes{200, 400};
  bool dp = true, pairs = true, start_point = false, search_ablation = false;
  int ablation_shapes = 16;
  std::string only, params, ref_params;
  int repeat = 1;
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
    else if (a == "--ref-params" && i + 1 < argc)
      ref_params = argv[++i];  // YAML map of full_dp options for the reference
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::stoi(argv[++i]));
    else if (a == "--skip-pairs")
      pairs = false;
    else if (a == "--start-point")
      start_point = true;
    else if (a == "--search-ablation")
      search_ablation = true;
    else if (a == "--shapes" && i + 1 < argc)
      ablation_shapes = std::max(2, std::stoi(argv[++i]));
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 1;
    }
  }
  std::printf("## Registration\n");
  if (dp) bench_dp();
  if (pairs) bench_pairs(n_pairs, sizes, only, params, ref_params, repeat);
  if (start_point) bench_start_point(sizes, n_pairs, only);
  if (search_ablation) bench_search_ablation(ablation_shapes);
  return 0;
}
