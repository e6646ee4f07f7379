#pragma once
// Interface of the clusterers (docs/method.md §7). Plugins: gen_communities, spectral
// (plugins/clusterers/).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fdaqc {

/// The similarity graph a graph-based clusterer worked on (docs/analysis.md "Graph
/// diagnostics"); `available` is false for a clusterer without a graph.
struct GraphDiagnostics {
  bool available = false;
  int edges = 0;             ///< undirected edges with a positive weight (self-loops excluded)
  int isolated = 0;          ///< nodes without any edge
  int components = 0;        ///< connected components (isolated nodes count as one each)
  int threshold_passes = 0;  ///< adaptive-thresholding passes (0 = no thresholding)
  bool threshold_converged = true;
};

struct Clustering {
  std::vector<int> labels;  ///< cluster of each specimen, 0-based, numbered by first member
  int n_clusters = 0;
  std::vector<int> singletons;  ///< specimens that ended alone (e.g. isolated nodes)
  std::string log;              ///< human-readable summary of what the method did
  GraphDiagnostics graph;       ///< the graph it clustered, when there is one
};

class Clusterer {
 public:
  virtual ~Clusterer() = default;
  /// Clusters from a symmetric, non-negative dissimilarity matrix with zero diagonal (#n by n;
  /// InputError otherwise). Deterministic (seeded). const, thread-safe.
  virtual Clustering cluster(const Eigen::MatrixXd& dissimilarity) const = 0;
};

}  // namespace fdaqc
