#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/analysis/kernel.h"
#include "fdaqc/core/errors.h"

using namespace fdaqc;
using namespace fdaqc::analysis;
using Catch::Matchers::Contains;

TEST_CASE("Gaussian kernel uses the median off-diagonal dissimilarity as sigma", "[analysis]") {
  // Pairs (0,1)=1, (0,2)=2, (1,2)=3 → σ = 2.
  Eigen::MatrixXd d(3, 3);
  d << 0, 1, 2,  //
      1, 0, 3,   //
      2, 3, 0;
  CHECK(median_off_diagonal(d) == 2.0);
  const Eigen::MatrixXd w = gaussian_kernel(d);
  CHECK(w.diagonal().isOnes());
  CHECK(w(0, 1) == Approx(std::exp(-1.0 / 8.0)));
  CHECK(w(1, 2) == Approx(std::exp(-9.0 / 8.0)));
  CHECK(w(2, 0) == Approx(std::exp(-0.5)));
  CHECK_THROWS_WITH(gaussian_kernel(Eigen::MatrixXd::Zero(3, 3)), Contains("σ"));
  Eigen::MatrixXd bad = d;
  bad(0, 1) = 5;
  CHECK_THROWS_WITH(gaussian_kernel(bad), Contains("not symmetric"));
}

TEST_CASE("adaptive thresholding: whole row incl. diagonal, sample std", "[analysis]") {
  // Row 0 = [1, .9, .5, .2, .2]. Convention of docs/analysis.md (MATLAB mean/std over the whole
  // row, diagonal included, divisor n-1):
  //   mean = 2.8/5 = 0.56; Σ(x-mean)² = .1936+.1156+.0036+.1296+.1296 = 0.572;
  //   std = sqrt(0.572/4) = 0.37815; θ_0 = 0.93815 > 0.9 → S_01 = 0.
  // With the population std (divisor n) θ_0 = 0.56 + 0.33823 = 0.89823 and S_01 would be 1;
  // excluding the diagonal θ_0 = 0.45 + 0.33166 = 0.78166 and S_01 would be 1 too.
  // Row 2 = [.5,.5,1,.5,.5]: mean .6, std sqrt(.32/4) = .28284, θ = .88284 → only the diagonal.
  Eigen::MatrixXd w(5, 5);
  w << 1, .9, .5, .2, .2,  //
      .9, 1, .5, .2, .2,   //
      .5, .5, 1, .5, .5,   //
      .2, .2, .5, 1, .9,   //
      .2, .2, .5, .9, 1;
  const auto one = adaptive_threshold(w, 1.0, 1);
  CHECK(one.iterations == 1);
  CHECK_FALSE(one.converged);
  CHECK(one.graph.isIdentity());
  // Pass 2 on I: row [1,0,0,0,0], mean .2, std sqrt(.8/4) = .447, θ = .647 → I again: stop.
  const auto full = adaptive_threshold(w);
  CHECK(full.converged);
  CHECK(full.iterations == 2);
  CHECK(full.graph.isIdentity());
  // λ = 0: θ_0 = 0.56 → S_01 = 1, S_02 = 0: the pairs {0,1} and {3,4} survive.
  const auto low = adaptive_threshold(w, 0.0, 1);
  CHECK(low.graph(0, 1) == 1.0);
  CHECK(low.graph(0, 2) == 0.0);
  CHECK(low.graph(3, 4) == 1.0);
}

TEST_CASE("adaptive thresholding keeps ties (>=) and gives 1/2 for one-sided links", "[analysis]") {
  // A constant row has std 0 and θ = mean, so every entry passes (W_ij ≥ θ_i).
  const auto c = adaptive_threshold(Eigen::MatrixXd::Constant(3, 3, 1.0), 1.0, 5);
  CHECK(c.graph.isOnes());
  CHECK(c.converged);
  CHECK(c.iterations == 1);
  // A star: hub 0 linked to 1..4 with 0.9, node 5 unlinked.
  // Row 0 = [1,.9,.9,.9,.9,0]: mean 4.6/6 = .76667, Σ(x-m)² = .05444 + 4·.01778 + .58778
  //   = .71333, std = sqrt(.71333/5) = .37771, θ_0 = 1.14438 → nothing passes, not even W_00.
  // Row 1 = [.9,1,0,0,0,0]: mean .31667, Σ = .34028 + .46694 + 4·.10028 = 1.20833,
  //   std = .49160, θ_1 = .80826 → S_10 = S_11 = 1.
  // So W̃_01 = (S_01 + S_10)/2 = 1/2 and W̃_00 = 0.
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(6, 6);
  for (int j = 1; j <= 4; ++j) w(0, j) = w(j, 0) = 0.9;
  const auto r = adaptive_threshold(w, 1.0, 1);
  CHECK(r.graph(0, 1) == 0.5);
  CHECK(r.graph(1, 0) == 0.5);
  CHECK(r.graph(0, 0) == 0.0);
  CHECK(r.graph(1, 1) == 1.0);
  CHECK(r.graph(1, 2) == 0.0);
  CHECK(r.graph(5, 5) == 1.0);
  CHECK_THROWS_AS(adaptive_threshold(Eigen::MatrixXd::Ones(2, 3)), InputError);
  Eigen::MatrixXd asym = Eigen::MatrixXd::Identity(3, 3);
  asym(0, 1) = 0.5;
  CHECK_THROWS_WITH(adaptive_threshold(asym), Contains("not symmetric"));
}

TEST_CASE("adaptive thresholding with off-diagonal row statistics", "[analysis]") {
  // The matrix of the whole-row test. Row 0 off-diagonal [.9,.5,.2,.2]: mean .45,
  // Σ(x-m)² = .33, sample std (divisor n-2 = 3) sqrt(.11) = .33166, θ_0 = .78166 → S_01 = 1,
  // S_02 = 0 (rows 1, 3, 4 alike). Row 2 off-diagonal [.5,.5,.5,.5]: std 0, θ = .5 → S_2j = 1
  // for every j, but S_j2 = 0, so W̃_2j = 1/2. The diagonal is kept at 1.
  Eigen::MatrixXd w(5, 5);
  w << 1, .9, .5, .2, .2,  //
      .9, 1, .5, .2, .2,   //
      .5, .5, 1, .5, .5,   //
      .2, .2, .5, 1, .9,   //
      .2, .2, .5, .9, 1;
  const auto r = adaptive_threshold(w, 1.0, 1, false);
  CHECK(r.graph(0, 1) == 1.0);
  CHECK(r.graph(3, 4) == 1.0);
  CHECK(r.graph(0, 2) == 0.5);
  CHECK(r.graph(2, 0) == 0.5);
  CHECK(r.graph(0, 3) == 0.0);
  CHECK(r.graph.diagonal().isOnes());
  CHECK_THROWS_WITH(adaptive_threshold(Eigen::MatrixXd::Identity(2, 2), 1.0, 5, false),
                    Contains("n >= 3"));
}

TEST_CASE("graph diagnostics count edges, isolated nodes and components", "[analysis]") {
  // Edges 0-1 (1), 1-2 (0.5), 3-4 (1); node 5 isolated; the diagonal is not an edge.
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(6, 6);
  w(0, 1) = w(1, 0) = 1.0;
  w(1, 2) = w(2, 1) = 0.5;
  w(3, 4) = w(4, 3) = 1.0;
  const GraphDiagnostics g = graph_diagnostics(w);
  CHECK(g.available);
  CHECK(g.edges == 3);
  CHECK(g.isolated == 1);
  CHECK(g.components == 3);
  const GraphDiagnostics empty = graph_diagnostics(Eigen::MatrixXd::Identity(4, 4));
  CHECK(empty.edges == 0);
  CHECK(empty.isolated == 4);
  CHECK(empty.components == 4);
  CHECK_THROWS_WITH(graph_diagnostics(Eigen::MatrixXd::Zero(2, 3)), Contains("square"));
}
