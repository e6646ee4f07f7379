#pragma once
// External agreement scores of a clustering with known labels (docs/method.md §7) and leave-one-out
// nearest-neighbour accuracy. Labels are 0-based ints (any non-negative values are accepted).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fdaqc::analysis {

/// Maps strings to 0-based ints numbered by first appearance ("AT","HR","AT" → 0,1,0).
std::vector<int> encode_labels(const std::vector<std::string>& labels);

/// Renumbers labels 0,1,... by first member (the Clustering convention). Throws InputError
/// on a negative label.
std::vector<int> canonical_labels(const std::vector<int>& labels);

/// Adjusted Rand index (Hubert & Arabie 1985). Both vectors the same non-zero length and
/// non-negative (InputError otherwise). When the expected-index correction leaves a zero
/// denominator (both partitions all-singletons or both one cluster) returns 1.
double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& predicted);

/// Normalisation of the mutual information (docs/analysis.md "NMI").
enum class NmiNormalisation {
  kGeometric,   ///< I(U;V) / sqrt(H(U) H(V)): reproduces the paper's Table 1 (0.6335/0.7528/0.8121)
  kArithmetic,  ///< I(U;V) / ((H(U)+H(V))/2): scikit-learn's default (average_method="arithmetic")
};

/// Parses "geometric" / "arithmetic" (config key analysis.nmi). InputError otherwise.
NmiNormalisation parse_nmi_normalisation(const std::string& name);
/// "geometric" / "arithmetic".
const char* nmi_normalisation_name(NmiNormalisation method);

/// Normalised mutual information, by default with the GEOMETRIC-mean normalisation
/// NMI = I(U;V) / sqrt(H(U) H(V)), the one that reproduces the paper's Table 1; the arithmetic
/// mean (scikit-learn's default) on request. Natural logs (the base cancels). Both partitions
/// a single cluster → 1; one of them a single cluster and the other not → 0. Same
/// preconditions as adjusted_rand_index().
double normalized_mutual_information(const std::vector<int>& truth,
                                     const std::vector<int>& predicted,
                                     NmiNormalisation method = NmiNormalisation::kGeometric);

/// Purity = (1/n) Σ_clusters max_class |cluster ∩ class|. Same preconditions.
double purity(const std::vector<int>& truth, const std::vector<int>& predicted);

/// Leave-one-out 1-nearest-neighbour accuracy: specimen i is predicted the label of its
/// nearest other specimen under `d` (#n by n, ties → smallest index); returns the fraction
/// predicted correctly. Requires n ≥ 2, labels.size() == n, finite d (InputError otherwise).
double loo_1nn_accuracy(const Eigen::MatrixXd& d, const std::vector<int>& labels);

/// Mean silhouette width (Rousseeuw 1987) of the clustering `clusters` on `d` (#n by n,
/// finite): s_i = (b_i - a_i) / max(a_i, b_i) with a_i the mean dissimilarity of i to the other
/// members of its cluster and b_i the smallest mean dissimilarity to another cluster; s_i = 0
/// for a member of a singleton cluster (Rousseeuw's convention) and when a_i = b_i = 0. A
/// clustering with one cluster or n clusters has no silhouette: returns 0 (documented in
/// docs/analysis.md). Label-free: it uses no known labels. Requires n ≥ 1 and
/// clusters.size() == n (InputError otherwise).
double mean_silhouette(const Eigen::MatrixXd& d, const std::vector<int>& clusters);

}  // namespace fdaqc::analysis
