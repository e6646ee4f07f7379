// A trustworthy command line, through the real binary: exit codes, run folders that are not
// silently overwritten, Ctrl-C (SIGINT/SIGTERM) that stops cleanly and resumes, progress that
// counts kept pairs, relocatable run folders, and --set X.type dropping the old plugin's params.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace {

using Catch::Matchers::Contains;
using fdaqc::test::run_cli;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string q(const fs::path& p) {
  std::string quoted = "'";
  quoted += p.string();
  quoted += "'";
  return quoted;
}

/// A manifest of `n` MPEG-7 silhouettes (absolute image paths).
fs::path mpeg7_manifest(const fs::path& dir, int n) {
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  std::ofstream out(dir / "manifest.csv");
  out << "id,outline,label\n";
  const char* classes[] = {"Bone", "Heart", "apple", "bell", "fish"};
  for (int k = 0; k < n; ++k) {
    const std::string id = std::string(classes[k % 5]) + "-" + std::to_string(k / 5 + 1);
    out << id << "," << (images / (id + ".png")).string() << "," << classes[k % 5] << "\n";
  }
  return dir / "manifest.csv";
}

long lines_of(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<long>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST_CASE("usage errors exit 1 and help exits 0", "[e2e][cli_runs]") {
  auto r = run_cli("frobnicate");
  CHECK(r.exit_code == 1);
  r = run_cli("run");  // missing the config
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("config is required"));
  r = run_cli("inspect data/mpeg7/manifest.csv --no-such-option");
  CHECK(r.exit_code == 1);
  r = run_cli("run configs/examples/passiflora_morph.yaml --threads -3");
  CHECK(r.exit_code == 1);
  r = run_cli("--help");
  CHECK(r.exit_code == 0);
  r = run_cli("export-outlines --help");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("Momocs"));
}

TEST_CASE("a non-empty run folder is refused without --resume or --force", "[e2e][cli_runs]") {
  fdaqc::test::TempDir tmp("refuse");
  const auto manifest = mpeg7_manifest(tmp.path(), 2);
  const auto out = tmp.path() / "run";
  const std::string cmd = "inspect " + q(manifest) + " --set inspect.figures=false --out " + q(out);
  REQUIRE(run_cli(cmd).exit_code == 0);
  std::ofstream(out / "stale-result.csv") << "from before\n";
  auto r = run_cli(cmd);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("the run folder is not empty") && Contains("--resume") &&
                           Contains("--force"));
  CHECK(fs::exists(out / "stale-result.csv"));  // untouched
  r = run_cli(cmd + " --force");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_FALSE(fs::exists(out / "stale-result.csv"));  // the earlier run was replaced
  CHECK(fs::exists(out / "specimens.csv"));
  // A folder that is not a run folder is never emptied, even with --force.
  const auto mine = tmp.path() / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "thesis.tex") << "precious\n";
  r = run_cli("inspect " + q(manifest) + " --out " + q(mine) + " --force");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("not an fdaqc run folder"));
  CHECK(fs::exists(mine / "thesis.tex"));
  // The pair commands refuse too.
  r = run_cli("map " + q(manifest) + "#Bone-1 " + q(manifest) + "#Heart-1 --out " + q(mine));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("not empty"));
}

TEST_CASE("SIGINT stops an analysis cleanly and --resume finishes it", "[e2e][cli_runs]") {
  fdaqc::test::TempDir tmp("sigint");
  // 56 ordered pairs at 100 samples, ≈ 0.4 s of maps: the signal, sent once 3 pairs are
  // journalled, must arrive while pairs are left even when the machine is busy (with 30 pairs
  // at 64 samples, 0.1 s, a loaded machine let the run finish first).
  const auto manifest = mpeg7_manifest(tmp.path(), 8);
  {
    std::ofstream cfg(tmp.path() / "run.yaml");
    cfg << "task: analyze\ndataset: {manifest: " << manifest.string() << ", n_samples: 100}\n"
        << "analysis: {permutations: 0, figures: false, nested_loo: false}\n";
  }
  const auto out = tmp.path() / "run";
  const auto journal = out / "pairs.journal.jsonl";
  // Start the run in the background, wait for a few journalled pairs, send SIGINT.
  std::ostringstream script;
  script << "set -m; " << FDAQC_CLI << " analyze " << q(tmp.path() / "run.yaml")
         << " --threads 1 --out " << q(out) << " > " << q(tmp.path() / "stdout") << " 2> "
         << q(tmp.path() / "stderr") << " & pid=$!; "
         << "for i in $(seq 1 1200); do n=$(cat " << q(journal)
         << " 2>/dev/null | wc -l); [ \"$n\" -ge 4 ] && break; sleep 0.05; done; "
         << "kill -INT $pid; wait $pid; echo $? > " << q(tmp.path() / "rc");
  {
    std::ofstream sh(tmp.path() / "interrupt.sh");
    sh << script.str() << "\n";
  }
  const std::string command = "bash " + q(tmp.path() / "interrupt.sh");
  REQUIRE(std::system(command.c_str()) == 0);
  const std::string err = slurp(tmp.path() / "stderr");
  INFO(err);
  CHECK(std::stoi(slurp(tmp.path() / "rc")) == 130);
  CHECK_THAT(err, Contains("interrupted by SIGINT after") && Contains("of 56 pairs") &&
                      Contains("--resume"));
  CHECK_THAT(slurp(out / "provenance.json"), Contains("\"status\": \"interrupted\""));
  CHECK_THAT(slurp(out / "run.log"),
             Contains("interrupted by SIGINT") && Contains("run finished: interrupted"));
  const long kept = lines_of(journal) - 1;  // minus the header
  CHECK(kept >= 3);
  CHECK(kept < 56);
  CHECK_FALSE(fs::exists(out / "pairs.csv"));  // no results from half a run

  // Resuming computes only the rest, and the progress ends at 56/56 counting the kept pairs.
  const auto r =
      run_cli("analyze " + q(tmp.path() / "run.yaml") + " --threads 2 --resume --out " + q(out));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("pairs: 56/56 (100%), " + std::to_string(kept) + " kept"));
  CHECK(lines_of(out / "pairs.csv") == 57);
  CHECK_THAT(slurp(out / "provenance.json"), Contains("\"status\": \"success\""));
}

TEST_CASE("run folders are relocatable: config.resolved.yaml paths are relative",
          "[e2e][cli_runs]") {
  fdaqc::test::TempDir tmp("relocate");
  const auto before = tmp.path() / "before";
  fs::create_directories(before / "data");
  for (const char* f : {"Bone-1.png", "Heart-1.png"})
    fs::copy_file(fdaqc::test::source_path("data/mpeg7/images") / f, before / "data" / f);
  std::ofstream(before / "data" / "manifest.csv")
      << "id,outline,label\nBone-1,Bone-1.png,Bone\nHeart-1,Heart-1.png,Heart\n";
  auto r = run_cli("inspect " + q(before / "data" / "manifest.csv") +
                   " --set inspect.figures=false --out " + q(before / "run"));
  REQUIRE(r.exit_code == 0);
  const std::string resolved = slurp(before / "run" / "config.resolved.yaml");
  CHECK_THAT(resolved, Contains("manifest: ../data/manifest.csv"));
  CHECK_THAT(slurp(before / "run" / "provenance.json"),
             Contains("\"dataset.manifest\": \"" + (before / "data" / "manifest.csv").string()));
  // Move the data and the run folder together: the resolved config still runs.
  const auto after = tmp.path() / "after";
  fs::rename(before, after);
  r = run_cli("run " + q(after / "run" / "config.resolved.yaml") + " --out " + q(after / "again"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(slurp(after / "again" / "specimens.csv").size() > 0);
}

TEST_CASE("a plugin type changed with --set drops the old plugin's params", "[e2e][cli_runs]") {
  fdaqc::test::TempDir tmp("settype");
  const auto manifest = mpeg7_manifest(tmp.path(), 2);
  auto r = run_cli("inspect " + q(manifest) + " --set inspect.figures=false --out " +
                   q(tmp.path() / "a"));
  REQUIRE(r.exit_code == 0);
  const auto resolved = tmp.path() / "a" / "config.resolved.yaml";
  REQUIRE_THAT(slurp(resolved), Contains("max_sweeps"));  // gen_communities' params
  // The resolved config names every param of gen_communities; spectral has none of them.
  r = run_cli("run " + q(resolved) + " --set clusterer.type=spectral --out " + q(tmp.path() / "b"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string b = slurp(tmp.path() / "b" / "config.resolved.yaml");
  CHECK_THAT(b, Contains("type: spectral"));
  CHECK_THAT(b, !Contains("max_sweeps"));
  // A param set on the command line is kept, before or after the type.
  r = run_cli("run " + q(resolved) + " --set clusterer.params.k=3 --set clusterer.type=spectral" +
              " --out " + q(tmp.path() / "c"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(slurp(tmp.path() / "c" / "config.resolved.yaml"), Contains("k: 3"));
  // Setting the same type keeps the params.
  r = run_cli("run " + q(resolved) + " --set clusterer.type=gen_communities --out " +
              q(tmp.path() / "d"));
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(slurp(tmp.path() / "d" / "config.resolved.yaml"), Contains("max_sweeps"));
}
