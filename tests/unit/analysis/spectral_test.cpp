#include <catch2/catch.hpp>

#include "fdaqc/analysis/kernel.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/analysis/spectral.h"
#include "fdaqc/core/errors.h"
#include "graphs.h"

using namespace fdaqc;
using namespace fdaqc::analysis;

TEST_CASE("NJW spectral clustering recovers planted clusters", "[analysis]") {
  std::vector<int> truth;
  for (int i = 0; i < 20; ++i) truth.push_back(i % 4 == 3 ? 2 : i % 3);  // unequal sizes
  const Eigen::MatrixXd w = gaussian_kernel(test::planted_dissimilarity(truth));
  SpectralOptions o;
  o.k = 3;
  const auto r = spectral_clustering(w, o);
  CHECK(r.n_clusters == 3);
  CHECK(adjusted_rand_index(truth, r.labels) == Approx(1.0));
  CHECK(r.labels[0] == 0);
  // Deterministic: same seed, same labels and inertia.
  const auto again = spectral_clustering(w, o);
  CHECK(again.labels == r.labels);
  CHECK(again.inertia == r.inertia);
  o.k = 21;
  CHECK_THROWS_AS(spectral_clustering(w, o), InputError);
}

TEST_CASE("k-means++ on separated point clouds", "[analysis]") {
  Eigen::MatrixXd x(9, 2);
  x << 0, 0, 0.1, 0, 0, 0.1,  //
      5, 5, 5.1, 5, 5, 5.1,   //
      -5, 5, -5.1, 5, -5, 5.1;
  const auto r = kmeans(x, 3, 42, 5, 100);
  CHECK(r.labels == std::vector<int>{0, 0, 0, 1, 1, 1, 2, 2, 2});
  CHECK(r.inertia == Approx(3 * (2 * 0.01 * 2.0 / 3.0)).epsilon(1e-9));
  CHECK(kmeans(x, 1, 1, 1, 10).n_clusters == 1);
  CHECK_THROWS_AS(kmeans(x, 0, 1, 1, 10), InputError);
}
