#include "plugins/register_builtin.h"

// Plugin headers, one per plugin.
// (registrars)
#ifdef FDAQC_HAVE_CERES
#include "plugins/registrars/ceres_continuous.h"
#endif
#include "plugins/registrars/full_dp.h"
#include "plugins/registrars/shift_sparse_dp.h"
// (meshers)
#include "plugins/meshers/cgal_delaunay.h"
#include "plugins/meshers/distmesh.h"
// (beltrami solvers)
#include "plugins/beltrami/lbs_cholmod.h"
#include "plugins/beltrami/lbs_iterative.h"
// (overlap correctors)
#include "plugins/overlap/damped_truncation.h"
#include "plugins/overlap/laplacian_smooth.h"
#include "plugins/overlap/no_correction.h"
#include "plugins/overlap/truncate_only.h"
#include "plugins/overlap/truncate_smooth.h"
// (metrics)
#include "plugins/metrics/area_change.h"
#include "plugins/metrics/basic_metrics.h"
// (clusterers)
#include "plugins/clusterers/gen_communities.h"
#include "plugins/clusterers/spectral.h"

namespace fdaqc {

void register_builtin(Registries& r) {
  // Registrars (docs/method.md §3.5).
#ifdef FDAQC_HAVE_CERES  // optional: plugins/CMakeLists.txt builds it only with Ceres
  r.registrars.add<CeresContinuousRegistrar>(
      "ceres_continuous",
      "DP result refined by L-BFGS on the exact inner product (theta, shift, warp)");
#endif
  r.registrars.add<FullDpRegistrar>("full_dp", "DP at every seed + rotation refit (reference)");
  r.registrars.add<ShiftSparseDpRegistrar>(
      "shift_sparse_dp", "rigid + sparse seeds + seed hill-climbing with strip DPs");
  // Meshers (docs/method.md §4).
  r.meshers.add<DistMesh>("distmesh",
                          "Persson-Strang DistMesh, fixed outline and landmarks (paper)");
  r.meshers.add<CgalDelaunay>("cgal_delaunay",
                              "CGAL Mesh_2 Delaunay refinement + Lloyd, outline kept");
  // Beltrami solvers (docs/method.md §5).
  r.beltrami_solvers.add<LbsCholmod>("lbs_cholmod",
                                     "direct LBS, CHOLMOD LDL^T/LL^T, analysis cached");
  r.beltrami_solvers.add<LbsIterative>("lbs_iterative", "LBS by preconditioned CG, warm-started");
  // Overlap correctors (docs/method.md §5).
  r.overlap_correctors.add<TruncateSmooth>(
      "truncate_smooth", "paper: truncate |mu|>=1, mean-|mu| smoothing, soft fallback");
  r.overlap_correctors.add<TruncateOnly>("truncate_only", "ablation: truncation without smoothing");
  r.overlap_correctors.add<LaplacianSmooth>(
      "laplacian_smooth", "truncate |mu|>=1, Laplacian smoothing of mu (QCLR), soft fallback");
  r.overlap_correctors.add<NoCorrection>("none", "ablation: mu = 0 map, overlaps reported");
  r.overlap_correctors.add<StrategyCorrector<DampedTruncation>>(
      "damped_truncation",
      "example: truncate_smooth's step under-relaxed, (1-w) mu_solved + w I(mu)");
  // Metrics (docs/method.md §7).
  r.metrics.add<DFdaMetric>("d_fda", "elastic SRVF boundary distance of the registration");
  r.metrics.add<DQcMetric>("d_qc", "mean |mu| over the faces of the source mesh");
  r.metrics.add<TeichmullerSupMetric>("teichmuller_sup", "1/2 log K with K from sup |mu|");
  r.metrics.add<TeichmullerMeanMetric>("teichmuller_mean", "1/2 log K with K from mean |mu|");
  r.metrics.add<LandmarkResidualMetric>("landmark_residual",
                                        "max or mean landmark residual of the map");
  r.metrics.add<AreaChangeMetric>("area_change", "|log area ratio| of the map, whole or per face");
  // Clusterers (docs/method.md §7).
  r.clusterers.add<GenCommunitiesClusterer>(
      "gen_communities", "kernel + adaptive thresholding + generalized Erdos number communities");
  r.clusterers.add<SpectralClusterer>("spectral",
                                      "kernel + Ng-Jordan-Weiss spectral clustering, fixed k");
  (void)r;
}

std::vector<std::pair<std::string, std::string>> builtin_plugin_dependency_versions() {
  std::vector<std::pair<std::string, std::string>> out = {
      {"cholmod", LbsCholmod::library_version()}};
#ifdef FDAQC_HAVE_CERES
  out.emplace_back("ceres", CeresContinuousRegistrar::library_version());
#endif
  return out;
}

const Registries& builtin_registries() {
  static const Registries registries = [] {
    Registries r;
    register_builtin(r);
    return r;
  }();
  return registries;
}

}  // namespace fdaqc
