#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "../../test_support.h"
#include "fdaqc/analysis/matrices.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"

using namespace fdaqc;
using namespace fdaqc::analysis;
using Catch::Matchers::Contains;

TEST_CASE("symmetrise averages the two directions and zeroes the diagonal", "[analysis]") {
  Eigen::MatrixXd m(3, 3);
  m << 7, 1, 2,  //
      3, 7, 4,   //
      6, 8, 7;
  const Eigen::MatrixXd s = symmetrise(m);
  CHECK(s(0, 1) == 2.0);
  CHECK(s(1, 0) == 2.0);
  CHECK(s(0, 2) == 4.0);
  CHECK(s(1, 2) == 6.0);
  CHECK(s.diagonal().isZero());
  m(2, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(symmetrise(m), Contains("(2,1)") && Contains("NaN"));
  CHECK_THROWS_AS(symmetrise(Eigen::MatrixXd::Zero(2, 3)), InputError);
}

TEST_CASE("robust normalisation divides by the median positive off-diagonal", "[analysis]") {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(4, 4);
  // Upper triangle pairs: 0, 1, 2, 3, 4, 10 → positives 1,2,3,4,10 → median 3.
  const double v[] = {0, 1, 2, 3, 4, 10};
  int k = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) d(i, j) = d(j, i) = v[k++];
  CHECK(robust_scale(d) == 3.0);
  CHECK(robust_normalise(d)(2, 3) == Approx(10.0 / 3.0));
  // Even count: positives 1,2 → 1.5.
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(3, 3);
  e(0, 1) = e(1, 0) = 1;
  e(0, 2) = e(2, 0) = 2;
  CHECK(robust_scale(e) == 1.5);
  CHECK_THROWS_WITH(robust_scale(Eigen::MatrixXd::Zero(3, 3)),
                    Contains("no positive off-diagonal"));
  d(1, 3) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(robust_scale(d), Contains("(1,3)") && Contains("infinite"));
}

TEST_CASE("fuse forms beta D_FDA + (1-beta) D_QC", "[analysis]") {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2), b = Eigen::MatrixXd::Zero(2, 2);
  a(0, 1) = a(1, 0) = 2;
  b(0, 1) = b(1, 0) = 4;
  CHECK(fuse(a, b, 0.25)(0, 1) == Approx(0.25 * 2 + 0.75 * 4));
  CHECK(fuse(a, b, 1.0)(1, 0) == 2.0);
  CHECK(fuse(a, b, 0.0)(1, 0) == 4.0);
  CHECK_THROWS_WITH(fuse(a, b, 1.5), Contains("[0, 1]"));
  CHECK_THROWS_AS(fuse(a, Eigen::MatrixXd::Zero(3, 3), 0.5), InputError);
  b(1, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(fuse(a, b, 0.5), Contains("D_QC") && Contains("(1,0)"));
}

TEST_CASE("require_dissimilarity names the rule and the entry", "[analysis]") {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 3);
  d(0, 1) = d(1, 0) = 1;
  REQUIRE_NOTHROW(require_dissimilarity(d, "D"));
  Eigen::MatrixXd x = d;
  x(0, 1) = 2;
  CHECK_THROWS_WITH(require_dissimilarity(x, "D"), Contains("not symmetric") && Contains("(0,1)"));
  x = d;
  x(2, 2) = 0.5;
  CHECK_THROWS_WITH(require_dissimilarity(x, "D"), Contains("diagonal") && Contains("(2,2)"));
  x = d;
  x(0, 2) = x(2, 0) = -1;
  CHECK_THROWS_WITH(require_dissimilarity(x, "D"), Contains("negative") && Contains("(0,2)"));
  x = d;
  x(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(require_dissimilarity(x, "D"), Contains("NaN") && Contains("(1,2)"));
}

TEST_CASE("labelled matrix CSV round trip, atomic, quoted ids", "[analysis]") {
  test::TempDir dir("analysis_csv");
  LabelledMatrix m;
  m.ids = {"AT-1", "HR,2", "say \"hi\""};
  m.values.resize(3, 3);
  m.values << 0, 0.1, 1.0 / 3.0,  //
      0.1, 0, 2e-300,             //
      1.0 / 3.0, 2e-300, 0;
  const auto path = dir.path() / "d.csv";
  write_matrix_csv(m, path);
  // Only the final file remains (the temporary was renamed).
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  CHECK(files == 1);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  CHECK(header == "id,AT-1,\"HR,2\",\"say \"\"hi\"\"\"");
  const LabelledMatrix r = read_matrix_csv(path);
  CHECK(r.ids == m.ids);
  CHECK(r.values == m.values);  // 17 significant digits: exact round trip

  m.values(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(write_matrix_csv(m, dir.path() / "bad.csv"), Contains("(1,2)"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "bad.csv"));
  m.ids.pop_back();
  CHECK_THROWS_AS(write_matrix_csv(m, dir.path() / "bad.csv"), InputError);

  {
    std::ofstream out(dir.path() / "nan.csv");
    out << "id,a,b\na,0,nan\nb,nan,0\n";
  }
  CHECK_THROWS_WITH(read_matrix_csv(dir.path() / "nan.csv"), Contains("(0,1)") && Contains("NaN"));
  {
    std::ofstream out(dir.path() / "names.csv");
    out << "id,a,b\na,0,1\nc,1,0\n";
  }
  CHECK_THROWS_AS(read_matrix_csv(dir.path() / "names.csv"), IOError);
  CHECK_THROWS_AS(read_matrix_csv(dir.path() / "missing.csv"), IOError);
  // A parent "folder" that is a regular file cannot be created: the writer must say so.
  fdaqc::write_file_atomic(dir.path() / "plain_file", "x");
  CHECK_THROWS_AS(write_matrix_csv(r, dir.path() / "plain_file" / "x.csv"), IOError);
}
