#include <catch2/catch.hpp>

#include "fdaqc/analysis/mds.h"
#include "fdaqc/core/errors.h"

using namespace fdaqc;
using namespace fdaqc::analysis;

namespace {
Eigen::MatrixXd distances(const Eigen::MatrixXd& p) {
  Eigen::MatrixXd d(p.rows(), p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (Eigen::Index j = 0; j < p.rows(); ++j) d(i, j) = (p.row(i) - p.row(j)).norm();
  return d;
}
}  // namespace

TEST_CASE("classical MDS recovers a planar configuration up to rigid motion", "[analysis]") {
  Eigen::MatrixXd p(7, 2);
  p << 0, 0, 3, 0, 3, 1, 0, 2, -1, 4, 2.5, -2, 1, 1;
  const Eigen::MatrixXd d = distances(p);
  const MdsResult m = classical_mds(d);
  REQUIRE(m.coordinates.rows() == 7);
  REQUIRE(m.coordinates.cols() == 2);
  // Same pairwise distances ⇔ same configuration up to a rigid motion (incl. reflection).
  CHECK((distances(m.coordinates) - d).cwiseAbs().maxCoeff() < 1e-9);
  // Centred at the origin, planar data: all variance in 2 dimensions.
  CHECK(m.coordinates.colwise().sum().norm() < 1e-9);
  CHECK(m.explained == Approx(1.0));
  CHECK(m.eigenvalues[0] >= m.eigenvalues[1]);
  CHECK(std::abs(m.eigenvalues[2]) < 1e-9);
  // Sign convention: the largest-|x| entry of each column is positive.
  for (int k = 0; k < 2; ++k) {
    Eigen::Index at;
    m.coordinates.col(k).cwiseAbs().maxCoeff(&at);
    CHECK(m.coordinates(at, k) > 0);
  }
  // Deterministic, and invariant to a rigid motion of the input points.
  Eigen::Matrix2d rot;
  rot << 0.6, -0.8, 0.8, 0.6;
  Eigen::MatrixXd moved = (p * rot.transpose()).rowwise() + Eigen::RowVector2d(5, -3);
  const MdsResult m2 = classical_mds(distances(moved));
  CHECK((m2.coordinates - m.coordinates).cwiseAbs().maxCoeff() < 1e-8);
}

TEST_CASE("classical MDS checks its input", "[analysis]") {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 3);
  d(0, 1) = 1;
  CHECK_THROWS_AS(classical_mds(d), InputError);
  d(1, 0) = 1;
  CHECK_THROWS_AS(classical_mds(d, 4), InputError);
  CHECK(classical_mds(d, 1).coordinates.cols() == 1);
}
