// Structural changes must not change results: the pairwise engine, the map task and the overlap
// correctors are compared with outputs stored before the result records and the corrector
// strategies existed (tests/data/reference/README.md). Byte-for-byte where the output is text
// written in shortest round-trip form, exact doubles otherwise.
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first `columns` comma-separated fields of every line (ids hold no comma here).
std::string leading_columns(const std::string& csv, int columns) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    size_t end = 0;
    for (int c = 0; c < columns && end != std::string::npos; ++c)
      end = line.find(',', c == 0 ? 0 : end + 1);
    out += line.substr(0, end) + "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("the small MPEG-7 analysis gives the stored matrices and pair table",
          "[e2e][reference]") {
  fdaqc::test::TempDir tmp("reference");
  {
    std::ofstream m(tmp.path() / "manifest.csv");
    m << "id,outline,label\n";
    for (const char* cls : {"Bone", "Heart", "apple"})
      for (int k = 1; k <= 2; ++k)
        m << cls << "-" << k << ","
          << fdaqc::test::source_path("data/mpeg7/images/" + std::string(cls) + "-" +
                                      std::to_string(k) + ".png")
                 .string()
          << "," << cls << "\n";
    std::ofstream c(tmp.path() / "run.yaml");
    // The paper's algorithm (the stored outputs predate the early infeasibility test, the
    // narrow-part seeds and the laplacian_smooth default): bit for bit with `preset: paper`.
    c << "task: analyze\npreset: paper\ndataset: {manifest: "
      << (tmp.path() / "manifest.csv").string()
      << ", n_samples: 64}\nmesher: {type: distmesh, params: {}}\n"
      << "analysis: {permutations: 99, figures: false}\n";
  }
  // The stored values register both directions of every pair (registration.once_per_pair:
  // false, as the paper).
  const auto out = tmp.path() / "out";
  const auto r = fdaqc::test::run_cli("analyze '" + (tmp.path() / "run.yaml").string() +
                                      "' --threads 2 --set registration.once_per_pair=false " +
                                      "--out '" + out.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto ref = fdaqc::test::source_path("tests/data/reference");
  CHECK(slurp(out / "matrices/d_fda_directed.csv") ==
        slurp(ref / "mpeg7_small_d_fda_directed.csv"));
  CHECK(slurp(out / "matrices/d_qc_directed.csv") == slurp(ref / "mpeg7_small_d_qc_directed.csv"));
  // i, j, source, target, d_fda, d_qc, flipped_faces, iterations, landmark_residual_max, status,
  // branch: everything but the time and the error text.
  CHECK(leading_columns(slurp(out / "pairs.csv"), 11) == slurp(ref / "mpeg7_small_pairs.csv"));

  // One registration per pair (the default; set explicitly over the preset): the pairs i → j with i
  // < j are the stored ones, and j → i has their d_FDA. Without re-registering the derived maps
  // that fold (registration.register_folded_reverse, tested in [once_per_pair]), which here
  // replaces a derived map that keeps flipped faces by its direct registration.
  const auto once = tmp.path() / "once";
  const auto r1 = fdaqc::test::run_cli("analyze '" + (tmp.path() / "run.yaml").string() +
                                       "' --threads 2 --set registration.once_per_pair=true " +
                                       "--set registration.register_folded_reverse=false " +
                                       "--out '" + once.string() + "'");
  INFO(r1.output);
  REQUIRE(r1.exit_code == 0);
  std::istringstream stored(leading_columns(slurp(ref / "mpeg7_small_pairs.csv"), 11));
  std::istringstream got(leading_columns(slurp(once / "pairs.csv"), 11));
  std::map<std::pair<int, int>, std::string> d_fda;
  std::string a, b;
  std::getline(stored, a);
  std::getline(got, b);
  int forward = 0, reverse = 0;
  while (std::getline(stored, a) && std::getline(got, b)) {
    const int i = std::stoi(a), j = std::stoi(a.substr(a.find(',') + 1));
    std::vector<std::string> f;
    std::istringstream fields(b);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    REQUIRE(f.size() == 11);
    if (i < j) {
      CHECK(b == a);
      d_fda[{i, j}] = f[4];
      ++forward;
    } else {
      CHECK(f[4] == d_fda.at({j, i}));  // rows are sorted by (i, j): j → i comes later
      ++reverse;
    }
  }
  CHECK(forward == 15);
  CHECK(reverse == 15);
}

TEST_CASE("the leaf and bee wing mapping experiments give the stored summaries",
          "[e2e][reference]") {
  struct Expected {
    const char* config;
    double d_fda, d_qc, max_abs_mu;
    int flipped_faces, iterations, n_vertices;
  };
  for (const Expected& e :
       {Expected{"configs/experiments/leaf_mapping_acer.yaml", 0.2649695773810264,
                 0.11144031301866235, 0.5912201821797116, 0, 0, 631},
        Expected{"configs/experiments/bee_wing_mapping.yaml", 0.10591648930251923,
                 0.03938093954944462, 0.46409866478904527, 0, 0, 2027}}) {
    SECTION(e.config) {
      fdaqc::test::TempDir tmp("reference_map");
      const auto r =
          fdaqc::test::run_cli("run '" + fdaqc::test::source_path(e.config).string() +
                               "' --set preset=paper --out '" + tmp.path().string() + "/out'");
      INFO(r.output);
      REQUIRE(r.exit_code == 0);
      const auto j = nlohmann::json::parse(slurp(tmp.path() / "out/summary.json"));
      CHECK(j.at("d_fda").get<double>() == e.d_fda);
      CHECK(j.at("d_qc").get<double>() == e.d_qc);
      CHECK(j.at("max_abs_mu").get<double>() == e.max_abs_mu);
      CHECK(j.at("flipped_faces").get<int>() == e.flipped_faces);
      CHECK(j.at("iterations").get<int>() == e.iterations);
      CHECK(j.at("n_vertices").get<int>() == e.n_vertices);
    }
  }
}
