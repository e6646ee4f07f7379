// Whole FDA-QC map benchmark (docs/method.md §9: "a whole FDA-QC map without overlaps ≤ 15 ms
// including registration and meshing amortised per shape"). On shipped shapes (Kew leaves without
// landmarks, bee wings with their 19 vein landmarks) every ordered pair of K shapes is mapped
// exactly as the pairwise engine does it (one LbsSystems per source, reused for its targets),
// and each stage is timed in thread CPU time:
//   mesh/shape   meshing of one shape (distmesh), and amortised over the n - 1 maps a shape is
//                the source of in a full analysis of the dataset (n = 48 leaves, 28 wings);
//   analyse      CHOLMOD symbolic analysis of a source (once per source), amortised likewise;
//   registration the registrar (shift_sparse_dp by default); with one registration per pair
//                (the analysis default, registration.once_per_pair) i → j for i < j and the
//                inversion of it for j → i (curve/registration_inverse.h), so the mean is over
//                both; --once-per-pair 0 registers both directions (the paper);
//   LBS          the μ = 0 solve of the map (numeric factorisation when the factor cached for
//                the source is not the μ = 0 one, then two back-substitutions);
//   correction   everything the corrector does after that solve (μ, truncation, re-solves).
// Rows: the pipeline's corrector and `none` (what the correction costs, and how many maps fold
// before it). Usage:
//   fdaqc_bench map [--shapes K] [--n-samples N] [--datasets kew,bee]
//                   [--corrector NAME] [--corrector-params YAML] [--solver-params YAML]
//                   [--mesher-params YAML] [--once-per-pair 1|0]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/curve/registration_inverse.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/map_pair.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/register_builtin.h"

#ifndef FDAQC_SOURCE_DIR
#define FDAQC_SOURCE_DIR "."
#endif

using namespace fdaqc;

namespace {

// Thread CPU time: the machine is shared, and the benchmark is single-threaded.
double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Wraps a Beltrami solver so that the time of the first solve after reset() (the μ = 0 solve
// of a map) is told apart from the later ones (the corrector's re-solves).
class TimedSystem final : public BeltramiSystem {
 public:
  explicit TimedSystem(std::unique_ptr<BeltramiSystem> inner) : inner_(std::move(inner)) {}
  Status solve(const BeltramiField& mu, const Points2& values, Points2& mapped) override {
    const double t0 = cpu_ms();
    const Status s = inner_->solve(mu, values, mapped);
    (first_ ? first_ms : later_ms) += cpu_ms() - t0;
    first_ = false;
    ++solves;
    return s;
  }
  void reset() {
    first_ = true;
    first_ms = later_ms = 0.0;
    solves = 0;
  }
  double first_ms = 0.0, later_ms = 0.0;
  int solves = 0;

 private:
  std::unique_ptr<BeltramiSystem> inner_;
  bool first_ = true;
};

class TimedSolver final : public BeltramiSolver {
 public:
  explicit TimedSolver(const BeltramiSolver& inner) : inner_(inner) {}
  std::unique_ptr<BeltramiSystem> prepare(const TriMesh& mesh,
                                          const std::vector<int>& constrained) const override {
    const double t0 = cpu_ms();
    auto system = std::make_unique<TimedSystem>(inner_.prepare(mesh, constrained));
    prepare_ms += cpu_ms() - t0;
    systems.push_back(system.get());
    return system;
  }
  mutable double prepare_ms = 0.0;
  mutable std::vector<TimedSystem*> systems;  ///< every system prepared (owned by LbsSystems)

 private:
  const BeltramiSolver& inner_;
};

struct Dataset {
  std::string name;
  std::string manifest;
  io::DatasetOptions loading;
  int full_size;  ///< specimens of the full analysis (meshing is amortised over full_size - 1)
};

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

YAML::Node parse_params(const std::string& text) {
  return text.empty() ? YAML::Node() : YAML::Load(text);
}

}  // namespace

int bench_map(int argc, char** argv) {
  int shapes_wanted = 8, n_samples = 200;
  std::string datasets = "kew,bee", corrector_name = "truncate_smooth";
  std::string corrector_params, solver_params, mesher_params;
  bool once_per_pair = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--shapes")
      shapes_wanted = std::max(2, std::atoi(value.c_str()));
    else if (key == "--n-samples")
      n_samples = std::max(16, std::atoi(value.c_str()));
    else if (key == "--datasets")
      datasets = value;
    else if (key == "--corrector")
      corrector_name = value;
    else if (key == "--corrector-params")
      corrector_params = value;
    else if (key == "--solver-params")
      solver_params = value;
    else if (key == "--mesher-params")
      mesher_params = value;
    else if (key == "--once-per-pair")
      once_per_pair = value != "0";
    else {
      std::fprintf(stderr, "fdaqc_bench map: unknown option '%s'\n", key.c_str());
      return 1;
    }
  }
  const Registries& reg = builtin_registries();
  const auto mesher = reg.meshers.create("distmesh", parse_params(mesher_params));
  const auto registrar = reg.registrars.create("shift_sparse_dp");
  const auto inner_solver = reg.beltrami_solvers.create("lbs_cholmod", parse_params(solver_params));
  std::vector<std::pair<std::string, std::unique_ptr<OverlapCorrector>>> correctors;
  correctors.emplace_back(corrector_name, reg.overlap_correctors.create(
                                              corrector_name, parse_params(corrector_params)));
  if (corrector_name != "none")
    correctors.emplace_back("none", reg.overlap_correctors.create("none"));

  std::vector<Dataset> all;
  {
    Dataset kew{
        "Kew leaves", std::string(FDAQC_SOURCE_DIR) + "/data/kew_leaves/manifest.csv", {}, 48};
    kew.loading.image.open_radius = 3;  // as configs/examples/kew_leaves_analysis.yaml
    Dataset bee{
        "bee wings", std::string(FDAQC_SOURCE_DIR) + "/data/bee_wings/manifest.csv", {}, 28};
    bee.loading.image.preset = "bee_wing";  // as configs/examples/bee_wings_inspect.yaml
    if (datasets.find("kew") != std::string::npos) all.push_back(kew);
    if (datasets.find("bee") != std::string::npos) all.push_back(bee);
  }

  const char* columns[] = {"dataset",
                           "corrector",
                           "shapes",
                           "maps",
                           "vertices",
                           "faces",
                           "mesh ms/shape",
                           "mesh ms/map (amortised)",
                           "analyse ms/map (amortised)",
                           "registration ms",
                           "LBS mu=0 ms",
                           "correction ms",
                           "whole map ms (mean)",
                           "whole map ms (median)",
                           "no-overlap maps: whole map ms (median)",
                           "iterations (mean)",
                           "maps folded at mu=0",
                           "maps with flips left",
                           "of which only on pinned faces",
                           "flipped faces left",
                           "of which pinned"};
  std::string header = "|", rule = "|";
  for (size_t c = 0; c < std::size(columns); ++c) {
    header += std::string(" ") + columns[c] + " |";
    rule += c < 2 ? "---|" : "---:|";
  }
  std::printf("%s\n%s\n", header.c_str(), rule.c_str());
  for (const Dataset& ds : all) {
    const std::vector<Specimen> specimens = io::load_dataset(ds.manifest, ds.loading);
    // K shapes spread evenly over the manifest (it lists the groups one after the other).
    const int n_all = static_cast<int>(specimens.size());
    const int k_shapes = std::min(shapes_wanted, n_all);
    std::vector<PreparedShape> shapes;
    std::vector<double> mesh_ms, n_vertices, n_faces;
    for (int k = 0; k < k_shapes; ++k) {
      const auto& s = specimens[static_cast<size_t>((k * n_all) / k_shapes)];
      const double t0 = cpu_ms();
      shapes.push_back(prepare_shape(s, n_samples, *mesher, true));
      mesh_ms.push_back(cpu_ms() - t0);
      n_vertices.push_back(shapes.back().mesh.quality.n_vertices);
      n_faces.push_back(shapes.back().mesh.quality.n_faces);
    }
    for (const auto& [cname, corrector] : correctors) {
      TimedSolver solver(*inner_solver);
      std::vector<double> reg_ms, lbs_ms, corr_ms, total_ms, clean_ms, iterations;
      int folded = 0, left = 0, flips_left = 0, fixed_faces_left = 0, left_only_pinned = 0;
      std::map<std::pair<int, int>, RegistrationResult> forward;  // i → j, i < j
      for (int i = 0; i < k_shapes; ++i) {
        const PreparedShape& src = shapes[static_cast<size_t>(i)];
        solver.systems.clear();  // the previous source's systems are gone with its LbsSystems
        LbsSystems systems = make_lbs_systems(src, solver);
        // Vertices pinned by the hard constraints: a flipped face with all three of them
        // pinned cannot be repaired by any μ (docs/method.md §5), whatever the corrector does.
        std::vector<char> pinned(static_cast<size_t>(src.mesh.mesh.n_vertices()), 0);
        for (int v : src.mesh.mesh.boundary_loop) pinned[static_cast<size_t>(v)] = 1;
        for (int v : src.mesh.mesh.landmark_vertices) pinned[static_cast<size_t>(v)] = 1;
        for (int j = 0; j < k_shapes; ++j) {
          if (j == i) continue;
          const PreparedShape& tgt = shapes[static_cast<size_t>(j)];
          for (auto* s : solver.systems) s->reset();
          double t0 = cpu_ms();
          RegistrationResult r;
          if (!once_per_pair) {
            r = registrar->register_pair(src.curve, tgt.curve);
          } else if (i < j) {
            r = registrar->register_pair(src.curve, tgt.curve);
            forward[{i, j}] = r;
          } else {
            r = invert_registration(forward.at({j, i}));  // source j came first
            forward.erase({j, i});
          }
          reg_ms.push_back(cpu_ms() - t0);
          const MapConstraints c = make_constraints(src, tgt, r);
          t0 = cpu_ms();
          const MapResult m = corrector->correct(c, systems);
          const double map_ms = cpu_ms() - t0;
          double first = 0.0;
          for (auto* s : solver.systems) first += s->first_ms;
          // The first solve of a map includes preparing the system on the first target of a
          // source: that part is accounted as "analyse".
          lbs_ms.push_back(first);
          corr_ms.push_back(map_ms - first);
          total_ms.push_back(reg_ms.back() + map_ms);
          if (m.log.size() > 0 && m.log[0].flipped_faces == 0) clean_ms.push_back(total_ms.back());
          iterations.push_back(m.iterations);
          if (!m.log.empty() && m.log[0].flipped_faces > 0) ++folded;
          if (m.flipped_faces > 0) ++left;
          flips_left += m.flipped_faces;
          int pinned_flips = 0;
          for (Eigen::Index t = 0; t < src.mesh.mesh.n_faces(); ++t) {
            const auto& f = src.mesh.mesh.faces;
            if (is_flipped(m.mu[t]) && pinned[f(t, 0)] && pinned[f(t, 1)] && pinned[f(t, 2)])
              ++pinned_flips;
          }
          fixed_faces_left += pinned_flips;
          if (m.flipped_faces > 0 && pinned_flips == m.flipped_faces) ++left_only_pinned;
        }
      }
      // prepare() runs inside the first correct() of a source: take it out of LBS/correction.
      const double prepare_total = solver.prepare_ms;
      const double n_maps = static_cast<double>(total_ms.size());
      const double mesh_amortised = mean(mesh_ms) / (ds.full_size - 1);
      const double analyse_amortised = prepare_total / k_shapes / (ds.full_size - 1);
      // total_ms holds the prepare() time of the first map of each source; remove it from the
      // per-map mean (it is reported amortised instead).
      const double whole_mean = mean(total_ms) - prepare_total / n_maps;
      char clean[32] = "–";
      if (!clean_ms.empty())
        std::snprintf(clean, sizeof clean, "%.2f",
                      median(clean_ms) + mesh_amortised + analyse_amortised);
      std::printf(
          "| %s | %s | %d | %.0f | %.0f | %.0f | %.1f | %.2f | %.3f | %.2f | %.2f | %.2f | %.2f | "
          "%.2f | %s | %.1f | %d | %d | %d | %d | %d |\n",
          ds.name.c_str(), cname.c_str(), k_shapes, n_maps, mean(n_vertices), mean(n_faces),
          mean(mesh_ms), mesh_amortised, analyse_amortised, mean(reg_ms), mean(lbs_ms),
          mean(corr_ms) - prepare_total / n_maps, whole_mean + mesh_amortised + analyse_amortised,
          median(total_ms) + mesh_amortised + analyse_amortised, clean, mean(iterations), folded,
          left, left_only_pinned, flips_left, fixed_faces_left);
      std::fflush(stdout);
    }
  }
  return 0;
}
