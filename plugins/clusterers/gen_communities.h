#pragma once
// Clusterer "gen_communities": Gaussian kernel, adaptive thresholding, then community
// detection by generalized Erdős numbers (Morrison & Mahadevan 2012), as in the paper (§3.3.2).
// The number of communities is automatic.
#include "fdaqc/interfaces/clusterer.h"
#include "plugins/clusterers/kernel_options.h"

namespace fdaqc {

class GenCommunitiesClusterer : public Clusterer {
 public:
  struct Options {
    /// Kernel and thresholding (thresholding on by default, as in the paper).
    GraphOptions graph;
    /// Absolute tolerance on max |Δε| of a Jacobi sweep (docs/method.md §7).
    double tolerance = 0.005;
    /// Jacobi sweep cap per root (docs/method.md §7).
    int max_sweeps = 6000;

    template <class V>
    void visit(V& v) {
      v.field("graph", graph, "similarity graph construction");
      v.field("tolerance", tolerance, "absolute tolerance of the GEN Jacobi iteration",
              config::Range{0.0, 1.0, true, false});
      v.field("max_sweeps", max_sweeps, "Jacobi sweep cap per root", config::Range{1, 1e7});
    }
  };

  explicit GenCommunitiesClusterer(const Options& options);
  Clustering cluster(const Eigen::MatrixXd& dissimilarity) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
