#include "plugins/clusterers/kernel_options.h"

#include "fdaqc/analysis/kernel.h"
#include "fdaqc/analysis/matrices.h"

namespace fdaqc {

Graph build_graph(const Eigen::MatrixXd& d, const GraphOptions& options, const std::string& who) {
  analysis::require_dissimilarity(d, who);
  Graph g;
  g.weights = analysis::gaussian_kernel(d);
  if (options.adaptive_threshold) {
    auto t =
        analysis::adaptive_threshold(g.weights, options.lambda, options.max_threshold_iterations,
                                     options.row_stats_include_diagonal);
    g.weights = std::move(t.graph);
    g.threshold_iterations = t.iterations;
    g.threshold_converged = t.converged;
  }
  g.diagnostics = analysis::graph_diagnostics(g.weights);
  g.diagnostics.threshold_passes = g.threshold_iterations;
  g.diagnostics.threshold_converged = g.threshold_converged;
  return g;
}

std::vector<int> singleton_specimens(const std::vector<int>& labels) {
  std::vector<int> count;
  for (int l : labels) {
    if (l >= int(count.size())) count.resize(l + 1, 0);
    ++count[l];
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (count[labels[i]] == 1) out.push_back(int(i));
  return out;
}

}  // namespace fdaqc
