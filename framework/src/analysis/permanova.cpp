#include "fdaqc/analysis/permanova.h"

#include <random>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {
namespace {

// Uniform integer in [0, bound) by rejection: portable (std::uniform_int_distribution is not
// specified bit-for-bit across standard libraries, so it would break reproducibility).
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t limit = ~std::uint64_t(0) - (~std::uint64_t(0) % bound);
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return x % bound;
}

// SS_W = Σ_g (1/n_g) Σ_{i<j ∈ g} d_ij² (Anderson 2001, eq. 2).
double ss_within(const Eigen::MatrixXd& d2, const std::vector<int>& g,
                 const std::vector<double>& group_size) {
  double s = 0.0;
  const Eigen::Index n = d2.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      if (g[i] == g[j]) s += d2(i, j) / group_size[g[i]];
  return s;
}

}  // namespace

PermanovaResult permanova(const Eigen::MatrixXd& d, const std::vector<int>& labels,
                          const PermanovaOptions& options) {
  require_dissimilarity(d, "permanova");
  const Eigen::Index n = d.rows();
  if (static_cast<Eigen::Index>(labels.size()) != n)
    throw InputError("permanova: " + std::to_string(labels.size()) + " labels for " +
                     std::to_string(n) + " specimens");
  if (options.permutations < 0) throw InputError("permanova: permutations must be >= 0");
  std::vector<int> g = canonical_labels(labels);
  int a = 0;
  for (int x : g) a = std::max(a, x + 1);
  if (a < 2) throw InputError("permanova: need at least 2 groups, got " + std::to_string(a));
  if (n <= a)
    throw InputError("permanova: need more specimens (" + std::to_string(n) + ") than groups (" +
                     std::to_string(a) + ")");
  std::vector<double> size(a, 0.0);
  for (int x : g) size[x] += 1.0;
  const Eigen::MatrixXd d2 = d.array().square().matrix();
  PermanovaResult r;
  r.n_groups = a;
  r.permutations = options.permutations;
  r.ss_total = d2.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().sum() / double(n);
  r.ss_within = ss_within(d2, g, size);
  if (!(r.ss_within > 0.0))
    throw InputError("permanova: every within-group dissimilarity is 0, pseudo-F is undefined");
  r.ss_among = r.ss_total - r.ss_within;
  const double df_a = a - 1, df_w = double(n - a);
  auto pseudo_f = [&](double ssw) { return ((r.ss_total - ssw) / df_a) / (ssw / df_w); };
  r.pseudo_f = pseudo_f(r.ss_within);
  r.r_squared = r.ss_total > 0 ? r.ss_among / r.ss_total : 0.0;
  std::mt19937_64 rng(options.seed);
  int at_least = 0;
  std::vector<int> perm = g;
  // Relative slack so that permutations reproducing the observed grouping count as ≥ F.
  const double slack = 1e-12 * std::max(1.0, std::abs(r.pseudo_f));
  for (int p = 0; p < options.permutations; ++p) {
    for (std::size_t i = perm.size() - 1; i > 0; --i)
      std::swap(perm[i], perm[uniform_below(rng, i + 1)]);
    const double ssw = ss_within(d2, perm, size);
    const double f = ssw > 0 ? pseudo_f(ssw) : std::numeric_limits<double>::infinity();
    if (f >= r.pseudo_f - slack) ++at_least;
  }
  r.p_value = double(1 + at_least) / double(1 + options.permutations);
  return r;
}

}  // namespace fdaqc::analysis
