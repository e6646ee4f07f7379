// `fdaqc template` and `task: template` end to end on 9 shipped Kew leaves (3 species × 3).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

// 3 leaves of each of 3 species, with absolute image paths.
fs::path small_manifest(const fs::path& dir) {
  const fs::path src = fdaqc::test::source_path("data/kew_leaves/manifest.csv");
  std::ifstream in(src);
  std::string header, line;
  std::getline(in, header);
  std::ostringstream out;
  out << header << "\n";
  int kept = 0;
  for (int row = 0; std::getline(in, line); ++row) {
    // Rows 0-3 Acer palmatum, 4-7 Acer rubrum, 8-11 Betula: the first three of each.
    if (row >= 12 || row % 4 == 3) continue;
    const size_t a = line.find(','), b = line.find(',', a + 1);
    out << line.substr(0, a + 1) << (src.parent_path() / line.substr(a + 1, b - a - 1)).string()
        << line.substr(b) << "\n";
    ++kept;
  }
  REQUIRE(kept == 9);
  fs::create_directories(dir);
  std::ofstream(dir / "manifest.csv") << out.str();
  return dir / "manifest.csv";
}

}  // namespace

TEST_CASE("fdaqc template writes the mean, the maps, the morphospace and the figures",
          "[e2e][template][cli]") {
  fdaqc::test::TempDir dir("template-cli");
  const fs::path manifest = small_manifest(dir.path() / "input");
  const fs::path out = dir.path() / "run";
  const auto r = fdaqc::test::run_cli(
      "template configs/examples/kew_leaves_template.yaml --threads 2 --set dataset.n_samples=100 "
      "--set template.groups=[] --set template.permutations=99 --set dataset.manifest=" +
      manifest.string() + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"mean_outline.csv",
                        "karcher.csv",
                        "karcher_state.csv",
                        "template_mesh.ply",
                        "specimens.csv",
                        "mu.csv",
                        "scores.csv",
                        "scores_boundary.csv",
                        "scores_interior.csv",
                        "variance.csv",
                        "loadings_joint.csv",
                        "d_template.csv",
                        "statistics.csv",
                        "group_means.csv",
                        "group_morph/summary.json",
                        "figures/mean_shape.png",
                        "figures/morphospace.png",
                        "figures/pc_deformations.png",
                        "figures/group_growth.png",
                        "summary.json",
                        "provenance.json",
                        "config.resolved.yaml"})
    CHECK(fs::exists(out / f));
  std::ifstream sj(out / "summary.json");
  const auto j = nlohmann::json::parse(sj);
  CHECK(j["specimens"] == 9);
  CHECK(j["karcher"]["status"] != "max_iterations");
  // The mean outline has one row per boundary sample.
  std::ifstream mo(out / "mean_outline.csv");
  std::string line;
  int rows = -1;
  while (std::getline(mo, line)) ++rows;
  CHECK(rows == 100);
  // 9 specimens: at most 8 components, and the ratios of a PCA sum to at most 1.
  double sum = 0.0;
  for (double x : j["variance_ratio"]["joint"]) sum += x;
  CHECK(sum <= 1.0 + 1e-9);
  CHECK(j["variance_ratio"]["joint"].size() <= 8);
}

TEST_CASE("fdaqc template refuses a group label no specimen has", "[e2e][template][cli]") {
  fdaqc::test::TempDir dir("template-cli");
  const fs::path manifest = small_manifest(dir.path() / "input");
  const auto r = fdaqc::test::run_cli(
      "template configs/examples/kew_leaves_template.yaml --set template.groups=[A,Nope] "
      "--set dataset.manifest=" +
      manifest.string() + " --out " + (dir.path() / "run").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("template.groups: no specimen has the label 'A'"));
}

TEST_CASE("fdaqc template names a comparison matrix it cannot open before any work",
          "[e2e][template][cli]") {
  fdaqc::test::TempDir dir("template-cli");
  // A manifest whose images do not exist either: the error must be the matrix's, which is
  // checked before the outlines are loaded (else the missing image would be reported).
  fs::create_directories(dir.path() / "input");
  std::ofstream(dir.path() / "input" / "manifest.csv")
      << "id,outline,label\na,a.png,A\nb,b.png,A\nc,c.png,B\n";
  const fs::path missing = dir.path() / "no-such-matrix.csv";
  const fs::path out = dir.path() / "run";
  const auto r = fdaqc::test::run_cli(
      "template configs/examples/kew_leaves_template.yaml --set template.compare=" +
      missing.string() + " --set dataset.manifest=" +
      (dir.path() / "input" / "manifest.csv").string() + " --out " + out.string());
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("template.compare: cannot open matrix file '" +
                                       missing.string() + "'"));
  CHECK_THAT(r.output, !Catch::Contains("a.png"));
  CHECK_FALSE(fs::exists(out / "template_maps.journal.jsonl"));
  CHECK_FALSE(fs::exists(out / "mean_outline.csv"));
}

namespace {

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// specimens.csv without its last column, map_ms (a timing: a recomputed map takes another time).
std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

}  // namespace

TEST_CASE("fdaqc template --resume reuses the journalled maps and writes the same files",
          "[e2e][template][cli]") {
  fdaqc::test::TempDir dir("template-resume");
  const fs::path manifest = small_manifest(dir.path() / "input");
  const fs::path out = dir.path() / "run";
  const std::string args =
      "template configs/examples/kew_leaves_template.yaml --threads 2 --set dataset.n_samples=100 "
      "--set template.groups=[] --set template.permutations=99 --set template.figures=false "
      "--set dataset.manifest=" +
      manifest.string() + " --out " + out.string();
  const auto full = fdaqc::test::run_cli(args);
  INFO(full.output);
  REQUIRE(full.exit_code == 0);
  const std::vector<std::string> outputs = {
      "karcher.csv",  "mean_outline.csv", "specimens.csv",  "mu.csv",         "scores.csv",
      "variance.csv", "d_template.csv",   "statistics.csv", "group_means.csv"};
  std::map<std::string, std::string> before;
  for (const std::string& f : outputs) before[f] = file_text(out / f);
  // A run stopped after 4 of the 9 maps: the journal keeps its header and 4 records (the last
  // one torn, as a killed run leaves it), the outputs after the maps do not exist yet.
  const fs::path journal = out / "template_maps.journal.jsonl";
  {
    std::istringstream in(file_text(journal));
    std::string line, kept;
    for (int k = 0; k < 5 && std::getline(in, line); ++k) kept += line + "\n";
    REQUIRE(std::getline(in, line));
    kept += line.substr(0, line.size() / 2);  // torn
    std::ofstream(journal, std::ios::binary | std::ios::trunc) << kept;
  }
  for (const std::string& f : outputs)
    if (f != "karcher.csv") fs::remove(out / f);
  const auto resumed = fdaqc::test::run_cli(args + " --resume");
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(file_text(out / "run.log"), Catch::Contains("4 of 9 template maps taken from"));
  for (const std::string& f : outputs) {
    INFO(f);
    if (f == "specimens.csv")
      CHECK(without_timing(file_text(out / f)) == without_timing(before[f]));
    else
      CHECK(file_text(out / f) == before[f]);
  }
  const std::string resumed_specimens = file_text(out / "specimens.csv");
  // A resume with a config that changes the mean is refused, naming the key, before the folder
  // is touched.
  const auto changed = fdaqc::test::run_cli(args + " --resume --set template.tolerance=0.01");
  CHECK(changed.exit_code != 0);
  CHECK_THAT(changed.output, Catch::Contains("template.tolerance"));
  CHECK(file_text(out / "specimens.csv") == resumed_specimens);
}

TEST_CASE("fdaqc template stopped by SIGINT inside the Karcher mean resumes to the same files",
          "[e2e][template][cli][slow]") {
  // All 48 Kew leaves at 100 samples: a Karcher round takes ≈ 0.3–0.5 s, so the signal, sent
  // once the first round is checkpointed (karcher.csv has its header and one row), arrives while
  // the next round runs; the run stops after that round, inside the mean.
  fdaqc::test::TempDir dir("template-karcher-sigint");
  const std::string common =
      "template " + fdaqc::test::source_path("configs/examples/kew_leaves_template.yaml").string() +
      " --threads 2 --set dataset.n_samples=100 --set template.groups=[] "
      "--set template.permutations=0 --set template.figures=false --out ";
  const fs::path full = dir.path() / "full", cut = dir.path() / "cut";
  const auto r = fdaqc::test::run_cli(common + full.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ostringstream script;
  script << "set -m; " << FDAQC_CLI << " " << common << "'" << cut.string() << "' > '"
         << (dir.path() / "stdout").string() << "' 2> '" << (dir.path() / "stderr").string()
         << "' & pid=$!; "
         << "for i in $(seq 1 2400); do n=$(cat '" << (cut / "karcher.csv").string()
         << "' 2>/dev/null | wc -l); [ \"$n\" -ge 2 ] && break; sleep 0.02; done; "
         << "kill -INT $pid; wait $pid; echo $? > '" << (dir.path() / "rc").string() << "'";
  std::ofstream(dir.path() / "interrupt.sh") << script.str() << "\n";
  REQUIRE(std::system(("bash '" + (dir.path() / "interrupt.sh").string() + "'").c_str()) == 0);
  const std::string err = file_text(dir.path() / "stderr");
  INFO(err);
  CHECK(std::stoi(file_text(dir.path() / "rc")) == 130);
  CHECK_THAT(
      err, Catch::Contains("stopped during the Karcher mean after") && Catch::Contains("--resume"));
  CHECK(fs::exists(cut / "karcher_state.csv"));
  CHECK_FALSE(fs::exists(cut / "mean_outline.csv"));  // no results from half a run
  const auto resumed = fdaqc::test::run_cli(common + cut.string() + " --resume");
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(file_text(cut / "run.log"),
             Catch::Contains("resume: the Karcher mean continues from karcher_state.csv"));
  for (const char* f : {"karcher.csv", "mean_outline.csv", "mu.csv", "scores.csv", "variance.csv",
                        "d_template.csv", "statistics.csv"}) {
    INFO(f);
    CHECK(file_text(cut / f) == file_text(full / f));
  }
  CHECK(without_timing(file_text(cut / "specimens.csv")) ==
        without_timing(file_text(full / "specimens.csv")));
}
