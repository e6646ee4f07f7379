#include "plugins/clusterers/spectral.h"

#include <sstream>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/spectral.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"

namespace fdaqc {

SpectralClusterer::SpectralClusterer(const Options& options) : options_(options) {
  config::validate_options(options_, "spectral");
}

Clustering SpectralClusterer::cluster(const Eigen::MatrixXd& d) const {
  analysis::require_dissimilarity(d, "spectral");
  if (options_.k > d.rows())
    throw InputError("spectral: k = " + std::to_string(options_.k) + " exceeds the " +
                     std::to_string(d.rows()) + " specimens");
  Clustering c;
  if (d.rows() == 1) {
    c.labels = {0};
    c.n_clusters = 1;
    c.singletons = {0};
    c.log = "spectral: one specimen";
    return c;
  }
  const Graph g = build_graph(d, options_.graph, "spectral");
  analysis::SpectralOptions so;
  so.k = options_.k;
  so.seed = std::uint64_t(options_.seed);
  so.restarts = options_.restarts;
  so.max_iterations = options_.max_iterations;
  const auto r = analysis::spectral_clustering(g.weights, so);
  c.labels = r.labels;
  c.n_clusters = r.n_clusters;
  c.singletons = singleton_specimens(c.labels);
  c.graph = g.diagnostics;
  std::ostringstream s;
  s << "spectral: k = " << options_.k << ", " << r.n_clusters << " non-empty clusters, inertia "
    << r.inertia << ", " << c.singletons.size() << " singletons";
  if (options_.graph.adaptive_threshold)
    s << "; thresholding " << g.threshold_iterations << " passes";
  c.log = s.str();
  return c;
}

}  // namespace fdaqc
