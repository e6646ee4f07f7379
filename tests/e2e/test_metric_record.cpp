// A metric plugin is a named entry of every result record (docs/extending.md): the example
// metric `area_change` (plugins/metrics/area_change.h, one file plus one registration line) is
// printed by `fdaqc map --json`, gets its matrices in an analysis and can be fused into D(β)
// there, and is a column of an ablation — with the same value everywhere.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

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

// tiny_map.yaml (two MPEG-7 silhouettes at 48 samples) with the area_change metric.
std::filesystem::path map_config(const std::filesystem::path& dir) {
  std::ofstream out(dir / "map.yaml");
  out << "task: map\n"
      << "dataset: {manifest: " << fdaqc::test::source_path("data/mpeg7/manifest.csv").string()
      << ", n_samples: 48}\n"
      << "map: {source: apple-1, target: Heart-1, figures: false, meshes: false}\n"
      << "metrics: [{type: area_change, params: {reduce: faces}}]\n";
  return dir / "map.yaml";
}

}  // namespace

TEST_CASE("a metric plugin is shown, fused and ablated by name", "[e2e][metric]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("metric_record");
  const auto config = map_config(tmp.path());

  // fdaqc map --json prints every metric of the run under its name.
  const std::string manifest = fdaqc::test::source_path("data/mpeg7/manifest.csv").string();
  auto r = run_cli("map '" + manifest + "#apple-1' '" + manifest + "#Heart-1' --config '" +
                   config.string() + "' --out '" + (tmp.path() / "map").string() + "' --json");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto json_start = r.output.find('{');
  REQUIRE(json_start != std::string::npos);
  const auto j =
      nlohmann::json::parse(r.output.substr(json_start, r.output.rfind('}') - json_start + 1));
  REQUIRE(j.contains("area_change"));
  const double area_change = j.at("area_change").get<double>();
  CHECK(area_change > 0.0);
  CHECK(j.contains("d_fda"));
  CHECK(j.contains("d_qc"));

  // An ablation tabulates it as a column, with the value the map printed.
  {
    std::ofstream a(tmp.path() / "ablation.yaml");
    a << "base: map.yaml\ngrid:\n  overlap_corrector.type: [laplacian_smooth, none]\n"
      << "metrics: [d_qc, area_change, flipped_faces]\nplot: {metric: area_change}\n";
  }
  r = run_cli("ablate '" + (tmp.path() / "ablation.yaml").string() + "' --threads 1 --out '" +
              (tmp.path() / "abl").string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto table =
      fdaqc::io::read_csv(tmp.path() / "abl/ablation.csv", fdaqc::io::CsvHeader::kYes);
  const int column = table.column("area_change");
  REQUIRE(column >= 0);
  REQUIRE(!table.rows.empty());
  double tabulated = 0.0;
  REQUIRE(
      fdaqc::io::parse_number(table.rows.front().fields[static_cast<size_t>(column)], tabulated));
  CHECK(tabulated == area_change);
}

TEST_CASE("analysis.fuse combines any two metrics of the run", "[e2e][metric][analyze]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("metric_fuse");
  {
    std::ofstream m(tmp.path() / "manifest.csv");
    m << "id,outline,label\n";
    for (const char* cls : {"Bone", "apple"})
      for (int k = 1; k <= 2; ++k)
        m << cls << "-" << k << ","
          << fdaqc::test::source_path("data/mpeg7/images/" + std::string(cls) + "-" +
                                      std::to_string(k) + ".png")
                 .string()
          << "," << cls << "\n";
    std::ofstream c(tmp.path() / "run.yaml");
    c << "task: analyze\ndataset: {manifest: " << (tmp.path() / "manifest.csv").string()
      << ", n_samples: 48}\nmetrics: [{type: area_change}]\n"
      << "analysis: {permutations: 0, figures: false, fuse: {interior: area_change}}\n";
  }
  const auto out = tmp.path() / "out";
  auto r = run_cli("analyze '" + (tmp.path() / "run.yaml").string() + "' --threads 2 --out '" +
                   out.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"area_change_directed.csv", "area_change.csv", "area_change_normalised.csv",
                        "d_fda_normalised.csv", "d_qc.csv"})
    CHECK(std::filesystem::exists(out / "matrices" / f));
  CHECK_FALSE(std::filesystem::exists(out / "matrices/d_qc_normalised.csv"));
  // β = 0 is the interior term alone: D(0) is the normalised area_change matrix, so the sweep's
  // first row clusters that matrix. The pair table has one column per metric.
  CHECK_THAT(slurp(out / "pairs.csv"), Contains(",d_fda,d_qc,area_change,"));

  // A fuse name that is not a metric of the run is a configuration error naming the key.
  {
    std::ofstream c(tmp.path() / "bad.yaml");
    c << "task: analyze\ndataset: {manifest: " << (tmp.path() / "manifest.csv").string()
      << "}\nanalysis: {fuse: {interior: teichmuller_sup}}\n";
  }
  r = run_cli("analyze '" + (tmp.path() / "bad.yaml").string() + "' --out '" +
              (tmp.path() / "bad").string() + "'");
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("analysis.fuse.interior") && Contains("teichmuller_sup") &&
                           Contains("d_fda, d_qc"));
}
