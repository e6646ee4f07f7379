// `fdaqc run` on a config with `task: map` (configs/experiments/*mapping*.yaml): the pair named
// by manifest ids is mapped and the run folder holds what `fdaqc map` writes.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  nlohmann::json j;
  in >> j;
  return j;
}

}  // namespace

TEST_CASE("fdaqc run maps the pair a map config names", "[e2e][map]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("run-map");
  SECTION("a shape onto itself: d_FDA = 0, d_QC = 0, every output written") {
    const auto out = tmp.path() / "self";
    const auto r = run_cli(
        "run configs/experiments/tiny_map.yaml --set map.target=apple-1 --set map.figures=true "
        "--set map.meshes=true --out '" +
        out.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    for (const char* f :
         {"summary.json", "mu.csv", "correspondence.csv", "corrector_log.csv", "source_mesh.ply",
          "mapped_mesh.ply", "source_mesh.obj", "mapped_mesh.obj", "figures/map.png",
          "figures/correspondence.png", "config.resolved.yaml", "provenance.json"})
      CHECK(std::filesystem::exists(out / f));
    const auto j = read_json(out / "summary.json");
    CHECK(j["source"] == "apple-1");
    CHECK(j["target"] == "apple-1");
    CHECK(j["d_fda"].get<double>() < 1e-6);
    CHECK(j["d_qc"].get<double>() < 1e-6);
    CHECK(j["flipped_faces"] == 0);
    CHECK(j["bijective"] == true);
  }
  SECTION(
      "the resolved config names the pair by manifest#id (relative to the run folder) and "
      "reproduces the run") {
    const auto first = tmp.path() / "first";
    auto r = run_cli("run configs/experiments/tiny_map.yaml --out '" + first.string() + "'");
    REQUIRE(r.exit_code == 0);
    const auto again = tmp.path() / "again";
    r = run_cli("run '" + (first / "config.resolved.yaml").string() + "' --out '" + again.string() +
                "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto a = read_json(first / "summary.json");
    const auto b = read_json(again / "summary.json");
    CHECK(a["d_fda"] == b["d_fda"]);
    CHECK(a["d_qc"] == b["d_qc"]);
    CHECK(a["target"] == "Heart-1");
  }
  SECTION("a relative manifest given with --set is read from the current folder") {
    // The command runs in the source folder; configs/experiments/data/... does not exist, so
    // reading the path against the config file's folder would fail.
    const auto out = tmp.path() / "cwd";
    const auto r = run_cli(
        "run configs/experiments/tiny_map.yaml --set dataset.manifest=data/mpeg7/manifest.csv "
        "--out '" +
        out.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(read_json(out / "summary.json")["target"] == "Heart-1");
  }
  SECTION("an unknown specimen id is a one-line error naming it") {
    const auto r = run_cli(
        "run configs/experiments/tiny_map.yaml --set map.target=No_Such_Shape "
        "--out '" +
        (tmp.path() / "bad").string() + "'");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Matchers::Contains("No_Such_Shape"));
  }
  SECTION("a map config without its pair fails before a run folder exists") {
    std::ofstream(tmp.path() / "empty.yaml") << "task: map\n";
    const auto r = run_cli("run '" + (tmp.path() / "empty.yaml").string() + "' --out '" +
                           (tmp.path() / "none").string() + "'");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Matchers::Contains("map.source is not set"));
    CHECK_FALSE(std::filesystem::exists(tmp.path() / "none"));
  }
}
