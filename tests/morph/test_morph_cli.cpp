// `fdaqc morph` and `task: morph` end to end on the shipped Passiflora leaves.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE(in);
  return nlohmann::json::parse(in);
}

const std::string kManifest = "data/passiflora/manifest_vines.csv";

}  // namespace

TEST_CASE("fdaqc morph writes meshes, fields, figures and a summary", "[e2e][morph][cli]") {
  fdaqc::test::TempDir dir("morph-cli");
  const fs::path out = dir.path() / "run";
  const auto r = fdaqc::test::run_cli("morph " + kManifest + "#Pedu1_6_1 " + kManifest +
                                      "#Pedu1_4_1 --steps 3 --set dataset.n_samples=100 --out " +
                                      out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* f :
       {"meshes/tau_00.ply", "meshes/tau_03.ply", "frames.csv", "transitions.csv",
        "growth_fields.csv", "boundaries.csv", "mu.csv", "figures/morph_sequence.png",
        "figures/morph_sequence.svg", "figures/growth_maps.png", "figures/correspondence.png",
        "summary.json", "config.resolved.yaml", "provenance.json"})
    CHECK(fs::exists(out / f));
  CHECK_FALSE(fs::exists(out / "meshes/tau_04.ply"));
  const auto j = read_json(out / "summary.json");
  CHECK(j["steps"] == 3);
  CHECK(j["frames"].size() == 4);
  CHECK(j["transitions"].size() == 3);
  CHECK(j["source"] == "Pedu1_6_1");
  CHECK(j["status"] == "success");
  // The PLY carries the growth fields per face.
  std::ifstream ply(out / "meshes/tau_02.ply");
  std::string text((std::istreambuf_iterator<char>(ply)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("property double area_change") &&
                       Catch::Contains("property double rotation_change"));
}

TEST_CASE("fdaqc morph refuses bad input with a clear message", "[e2e][morph][cli]") {
  fdaqc::test::TempDir dir("morph-cli");
  const std::string pair = kManifest + "#Pedu1_6_1 " + kManifest + "#Pedu1_4_1";
  auto r =
      fdaqc::test::run_cli("morph " + pair + " --steps 0 --out " + (dir.path() / "a").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output,
             Catch::Contains("--steps: the number of morph steps must be at least 1, got 0"));
  r = fdaqc::test::run_cli("morph " + kManifest + "#nope " + kManifest + "#Pedu1_4_1 --out " +
                           (dir.path() / "b").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("no specimen with id 'nope'"));
  // A run config: a series needs at least two leaves, ids must exist.
  const fs::path config = dir.path() / "m.yaml";
  std::ofstream(config) << "task: morph\ndataset: {manifest: "
                        << fdaqc::test::source_path(kManifest).string()
                        << "}\nmorph: {series: [Pedu1_6_1]}\n";
  r = fdaqc::test::run_cli("run " + config.string() + " --out " + (dir.path() / "c").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("morph.series: needs at least 2 specimen ids, got 1"));
  r = fdaqc::test::run_cli("run " + config.string() + " --set morph.series=[Pedu1_6_1,Pedu1_0_1]" +
                           " --out " + (dir.path() / "d").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("no specimen with id 'Pedu1_0_1' (morph.series[1])"));
  r = fdaqc::test::run_cli("run " + config.string() + " --set morph.steps=0 --out " +
                           (dir.path() / "e").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("morph.steps"));
}

TEST_CASE("the Passiflora morph config runs the heteroblastic series", "[e2e][morph][cli][data]") {
  fdaqc::test::TempDir dir("morph-run");
  const fs::path out = dir.path() / "run";
  const auto r = fdaqc::test::run_cli("run configs/examples/passiflora_morph.yaml --out " +
                                      out.string() + " --set morph.figures=false");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  REQUIRE(fs::exists(out / "series.csv"));
  std::ifstream in(out / "series.csv");
  std::string line;
  int rows = -1;
  while (std::getline(in, line)) {
    if (rows >= 0) CHECK_THAT(line, Catch::Contains(",true,success"));
    ++rows;
  }
  CHECK(rows >= 1);
}
