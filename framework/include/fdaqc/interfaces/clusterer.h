#pragma once
// Interface of the clusterers (SPEC §7). Plugins: gen_communities, spectral (plugins/clusterers/).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fdaqc {

struct Clustering {
  std::vector<int> labels;     ///< cluster of each specimen, 0-based, numbered by first member
  int n_clusters = 0;
  std::vector<int> singletons; ///< specimens that ended alone (e.g. isolated nodes)
  std::string log;             ///< human-readable summary of what the method did
};

class Clusterer {
 public:
  virtual ~Clusterer() = default;
  /// Clusters from a symmetric, non-negative dissimilarity matrix with zero diagonal (#n by n;
  /// InputError otherwise). Deterministic (seeded). const, thread-safe.
  virtual Clustering cluster(const Eigen::MatrixXd& dissimilarity) const = 0;
};

}  // namespace fdaqc
