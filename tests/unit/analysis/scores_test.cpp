#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/errors.h"

using namespace fdaqc;
using namespace fdaqc::analysis;
using Catch::Matchers::Contains;

// Hand computation for truth = [0,0,0,1,1,1], predicted = [0,0,1,1,2,2]:
// contingency (rows truth, cols predicted) = [[2,1,0],[0,1,2]], row sums a = [3,3],
// column sums b = [2,2,2], n = 6.
// ARI: Σ C(n_ij,2) = 1 + 1 = 2; Σ C(a,2) = 3 + 3 = 6; Σ C(b,2) = 1+1+1 = 3; C(6,2) = 15;
//      expected = 6·3/15 = 1.2; max = (6+3)/2 = 4.5; ARI = (2-1.2)/(4.5-1.2) = 0.8/3.3 = 8/33.
// NMI: H(truth) = ln 2, H(pred) = ln 3; I = (2/6)ln(6·2/(3·2)) + (1/6)ln(6·1/(3·2))·2
//      + (2/6)ln 2 = (2/3) ln 2; geometric (default): NMI = I / sqrt(ln2 · ln3) = 0.529541;
//      arithmetic: I / ((ln2 + ln3)/2) = 4 ln2 / (3 ln6) = 0.515804 (scikit-learn's default).
// Purity: (max col0 + max col1 + max col2)/n = (2 + 1 + 2)/6 = 5/6.
TEST_CASE("ARI, NMI and purity match hand-worked values", "[analysis]") {
  const std::vector<int> truth{0, 0, 0, 1, 1, 1}, pred{0, 0, 1, 1, 2, 2};
  CHECK(adjusted_rand_index(truth, pred) == Approx(8.0 / 33.0));
  const double ln2 = std::log(2.0), ln3 = std::log(3.0);
  CHECK(normalized_mutual_information(truth, pred) ==
        Approx((2.0 / 3.0) * ln2 / std::sqrt(ln2 * ln3)));
  CHECK(normalized_mutual_information(truth, pred) == Approx(0.529541).margin(1e-6));
  CHECK(normalized_mutual_information(truth, pred, NmiNormalisation::kArithmetic) ==
        Approx(4 * std::log(2.0) / (3 * std::log(6.0))));
  CHECK(normalized_mutual_information(truth, pred, NmiNormalisation::kArithmetic) ==
        Approx(0.515804).margin(1e-6));
  CHECK(purity(truth, pred) == Approx(5.0 / 6.0));
  // Scores are symmetric in the label values (relabelling changes nothing).
  const std::vector<int> relabel{7, 7, 3, 3, 9, 9};
  CHECK(adjusted_rand_index(truth, relabel) == Approx(8.0 / 33.0));
  CHECK(purity(truth, relabel) == Approx(5.0 / 6.0));
}

// Second hand case: truth [0,0,1,1], predicted [0,1,0,1] (independent):
// Σ C(n_ij,2) = 0, Σ C(a,2) = 2, Σ C(b,2) = 2, C(4,2) = 6, expected = 4/6, max = 2,
// ARI = (0 - 2/3)/(2 - 2/3) = -1/2; I = 0 → NMI = 0; purity = (1+1)/4 = 1/2.
TEST_CASE("ARI can be negative; NMI is 0 for independent partitions", "[analysis]") {
  const std::vector<int> truth{0, 0, 1, 1}, pred{0, 1, 0, 1};
  CHECK(adjusted_rand_index(truth, pred) == Approx(-0.5));
  CHECK(normalized_mutual_information(truth, pred) == Approx(0.0).margin(1e-15));
  CHECK(purity(truth, pred) == Approx(0.5));
}

TEST_CASE("score edge cases follow scikit-learn", "[analysis]") {
  const std::vector<int> same{0, 0, 1, 1, 2};
  CHECK(adjusted_rand_index(same, same) == Approx(1.0));
  CHECK(normalized_mutual_information(same, same) == Approx(1.0));
  CHECK(purity(same, same) == 1.0);
  const std::vector<int> one(4, 0), singles{0, 1, 2, 3};
  CHECK(adjusted_rand_index(one, one) == 1.0);
  CHECK(adjusted_rand_index(singles, singles) == 1.0);
  CHECK(normalized_mutual_information(one, one) == 1.0);
  CHECK(normalized_mutual_information(one, singles) == 0.0);
  CHECK(adjusted_rand_index(one, singles) == 0.0);
  CHECK(purity(one, singles) == 1.0);
  CHECK_THROWS_WITH(adjusted_rand_index({0, 1}, {0}), Contains("same non-zero length"));
  CHECK_THROWS_WITH(purity({0, -1}, {0, 0}), Contains("negative"));
}

TEST_CASE("label helpers number by first appearance", "[analysis]") {
  CHECK(encode_labels({"HR", "AT", "HR", "SI"}) == std::vector<int>{0, 1, 0, 2});
  CHECK(canonical_labels({5, 5, 2, 9, 2}) == std::vector<int>{0, 0, 1, 2, 1});
}

TEST_CASE("leave-one-out 1-NN accuracy", "[analysis]") {
  // Points on a line at 0, 1, 10, 11.5, 30; labels a a b b a.
  // NN: 0→1 (a ok), 1→0 (ok), 10→11.5 (b ok), 11.5→10 (ok), 30→11.5 (b, wrong) → 4/5.
  const double x[] = {0, 1, 10, 11.5, 30};
  Eigen::MatrixXd d(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) d(i, j) = std::abs(x[i] - x[j]);
  CHECK(loo_1nn_accuracy(d, {0, 0, 1, 1, 0}) == Approx(0.8));
  // Ties go to the smallest index: node 1 at equal distance from 0 and 2.
  Eigen::MatrixXd t(3, 3);
  t << 0, 1, 2, 1, 0, 1, 2, 1, 0;
  CHECK(loo_1nn_accuracy(t, {0, 0, 1}) == Approx(2.0 / 3.0));  // 0→1 ok, 1→0 ok, 2→1 wrong
  CHECK_THROWS_AS(loo_1nn_accuracy(t, {0, 1}), InputError);
}

// The paper's Table 1 row at β* (§4.3): 48 wings, 12 per region; the clusters the paper
// describes are AT alone (12/12), MD with one HR (12 + 1) and SI with the other 11 HR (12 + 11).
// ARI 0.6738, NMI 0.8121 and purity 0.7500 are the published values (4 decimals); the NMI is
// reproduced only with the geometric normalisation (the arithmetic one gives 0.8045).
TEST_CASE("the paper's Table 1 row for beta* from the partition it describes", "[analysis]") {
  enum { AT, MD, SI, HR };
  std::vector<int> truth, found;
  auto add = [&](int region, int cluster, int count) {
    for (int k = 0; k < count; ++k) {
      truth.push_back(region);
      found.push_back(cluster);
    }
  };
  add(AT, 0, 12);
  add(MD, 1, 12);
  add(HR, 1, 1);
  add(SI, 2, 12);
  add(HR, 2, 11);
  REQUIRE(truth.size() == 48);
  CHECK(adjusted_rand_index(truth, found) == Approx(0.6738).margin(5e-5));
  CHECK(normalized_mutual_information(truth, found) == Approx(0.8121).margin(5e-5));
  CHECK(purity(truth, found) == Approx(0.75).margin(1e-15));
  CHECK(normalized_mutual_information(truth, found, NmiNormalisation::kArithmetic) ==
        Approx(0.8045).margin(5e-5));
  CHECK(parse_nmi_normalisation("arithmetic") == NmiNormalisation::kArithmetic);
  CHECK_THROWS_WITH(parse_nmi_normalisation("max"), Contains("analysis.nmi"));
}

// Hand case on a line: points 0, 1 (cluster A) and 5, 6, 8 (cluster B), d = |x_i - x_j|.
// a_0 = 1, b_0 = (5+6+8)/3 = 19/3, s_0 = 1 - 3/19 = 16/19; a_1 = 1, b_1 = (4+5+7)/3 = 16/3,
// s_1 = 13/16; point 5: a = (1+3)/2 = 2, b = (5+4)/2 = 4.5, s = 5/9; point 6: a = (1+2)/2 = 1.5,
// b = 5.5, s = 4/5.5 = 8/11; point 8: a = (3+2)/2 = 2.5, b = 7.5, s = 2/3.
TEST_CASE("mean silhouette matches a hand-worked case and Rousseeuw's conventions", "[analysis]") {
  const double x[] = {0, 1, 5, 6, 8};
  Eigen::MatrixXd d(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) d(i, j) = std::abs(x[i] - x[j]);
  const double expected = (16.0 / 19 + 13.0 / 16 + 5.0 / 9 + 8.0 / 11 + 2.0 / 3) / 5;
  CHECK(mean_silhouette(d, {0, 0, 1, 1, 1}) == Approx(expected).epsilon(1e-14));
  // A singleton contributes 0; one cluster or all singletons have no silhouette (0).
  CHECK(mean_silhouette(d, {0, 0, 0, 0, 0}) == 0.0);
  CHECK(mean_silhouette(d, {0, 1, 2, 3, 4}) == 0.0);
  // {0}, {1}, {5,6,8}: s_0 = s_1 = 0; the B members now see b = mean distance to 1 or to 0.
  const double s5 = (4.0 - 2.0) / 4.0, s6 = (5.0 - 1.5) / 5.0, s8 = (7.0 - 2.5) / 7.0;
  CHECK(mean_silhouette(d, {0, 1, 2, 2, 2}) == Approx((s5 + s6 + s8) / 5).epsilon(1e-14));
  // A bad split scores negative.
  CHECK(mean_silhouette(d, {0, 1, 0, 1, 0}) < 0.0);
  CHECK_THROWS_WITH(mean_silhouette(d, {0, 1}), Contains("2 cluster labels for 5"));
}
