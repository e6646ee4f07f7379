#pragma once
// Clusterer "spectral": Gaussian kernel (no thresholding by default), then normalised spectral
// clustering with a fixed k (Ng, Jordan & Weiss 2002) and seeded k-means++ restarts (docs/method.md
// §7).
#include "fdaqc/interfaces/clusterer.h"
#include "plugins/clusterers/kernel_options.h"

namespace fdaqc {

class SpectralClusterer : public Clusterer {
 public:
  struct Options {
    /// Number of clusters k (the paper's robustness comparison uses 3 and 4).
    int k = 4;
    /// Seed of the k-means++ RNG (mt19937_64): same seed, same answer.
    int seed = 1;
    /// k-means++ restarts; the lowest within-cluster sum of squares wins.
    int restarts = 20;
    /// Lloyd iterations per restart.
    int max_iterations = 300;
    /// Kernel and optional thresholding (off by default: NJW wants a dense affinity).
    GraphOptions graph{false};

    template <class V>
    void visit(V& v) {
      v.field("k", k, "number of clusters", config::Range{1, 1e6});
      v.field("seed", seed, "k-means++ RNG seed", config::Range{0, 2147483647});
      v.field("restarts", restarts, "k-means++ restarts", config::Range{1, 100000});
      v.field("max_iterations", max_iterations, "Lloyd iterations per restart",
              config::Range{1, 1e6});
      v.field("graph", graph, "similarity graph construction");
    }
  };

  explicit SpectralClusterer(const Options& options);
  /// InputError also if k exceeds the number of specimens.
  Clustering cluster(const Eigen::MatrixXd& dissimilarity) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
