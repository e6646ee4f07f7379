// `fdaqc ablate` end to end on the shipped tiny ablation (two MPEG-7 silhouettes at 48
// samples): every variant has its run folder and resolved config; the table, Markdown and
// figure are written; --resume keeps finished variants, redoes an interrupted one and yields the
// same table; a failing variant is recorded and the others complete; a bad grid key is a
// one-line error naming file, line and key.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fdaqc/io/csv.h"
#include "test_support.h"

namespace {

using Catch::Matchers::Contains;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The table without its time_ms column (the one column a redone variant may change).
std::string without_times(const std::filesystem::path& csv) {
  const auto t = fdaqc::io::read_csv(csv, fdaqc::io::CsvHeader::kYes);
  const int time = t.column("time_ms");
  std::string out;
  for (const auto& r : t.rows) {
    for (size_t k = 0; k < r.fields.size(); ++k)
      if (static_cast<int>(k) != time) out += r.fields[k] + "|";
    out += "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("fdaqc ablate runs every variant, resumes, and tabulates", "[e2e][ablate]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("ablate");
  const auto out = tmp.path() / "abl";
  auto r = run_cli("ablate configs/experiments/ablation_tiny.yaml --threads 1 --out '" +
                   out.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("4 variants, 0 failed, 0 kept"));
  for (const char* f : {"ablation.csv", "ablation.md", "ablation.resolved.yaml", "provenance.json",
                        "run.log", "figures/ablation.png", "figures/ablation.svg"})
    CHECK(std::filesystem::exists(out / f));

  // Every variant in its own folder, with the resolved config of its grid point.
  const char* names[] = {"000-full_dp-truncate_smooth", "001-full_dp-none",
                         "002-shift_sparse_dp-truncate_smooth", "003-shift_sparse_dp-none"};
  const char* registrars[] = {"full_dp", "full_dp", "shift_sparse_dp", "shift_sparse_dp"};
  const char* correctors[] = {"truncate_smooth", "none", "truncate_smooth", "none"};
  for (int k = 0; k < 4; ++k) {
    const auto dir = out / "variants" / names[k];
    REQUIRE(std::filesystem::exists(dir / "config.resolved.yaml"));
    CHECK(std::filesystem::exists(dir / "summary.json"));
    CHECK(std::filesystem::exists(dir / "variant.json"));
    const YAML::Node resolved = YAML::LoadFile((dir / "config.resolved.yaml").string());
    CHECK(resolved["registrar"]["type"].as<std::string>() == registrars[k]);
    CHECK(resolved["overlap_corrector"]["type"].as<std::string>() == correctors[k]);
    CHECK(resolved["dataset"]["n_samples"].as<int>() == 48);            // from the base
    CHECK(resolved["registrar"]["params"]["max_step"].as<int>() == 7);  // defaults filled in
  }

  const auto table = fdaqc::io::read_csv(out / "ablation.csv", fdaqc::io::CsvHeader::kYes);
  REQUIRE(table.rows.size() == 4);
  for (const char* column :
       {"index", "variant", "registrar.type", "overlap_corrector.type", "status", "d_fda", "d_qc",
        "flipped_faces", "iterations", "branch", "time_ms", "reason"})
    CHECK(table.column(column) >= 0);
  double d_fda[4];
  for (int k = 0; k < 4; ++k) {
    const auto& row = table.rows[static_cast<size_t>(k)].fields;
    CHECK(row[static_cast<size_t>(table.column("status"))] == "ok");
    CHECK(row[static_cast<size_t>(table.column("variant"))] == names[k]);
    REQUIRE(fdaqc::io::parse_number(row[static_cast<size_t>(table.column("d_fda"))], d_fda[k]));
    CHECK(d_fda[k] > 0.0);
    // The corrector does not touch the registration: same d_FDA with either corrector.
    if (k % 2 == 1) CHECK(d_fda[k] == d_fda[k - 1]);
  }
  CHECK_THAT(slurp(out / "ablation.md"), Contains("| 3 | shift_sparse_dp | none | ok |"));

  SECTION("--resume keeps finished variants and gives the identical table") {
    const std::string before = slurp(out / "ablation.csv");
    r = run_cli("ablate configs/experiments/ablation_tiny.yaml --resume --out '" + out.string() +
                "'");
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("4 variants, 0 failed, 4 kept"));
    CHECK(slurp(out / "ablation.csv") == before);
  }

  SECTION("--resume redoes an interrupted variant only") {
    const std::string before = without_times(out / "ablation.csv");
    // What a kill during variant 2 leaves: its folder without the done marker.
    std::filesystem::remove(out / "variants" / names[2] / "variant.json");
    std::filesystem::remove(out / "variants" / names[2] / "summary.json");
    r = run_cli("ablate configs/experiments/ablation_tiny.yaml --resume --out '" + out.string() +
                "'");
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("4 variants, 0 failed, 3 kept"));
    CHECK(std::filesystem::exists(out / "variants" / names[2] / "summary.json"));
    // The redone variant gives the same numbers (only its time may differ).
    CHECK(without_times(out / "ablation.csv") == before);
  }
}

TEST_CASE("a failing ablation variant is recorded and the others complete", "[e2e][ablate]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("ablate-fail");
  const auto config = tmp.path() / "abl.yaml";
  std::ofstream(config) << "base: "
                        << fdaqc::test::source_path("configs/experiments/tiny_map.yaml").string()
                        << "\ngrid:\n  map.target: [No_Such_Shape, Heart-1]\n";
  const auto out = tmp.path() / "out";
  auto r = run_cli("ablate '" + config.string() + "' --out '" + out.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("2 variants, 1 failed"));
  const auto table = fdaqc::io::read_csv(out / "ablation.csv", fdaqc::io::CsvHeader::kYes);
  REQUIRE(table.rows.size() == 2);
  const auto status = static_cast<size_t>(table.column("status"));
  const auto reason = static_cast<size_t>(table.column("reason"));
  CHECK(table.rows[0].fields[status] == "failed");
  CHECK_THAT(table.rows[0].fields[reason], Contains("No_Such_Shape"));
  CHECK(table.rows[1].fields[status] == "ok");
  CHECK(table.rows[1].fields[reason].empty());
  CHECK_THAT(slurp(out / "ablation.md"), Contains("**failed**"));
  CHECK(std::filesystem::exists(out / "figures/ablation.png"));
  // The failed variant's run folder says so too.
  CHECK_THAT(slurp(out / "variants/000-No_Such_Shape/provenance.json"), Contains("failed"));

  SECTION("--resume keeps the recorded failure and the table") {
    const std::string before = slurp(out / "ablation.csv");
    r = run_cli("ablate '" + config.string() + "' --resume --out '" + out.string() + "'");
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("2 variants, 1 failed, 2 kept"));
    CHECK(slurp(out / "ablation.csv") == before);
  }
}

TEST_CASE("a bad grid key stops fdaqc ablate before anything runs", "[e2e][ablate]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("ablate-bad");
  const auto config = tmp.path() / "abl.yaml";
  std::ofstream(config) << "base: "
                        << fdaqc::test::source_path("configs/experiments/tiny_map.yaml").string()
                        << "\ngrid:\n  registrar.type: [full_dp]\n  mesher.params.fscal: [1.2]\n";
  const auto out = tmp.path() / "out";
  const auto r = run_cli("ablate '" + config.string() + "' --out '" + out.string() + "'");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(config.string() + ":4:3"));
  CHECK_THAT(r.output, Contains("grid.mesher.params.fscal"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("an ablation of an analyze base tabulates the clustering scores of each variant",
          "[e2e][ablate]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("ablate-analyze");
  // Six MPEG-7 silhouettes of three classes at 32 samples: 30 ordered maps per variant.
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  {
    std::ofstream m(tmp.path() / "manifest.csv");
    m << "id,outline,label\n";
    for (const char* cls : {"Bone", "Heart", "apple"})
      for (int k = 1; k <= 2; ++k)
        m << cls << "-" << k << ","
          << (images / (std::string(cls) + "-" + std::to_string(k) + ".png")).string() << "," << cls
          << "\n";
    std::ofstream base(tmp.path() / "base.yaml");
    base << "task: analyze\ndataset: {manifest: manifest.csv, n_samples: 32}\n"
         << "analysis: {permutations: 9, figures: false}\n";
    std::ofstream abl(tmp.path() / "abl.yaml");
    abl << "base: base.yaml\ngrid:\n  clusterer:\n    - {type: gen_communities}\n"
        << "    - {type: spectral, params: {k: 3}}\n"
        << "metrics: [beta_star, n_clusters, ari, nmi, purity, pairs, failed_pairs]\n";
  }
  const auto out = tmp.path() / "out";
  const auto r = run_cli("ablate '" + (tmp.path() / "abl.yaml").string() + "' --threads 2 --out '" +
                         out.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto table = fdaqc::io::read_csv(out / "ablation.csv", fdaqc::io::CsvHeader::kYes);
  REQUIRE(table.rows.size() == 2);
  auto cell = [&](size_t row, const char* column) {
    return table.rows[row].fields[static_cast<size_t>(table.column(column))];
  };
  for (size_t k = 0; k < 2; ++k) {
    CHECK(cell(k, "status") == "ok");
    CHECK(cell(k, "pairs") == "30");
    CHECK(cell(k, "failed_pairs") == "0");
    // The table holds the variant's own scores.csv numbers.
    const auto scores = fdaqc::io::read_csv(out / "variants" / cell(k, "variant") / "scores.csv",
                                            fdaqc::io::CsvHeader::kYes);
    REQUIRE(scores.rows.size() == 1);
    for (const char* column : {"ari", "nmi", "purity", "n_clusters"}) {
      double a = 0, b = 0;
      REQUIRE(fdaqc::io::parse_number(cell(k, column), a));
      REQUIRE(fdaqc::io::parse_number(
          scores.rows[0].fields[static_cast<size_t>(scores.column(column))], b));
      CHECK(a == b);
    }
  }
  CHECK(cell(1, "n_clusters") == "3");  // spectral with fixed k = 3
}
