// End-to-end runs of the CLI on shipped data: run folders, resolved-config round trip, and
// one-line errors with a non-zero exit code.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string without_comments(const std::string& text) {
  std::stringstream in(text), out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("#", 0) != 0) out << line << "\n";
  return out.str();
}

}  // namespace

TEST_CASE("fdaqc inspect writes a run folder and the resolved config reproduces it", "[e2e]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("inspect");
  const auto first = tmp.path() / "first";
  const auto again = tmp.path() / "again";
  const auto run = run_cli("inspect data/mpeg7/manifest.csv --set dataset.n_samples=64 --out '" +
                           first.string() + "'");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  for (const char* f : {"config.resolved.yaml", "provenance.json", "run.log", "specimens.csv"})
    CHECK(std::filesystem::exists(first / f));
  CHECK(std::filesystem::exists(first / "figures" / "Bone-1.png"));
  CHECK(std::filesystem::exists(first / "figures" / "Bone-1.svg"));
  CHECK_THAT(slurp(first / "provenance.json"),
             Catch::Matchers::Contains("\"status\": \"success\""));
  const std::string resolved = slurp(first / "config.resolved.yaml");
  CHECK_THAT(resolved, Catch::Matchers::Contains("n_samples: 64"));
  CHECK_THAT(resolved, Catch::Matchers::Contains("max_step: 7"));  // plugin defaults filled in

  const auto rerun = run_cli("run '" + (first / "config.resolved.yaml").string() + "' --out '" +
                             again.string() + "'");
  INFO(rerun.output);
  REQUIRE(rerun.exit_code == 0);
  CHECK(without_comments(slurp(again / "config.resolved.yaml")) == without_comments(resolved));
  CHECK(slurp(again / "specimens.csv") == slurp(first / "specimens.csv"));
}

TEST_CASE("CLI errors are one line with a non-zero exit code", "[e2e]") {
  using Catch::Matchers::Contains;
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("errors");
  const auto bad = tmp.path() / "bad.yaml";
  std::ofstream(bad) << "task: inspect\nregistrar:\n  type: fulldp\n";
  auto r = run_cli("run '" + bad.string() + "' --out '" + (tmp.path() / "out").string() + "'");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("bad.yaml:3:9") && Contains("registrar.type") &&
                           Contains("full_dp") && Contains("shift_sparse_dp"));
  CHECK_FALSE(std::filesystem::exists(tmp.path() / "out"));  // nothing half-written

  r = run_cli("run '" + bad.string() + "' --set registrar.type=full_dp --set dataset.n_samples=x");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output,
             Contains("--set dataset.n_samples=x: dataset.n_samples: expected an integer"));

  r = run_cli("frobnicate");
  CHECK(r.exit_code != 0);
  r = run_cli("inspect data/does-not-exist.csv");
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("does-not-exist.csv"));
}

TEST_CASE("fdaqc plugins lists every family with options", "[e2e]") {
  const auto r = fdaqc::test::run_cli("plugins --json");
  REQUIRE(r.exit_code == 0);
  for (const char* family :
       {"registrar", "mesher", "beltrami_solver", "overlap_corrector", "metric", "clusterer"})
    CHECK_THAT(r.output, Catch::Matchers::Contains(std::string("\"") + family + "\""));
  CHECK_THAT(r.output, Catch::Matchers::Contains("\"full_dp\""));
}
