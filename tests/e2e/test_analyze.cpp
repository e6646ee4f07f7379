// The analyze task end to end on a small shipped collection: the run folder holds every table
// and figure; a run killed half-way and resumed, and two shards merged, give byte-identical
// matrices.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Six MPEG-7 silhouettes of three classes, absolute paths so the manifest can live anywhere.
std::filesystem::path small_manifest(const std::filesystem::path& dir) {
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  std::ofstream out(dir / "manifest.csv");
  out << "id,outline,label\n";
  for (const char* cls : {"Bone", "Heart", "apple"})
    for (int k = 1; k <= 2; ++k)
      out << cls << "-" << k << ","
          << (images / (std::string(cls) + "-" + std::to_string(k) + ".png")).string() << "," << cls
          << "\n";
  return dir / "manifest.csv";
}

std::filesystem::path write_config(const std::filesystem::path& dir) {
  const auto manifest = small_manifest(dir);
  std::ofstream out(dir / "run.yaml");
  out << "task: analyze\ndataset: {manifest: " << manifest.string() << ", n_samples: 64}\n"
      << "mesher: {type: distmesh, params: {}}\nanalysis: {permutations: 99, figures: true}\n";
  return dir / "run.yaml";
}

const char* kMatrices[] = {"d_fda_directed.csv", "d_qc_directed.csv", "d_fda.csv", "d_qc.csv",
                           "d_combined_best_beta.csv"};

}  // namespace

TEST_CASE("analyze writes matrices, sweep, clusters, PERMANOVA, MDS; resume and shards agree",
          "[e2e][analyze]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("analyze");
  const auto config = write_config(tmp.path());
  const auto full = tmp.path() / "full";
  auto r = run_cli("analyze '" + config.string() + "' --threads 2 --out '" + full.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* f :
       {"pairs.csv", "beta_sweep.csv", "clusters.csv", "scores.csv", "permanova.csv", "mds.csv",
        "figures/beta_sweep.png", "figures/mds.png", "figures/mds.svg"})
    CHECK(std::filesystem::exists(full / f));
  // 6 specimens: 30 ordered pairs, header + 30 lines; the sweep has 101 β values.
  const std::string pairs = slurp(full / "pairs.csv");
  CHECK(std::count(pairs.begin(), pairs.end(), '\n') == 31);
  const std::string sweep = slurp(full / "beta_sweep.csv");
  CHECK(std::count(sweep.begin(), sweep.end(), '\n') == 102);

  SECTION("one thread gives the same matrices as two") {
    const auto one = tmp.path() / "one";
    r = run_cli("analyze '" + config.string() + "' --threads 1 --out '" + one.string() + "'");
    REQUIRE(r.exit_code == 0);
    for (const char* m : kMatrices)
      CHECK(slurp(one / "matrices" / m) == slurp(full / "matrices" / m));
  }

  SECTION("a run killed half-way resumes to byte-identical matrices") {
    const auto killed = tmp.path() / "killed";
    std::filesystem::create_directories(killed);
    // What a kill leaves: the header, the first half of the records and a partly written line.
    std::stringstream journal(slurp(full / "pairs.journal.jsonl"));
    std::ofstream out(killed / "pairs.journal.jsonl");
    std::string line;
    for (int k = 0; k < 16 && std::getline(journal, line); ++k) out << line << "\n";
    std::getline(journal, line);
    out << line.substr(0, line.size() / 2);
    out.close();
    r = run_cli("analyze '" + config.string() + "' --resume --out '" + killed.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(slurp(killed / "run.log"), Catch::Matchers::Contains("15 from the journal"));
    for (const char* m : kMatrices)
      CHECK(slurp(killed / "matrices" / m) == slurp(full / "matrices" / m));
  }

  SECTION("two shards merged equal one run") {
    const auto s0 = tmp.path() / "s0", s1 = tmp.path() / "s1", merged = tmp.path() / "merged";
    REQUIRE(run_cli("analyze '" + config.string() + "' --shard 0/2 --out '" + s0.string() + "'")
                .exit_code == 0);
    CHECK_FALSE(std::filesystem::exists(s0 / "matrices"));
    auto partial = run_cli("merge '" + config.string() + "' '" + s0.string() + "' --out '" +
                           (tmp.path() / "partial").string() + "'");
    CHECK(partial.exit_code == 1);
    CHECK_THAT(partial.output, Catch::Matchers::Contains("15 of 30 pairs"));
    REQUIRE(run_cli("analyze '" + config.string() + "' --shard 1/2 --out '" + s1.string() + "'")
                .exit_code == 0);
    r = run_cli("merge '" + config.string() + "' '" + s0.string() + "' '" + s1.string() +
                "' --out '" + merged.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    for (const char* m : kMatrices)
      CHECK(slurp(merged / "matrices" / m) == slurp(full / "matrices" / m));
  }
}
