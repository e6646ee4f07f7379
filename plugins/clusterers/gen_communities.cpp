#include "plugins/clusterers/gen_communities.h"

#include <sstream>

#include "fdaqc/analysis/communities.h"
#include "fdaqc/analysis/matrices.h"
#include "fdaqc/config/yaml_fields.h"

namespace fdaqc {

GenCommunitiesClusterer::GenCommunitiesClusterer(const Options& options) : options_(options) {
  config::validate_options(options_, "gen_communities");
}

Clustering GenCommunitiesClusterer::cluster(const Eigen::MatrixXd& d) const {
  Clustering c;
  if (d.rows() == 1 && d.cols() == 1) {
    analysis::require_dissimilarity(d, "gen_communities");
    c.labels = {0};
    c.n_clusters = 1;
    c.singletons = {0};
    c.log = "gen_communities: one specimen";
    return c;
  }
  const Graph g = build_graph(d, options_.graph, "gen_communities");
  analysis::GenOptions go;
  go.tolerance = options_.tolerance;
  go.max_sweeps = options_.max_sweeps;
  const auto r = analysis::gen_communities(g.weights, go);
  c.labels = r.labels;
  c.n_clusters = r.n_communities;
  c.singletons = singleton_specimens(c.labels);
  c.graph = g.diagnostics;
  std::ostringstream s;
  s << "gen_communities: " << r.n_communities << " communities (" << r.communities_before_repair
    << " before fracture repair, " << r.repair_merges << " merges), " << r.isolated.size()
    << " isolated nodes, " << c.singletons.size() << " singletons";
  if (options_.graph.adaptive_threshold)
    s << "; thresholding " << g.threshold_iterations << " passes"
      << (g.threshold_converged ? "" : " (cap reached, not converged)");
  s << "; max Jacobi sweeps " << r.max_sweeps_used;
  if (r.unconverged_roots) s << " (" << r.unconverged_roots << " roots hit the sweep cap)";
  c.log = s.str();
  return c;
}

}  // namespace fdaqc
