// LBS benchmark (docs/method.md §9): for every registered Beltrami solver, on triangulated disks of
// ~1k, 5k and 20k vertices with 20 interior landmarks: prepare (pattern + symbolic analysis), first
// solve (numeric factorisation + solve), new μ (refill + refactor + solve) and new boundary
// values only (solve with the factorisation reused). Median of repeated runs, milliseconds of
// thread CPU time (the machine is shared; the benchmark is single-threaded). Prints a Markdown
// table. Usage: fdaqc_bench lbs [--repeats N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/mesh/primitives.h"
#include "fdaqc/qc/beltrami.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

// Thread CPU time in ms: robust to other processes on the shared machine.
struct Clock {
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }
};
double ms_since(double t0) { return Clock::now() - t0; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int bench_lbs(int argc, char** argv) {
  int repeats = 15;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--repeats")) repeats = std::max(1, std::atoi(argv[i + 1]));
  const Registries& reg = builtin_registries();
  std::printf(
      "| solver | options | vertices | landmarks | prepare (analyse) ms | first solve "
      "(factor+solve) ms | new mu: refactor+solve ms | new boundary only ms | max diff vs "
      "lbs_cholmod |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  struct Variant {
    std::string solver;
    std::string params;  ///< YAML flow map of plugin options
  };
  const std::vector<Variant> variants = {{"lbs_cholmod", "{mode: simplicial, ordering: amd}"},
                                         {"lbs_cholmod", "{mode: simplicial, ordering: metis}"},
                                         {"lbs_cholmod", "{mode: simplicial, ordering: nesdis}"},
                                         {"lbs_cholmod", "{mode: supernodal, ordering: amd}"},
                                         {"lbs_iterative", "{preconditioner: ichol}"}};
  for (const int rings : {18, 40, 81}) {  // 1027, 4921, 19927 vertices
    const TriMesh mesh = disk_mesh(rings);
    std::vector<int> constrained = mesh.boundary_loop;
    for (int k = 0; k < 20; ++k) {  // 20 landmarks on a spiral inside the disk
      const double r = 0.15 + 0.6 * k / 19.0, a = 2.4 * k;
      const int v = nearest_vertex(mesh, Vec2(r * std::cos(a), r * std::sin(a)));
      if (std::find(constrained.begin(), constrained.end(), v) == constrained.end())
        constrained.push_back(v);
    }
    const int n_landmarks = static_cast<int>(constrained.size() - mesh.boundary_loop.size());
    Points2 values(static_cast<Eigen::Index>(constrained.size()), 2), values2;
    for (size_t k = 0; k < constrained.size(); ++k) {
      const Vec2 p = mesh.vertices.row(constrained[k]);
      values.row(static_cast<Eigen::Index>(k)) << 1.5 * p.x() + 0.1 * p.y() * p.y(),
          p.y() + 0.05 * p.x();
    }
    values2 = values;
    values2.col(0).array() += 0.01;
    BeltramiField mu0 = BeltramiField::Zero(mesh.n_faces()), mu1(mesh.n_faces()),
                  mu2(mesh.n_faces());
    for (Eigen::Index t = 0; t < mesh.n_faces(); ++t) {
      const double x = mesh.vertices(mesh.faces(t, 0), 0);
      mu1[t] = Complex(0.2 * std::sin(3 * x), 0.1);
      mu2[t] = Complex(0.1, 0.2 * std::cos(2 * x));
    }
    Points2 reference;
    for (const Variant& var : variants) {
      const YAML::Node params = YAML::Load(var.params);
      auto solver = reg.beltrami_solvers.create(var.solver, params);
      std::vector<double> prepare, first, new_mu, new_bc;
      Points2 mapped;
      for (int r = 0; r < repeats; ++r) {
        auto t0 = Clock::now();
        auto system = solver->prepare(mesh, constrained);
        prepare.push_back(ms_since(t0));
        t0 = Clock::now();
        system->solve(mu0, values, mapped);
        first.push_back(ms_since(t0));
        // Steady state of a correction loop: the numeric factor of a μ ≠ 0 has been allocated
        // by an earlier iteration (untimed), then μ changes.
        system->solve((r % 2) ? mu2 : mu1, values, mapped);
        t0 = Clock::now();
        system->solve((r % 2) ? mu1 : mu2, values, mapped);
        new_mu.push_back(ms_since(t0));
        t0 = Clock::now();
        system->solve((r % 2) ? mu1 : mu2, values2, mapped);
        new_bc.push_back(ms_since(t0));
      }
      // Accuracy against the first variant (CHOLMOD simplicial) on the same final problem.
      auto system = solver->prepare(mesh, constrained);
      system->solve(mu1, values2, mapped);
      double diff = 0.0;
      if (reference.rows() == 0)
        reference = mapped;
      else
        diff = (mapped - reference).cwiseAbs().maxCoeff();
      std::printf("| %s | %s | %lld | %d | %.2f | %.2f | %.2f | %.3f | %.1e |\n",
                  var.solver.c_str(), var.params.c_str(), static_cast<long long>(mesh.n_vertices()),
                  n_landmarks, median(prepare), median(first), median(new_mu), median(new_bc),
                  diff);
    }
  }
  return 0;
}
