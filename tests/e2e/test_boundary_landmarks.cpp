// Boundary landmarks as registration constraints through the real binary (docs/registration.md):
// the Momocs hearts (4 landmarks on each outline, Momocs' $ldk) registered and mapped with
// dataset.boundary_landmarks. The constraint points are computed here independently from the
// outline vertices: every correspondence must pass through each landmark pair exactly, for
// every registrar, whatever the target's start point, rotation, scale and position; each bad
// input is one clear error.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fdaqc/io/dataset.h"
#include "test_support.h"

namespace {

using Catch::Matchers::Contains;
using fdaqc::test::run_cli;
namespace fs = std::filesystem;

const std::string kHearts = "data/momocs/hearts_manifest.csv";
const std::string kOn = " --set dataset.boundary_landmarks.outline_landmarks=true";

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// The heart as the loader gives it (CCW outline, outline landmark indices).
fdaqc::Specimen heart(const std::string& id) {
  return fdaqc::io::load_specimen(fdaqc::test::source_path(kHearts).string() + "#" + id);
}

/// Normalised arc parameter of outline vertex k (cumulative chord length / perimeter).
double arc_of_vertex(const fdaqc::ClosedCurve& c, int k) {
  double before = 0.0, total = 0.0;
  const Eigen::Index m = c.size();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double len = (c.points.row((i + 1) % m) - c.points.row(i)).norm();
    if (i < k) before += len;
    total += len;
  }
  return before / total;
}

/// Distance between two values on the circle [0, 1).
double cyclic(double a, double b) {
  const double d = std::abs(a - b) - std::floor(std::abs(a - b));
  return std::min(d, 1.0 - d);
}

struct Correspondence {
  double distance = 0.0;
  std::vector<double> u;
  std::vector<Eigen::Vector2d> target;
};

Correspondence from_json(const std::string& output) {
  const auto j = nlohmann::json::parse(output);
  Correspondence c;
  c.distance = j.at("distance").get<double>();
  for (const auto& row : j.at("correspondence")) {
    c.u.push_back(row.at("u").get<double>());
    c.target.emplace_back(row.at("target")[0].get<double>(), row.at("target")[1].get<double>());
  }
  return c;
}

/// Largest violation of the constraints: for each landmark pair k, the source sample nearest
/// to source landmark k must correspond to target landmark k (its arc parameter).
void check_through_landmarks(const Correspondence& c, const fdaqc::Specimen& a,
                             const fdaqc::Specimen& b, const fdaqc::ClosedCurve& b_outline,
                             const std::vector<int>& b_idx) {
  const int n = static_cast<int>(c.u.size());
  REQUIRE(a.outline_landmark_indices.size() == b_idx.size());
  for (size_t k = 0; k < b_idx.size(); ++k) {
    const double sa = arc_of_vertex(a.outline, a.outline_landmark_indices[k]);
    const int i = static_cast<int>(std::lround(sa * n)) % n;
    const double tb = arc_of_vertex(b_outline, b_idx[k]);
    INFO("landmark " << k << ": source sample " << i << ", u " << c.u[i] << ", target " << tb);
    CHECK(cyclic(c.u[static_cast<size_t>(i)], tb) < 1e-9);
  }
  (void)b;
}

}  // namespace

TEST_CASE("fdaqc register passes through every boundary landmark pair, for every registrar",
          "[e2e][boundary_landmarks]") {
  const fdaqc::Specimen a = heart("ced1"), b = heart("jeya1");
  for (const std::string reg : {"full_dp", "shift_sparse_dp", "ceres_continuous"}) {
    INFO(reg);
    const auto r = run_cli("register " + kHearts + "#ced1 " + kHearts + "#jeya1 --registrar " +
                           reg + " --set dataset.n_samples=100" + kOn + " --json");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const Correspondence c = from_json(r.output);
    CHECK(std::isfinite(c.distance));
    check_through_landmarks(c, a, b, b.outline, b.outline_landmark_indices);
  }
}

TEST_CASE("constrained registration is invariant to the target's start point, rotation, scale",
          "[e2e][boundary_landmarks]") {
  fdaqc::test::TempDir tmp("blm-invariance");
  const fdaqc::Specimen a = heart("ced1"), b = heart("jeya1");
  // The copy: rolled by 23 points, rotated by 2.1 rad, scaled by 3.5, moved.
  const int m = static_cast<int>(b.outline.size()), roll = 23;
  const double th = 2.1, s = 3.5;
  const Eigen::Vector2d shift(12.0, -4.0);
  Eigen::Matrix2d rot;
  rot << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  fdaqc::ClosedCurve copy;
  copy.points.resize(m, 2);
  std::ostringstream csv;
  csv.precision(17);
  csv << "x,y\n";
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector2d p = s * rot * b.outline.points.row((k + roll) % m).transpose() + shift;
    copy.points.row(k) = p.transpose();
    csv << p.x() << "," << p.y() << "\n";
  }
  write(tmp.path() / "copy.csv", csv.str());
  std::vector<int> idx;
  std::ostringstream lm;
  lm << "id,landmark_idx,point_idx\n";
  for (size_t k = 0; k < b.outline_landmark_indices.size(); ++k) {
    idx.push_back((b.outline_landmark_indices[k] - roll + m) % m);
    lm << "copy," << k << "," << idx.back() << "\n";
  }
  write(tmp.path() / "idx.csv", lm.str());
  write(tmp.path() / "m.csv", "id,outline,outline_landmarks\ncopy,copy.csv,idx.csv#copy\n");

  for (const std::string reg : {"shift_sparse_dp", "full_dp"}) {
    INFO(reg);
    const std::string args =
        " --registrar " + reg + " --set dataset.n_samples=100" + kOn + " --json";
    const auto r0 = run_cli("register " + kHearts + "#ced1 " + kHearts + "#jeya1" + args);
    const auto r1 =
        run_cli("register " + kHearts + "#ced1 " + q(tmp.path() / "m.csv") + "#copy" + args);
    INFO(r0.output.substr(0, 400) << "\n" << r1.output.substr(0, 400));
    REQUIRE(r0.exit_code == 0);
    REQUIRE(r1.exit_code == 0);
    const Correspondence c0 = from_json(r0.output), c1 = from_json(r1.output);
    check_through_landmarks(c1, a, b, copy, idx);
    CHECK(std::abs(c0.distance - c1.distance) < 1e-9);
    // The same correspondence: u on the copy is u on the original moved by the roll.
    const double rolled = arc_of_vertex(b.outline, roll);
    double worst = 0.0;
    for (size_t i = 0; i < c0.u.size(); ++i)
      worst = std::max(worst, cyclic(c1.u[i] + rolled, c0.u[i]));
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("fdaqc map and an analysis honour the boundary landmarks", "[e2e][boundary_landmarks]") {
  fdaqc::test::TempDir tmp("blm-map");
  const fdaqc::Specimen a = heart("ced1"), b = heart("jeya1");
  auto r = run_cli("map " + kHearts + "#ced1 " + kHearts + "#jeya1 --set dataset.n_samples=100" +
                   kOn + " --out " + q(tmp.path() / "map"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // correspondence.csv: i,t,u,source_x,source_y,target_x,target_y
  Correspondence c;
  {
    std::ifstream in(tmp.path() / "map" / "correspondence.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      std::vector<double> f;
      for (std::string x; std::getline(ls, x, ',');) f.push_back(std::stod(x));
      c.u.push_back(f.at(2));
      c.target.emplace_back(f.at(5), f.at(6));
    }
  }
  REQUIRE(c.u.size() == 100);
  check_through_landmarks(c, a, b, b.outline, b.outline_landmark_indices);

  // A pairwise analysis of three hearts with the constraints: every pair mapped.
  write(tmp.path() / "m.csv",
        "id,outline,outline_landmarks,label\n"
        "ced1,hearts_coords.csv#ced1,hearts_landmark_point_idx.csv#0,ced\n"
        "ced2,hearts_coords.csv#ced2,hearts_landmark_point_idx.csv#1,ced\n"
        "jeya1,hearts_coords.csv#jeya1,hearts_landmark_point_idx.csv#30,jeya\n");
  for (const char* f : {"hearts_coords.csv", "hearts_landmark_point_idx.csv"})
    fs::copy_file(fdaqc::test::source_path(std::string("data/momocs/") + f), tmp.path() / f);
  write(tmp.path() / "a.yaml",
        "task: analyze\n"
        "dataset:\n"
        "  manifest: m.csv\n"
        "  n_samples: 64\n"
        "  boundary_landmarks: {outline_landmarks: true}\n"
        "analysis: {permutations: 0, figures: false, nested_loo: false}\n");
  r = run_cli("run " + q(tmp.path() / "a.yaml") + " --out " + q(tmp.path() / "an"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream pairs(tmp.path() / "an" / "pairs.csv");
  std::string all((std::istreambuf_iterator<char>(pairs)), std::istreambuf_iterator<char>());
  CHECK_THAT(all, !Contains(",error,"));
  CHECK(std::count(all.begin(), all.end(), '\n') == 7);  // header + 6 ordered pairs

  // The analysis registers through the constraints in both directions (ced1 -> jeya1 is
  // registered, jeya1 -> ced1 derived from it): both carry the constrained distance that
  // `fdaqc register` gives, which differs from the unconstrained one.
  const auto registered = [&](const std::string& extra) {
    const auto reg = run_cli("register " + kHearts + "#ced1 " + kHearts +
                             "#jeya1 --set dataset.n_samples=64" + extra + " --json");
    INFO(reg.output);
    REQUIRE(reg.exit_code == 0);
    return from_json(reg.output).distance;
  };
  const double constrained = registered(kOn), free = registered("");
  CHECK(std::abs(constrained - free) > 1e-3);
  std::map<std::pair<int, int>, double> d_fda;
  {
    std::istringstream rows(all);
    std::string line;
    std::getline(rows, line);  // i,j,source,target,d_fda,...
    while (std::getline(rows, line)) {
      std::vector<std::string> f;
      std::istringstream ls(line);
      for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
      REQUIRE(f.size() > 4);
      d_fda[{std::stoi(f[0]), std::stoi(f[1])}] = std::stod(f[4]);
    }
  }
  CHECK(std::abs(d_fda.at({0, 2}) - constrained) < 1e-9);
  CHECK(std::abs(d_fda.at({2, 0}) - constrained) < 1e-9);
}

TEST_CASE("bad boundary landmarks are one clear error each", "[e2e][boundary_landmarks]") {
  fdaqc::test::TempDir tmp("blm-errors");
  const fdaqc::Specimen b = heart("jeya1");
  const auto& idx = b.outline_landmark_indices;
  std::ostringstream csv;
  csv.precision(17);
  csv << "x,y\n";
  for (Eigen::Index k = 0; k < b.outline.size(); ++k)
    csv << b.outline.points(k, 0) << "," << b.outline.points(k, 1) << "\n";
  write(tmp.path() / "jeya.csv", csv.str());
  // three landmarks; the first two swapped (another cyclic order); the landmarks as points.
  write(tmp.path() / "idx.csv",
        "id,landmark_idx,point_idx\n"
        "three,0," +
            std::to_string(idx[0]) + "\nthree,1," + std::to_string(idx[1]) + "\nthree,2," +
            std::to_string(idx[2]) + "\nswap,0," + std::to_string(idx[1]) + "\nswap,1," +
            std::to_string(idx[0]) + "\nswap,2," + std::to_string(idx[2]) + "\nswap,3," +
            std::to_string(idx[3]) + "\n");
  const double len = [&] {
    double t = 0.0;
    for (Eigen::Index k = 0; k < b.outline.size(); ++k)
      t += (b.outline.points.row((k + 1) % b.outline.size()) - b.outline.points.row(k)).norm();
    return t;
  }();
  // Landmark 0 on the outline vertex, landmark 1 moved 5 % of the perimeter inside.
  const Eigen::Vector2d v0 = b.outline.points.row(idx[0]).transpose();
  const Eigen::Vector2d c = b.outline.points.colwise().mean().transpose();
  const Eigen::Vector2d v1 = b.outline.points.row(idx[2]).transpose();
  const Eigen::Vector2d inside = v1 + 0.05 * len * (c - v1).normalized();
  std::ostringstream lm;
  lm.precision(17);
  lm << "id,x1,y1,x2,y2\nfar," << v0.x() << "," << v0.y() << "," << inside.x() << "," << inside.y()
     << "\n";
  write(tmp.path() / "lm.csv", lm.str());
  write(tmp.path() / "m.csv",
        "id,outline,outline_landmarks,landmarks\n"
        "three,jeya.csv,idx.csv#three,\n"
        "swap,jeya.csv,idx.csv#swap,\n"
        "far,jeya.csv,,lm.csv#far\n");
  const std::string m = q(tmp.path() / "m.csv");
  const std::string src = kHearts + "#ced1 ";

  // Count mismatch: 4 landmarks on ced1, 3 on the target.
  auto r = run_cli("register " + src + m + "#three" + kOn);
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("'ced1'") && Contains("'three'") &&
                           Contains("4 boundary landmarks") && Contains("has 3"));
  // Another cyclic order along the target.
  r = run_cli("register " + src + m + "#swap" + kOn);
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("'swap'") && Contains("not in the same order"));
  // A landmark 5 % of the perimeter away from the outline, tolerance 1 %.
  r = run_cli("register " + m + "#far " + m +
              "#far --set 'dataset.boundary_landmarks.landmarks=[0, 1]'");
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("specimen 'far'") && Contains("boundary landmark index 1") &&
                           Contains("from the outline") && Contains("of the perimeter") &&
                           Contains("dataset.boundary_landmarks.tolerance"));
  // Landmark 0 alone is on the outline: accepted, and it is no interior landmark any more.
  r = run_cli("register " + m + "#far " + m +
              "#far --set 'dataset.boundary_landmarks.landmarks=[0]'"
              " --json");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  // outline_landmarks asked for, but the specimen has none.
  r = run_cli("register " + m + "#far " + m + "#far" + kOn);
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("specimen 'far'") && Contains("no outline_landmarks"));
}
