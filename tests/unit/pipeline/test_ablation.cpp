// The ablation grid (pipeline/ablation.h): expansion into the cartesian product with the right
// resolved configs, and schema errors that name the file, line and key.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <set>

#include "fdaqc/core/errors.h"
#include "fdaqc/pipeline/ablation.h"
#include "fdaqc/pipeline/resolve.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

namespace {

using Catch::Matchers::Contains;

// A map base config on two small outline CSV files (an ellipse and a three-lobed curve).
struct Base {
  fdaqc::test::TempDir dir{"ablation-unit"};
  Base() {
    for (const char* name : {"ellipse", "lobes"}) {
      std::ofstream out(dir.path() / (std::string(name) + ".csv"));
      out << "x,y\n";
      for (int i = 0; i < 64; ++i) {
        const double t = 2.0 * M_PI * i / 64;
        const double r = std::string(name) == "lobes" ? 1.0 + 0.3 * std::cos(3 * t) : 1.0;
        out << 2.0 * r * std::cos(t) << "," << r * std::sin(t) << "\n";
      }
    }
    std::ofstream out(dir.path() / "base.yaml");
    out << "task: map\n"
        << "dataset: {n_samples: 32}\n"
        << "map: {source: ellipse.csv, target: lobes.csv, figures: false, meshes: false}\n"
        << "overlap_corrector: {type: none}\n";
  }
  fdaqc::AblationConfig parse(const std::string& text) const {
    return fdaqc::parse_ablation_config(text, "abl.yaml", dir.path().string(),
                                        fdaqc::builtin_registries());
  }
};

std::string error_of(const Base& base, const std::string& text) {
  try {
    base.parse(text);
  } catch (const fdaqc::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("the grid expands to the cartesian product, first axis slowest", "[ablation]") {
  Base base;
  const auto c = base.parse(
      "base: base.yaml\n"
      "set: [dataset.n_samples=40]\n"
      "grid:\n"
      "  registrar.type: [full_dp, shift_sparse_dp]\n"
      "  registrar.params.max_step: [4, 7, 10]\n");
  CHECK(c.task == "map");
  CHECK(c.metrics == fdaqc::default_ablation_metrics("map"));
  CHECK(c.plot_metric == "d_qc");
  REQUIRE(c.axes.size() == 2);
  const auto variants = fdaqc::expand_grid(c);
  REQUIRE(variants.size() == 6);
  const char* registrars[] = {"full_dp",         "full_dp",         "full_dp",
                              "shift_sparse_dp", "shift_sparse_dp", "shift_sparse_dp"};
  const int steps[] = {4, 7, 10, 4, 7, 10};
  for (size_t k = 0; k < variants.size(); ++k) {
    const auto& v = variants[k];
    CHECK(v.index == static_cast<int>(k));
    CHECK(v.choice == std::vector<int>{static_cast<int>(k) / 3, static_cast<int>(k) % 3});
    const auto loaded = fdaqc::variant_config(c, v);
    CHECK(loaded.config.registrar.type == registrars[k]);
    CHECK(loaded.config.dataset.n_samples == 40);  // `set` applies to every variant
    const auto pipeline = fdaqc::resolve_pipeline(loaded, fdaqc::builtin_registries());
    CHECK(pipeline.resolved["registrar"]["params"]["max_step"].as<int>() == steps[k]);
    CHECK(pipeline.resolved["overlap_corrector"]["type"].as<std::string>() == "none");  // base
  }
  CHECK(variants[0].name == "000-full_dp-4");
  CHECK(variants[5].name == "005-shift_sparse_dp-10");
  // Names are unique, so every variant has its own folder.
  std::set<std::string> names;
  for (const auto& v : variants) names.insert(v.name);
  CHECK(names.size() == variants.size());
}

TEST_CASE("a plugin parameter in the grid applies to the base's plugin", "[ablation]") {
  Base base;  // the base names no registrar: the default (shift_sparse_dp) is the one varied
  const auto c = base.parse("base: base.yaml\ngrid: {registrar.params.max_step: [4, 10]}\n");
  const auto variants = fdaqc::expand_grid(c);
  REQUIRE(variants.size() == 2);
  for (size_t k = 0; k < 2; ++k) {
    const auto p =
        fdaqc::resolve_pipeline(fdaqc::variant_config(c, variants[k]), fdaqc::builtin_registries());
    CHECK(p.resolved["registrar"]["type"].as<std::string>() == "shift_sparse_dp");
    CHECK(p.resolved["registrar"]["params"]["max_step"].as<int>() == (k == 0 ? 4 : 10));
  }
}

TEST_CASE("a whole plugin slot can be an alternative", "[ablation]") {
  Base base;
  const auto c = base.parse(
      "base: base.yaml\n"
      "grid:\n"
      "  overlap_corrector:\n"
      "    - {type: truncate_only, params: {delta: 0.5}}\n"
      "    - {type: none}\n");
  const auto variants = fdaqc::expand_grid(c);
  REQUIRE(variants.size() == 2);
  const auto p0 =
      fdaqc::resolve_pipeline(fdaqc::variant_config(c, variants[0]), fdaqc::builtin_registries());
  CHECK(p0.resolved["overlap_corrector"]["type"].as<std::string>() == "truncate_only");
  CHECK(p0.resolved["overlap_corrector"]["params"]["delta"].as<double>() == 0.5);
  CHECK(p0.resolved["overlap_corrector"]["params"]["max_iterations"].as<int>() == 100);
  CHECK(c.axes[0].labels[1] == "{type: none}");
}

TEST_CASE("a grid value valid only next to another axis's value is not a schema error",
          "[ablation]") {
  Base base;  // the base corrector is `none`, which has no `delta`
  const auto c = base.parse(
      "base: base.yaml\n"
      "grid:\n"
      "  overlap_corrector.type: [truncate_only, none]\n"
      "  overlap_corrector.params.delta: [0.5, 0.8]\n");
  const auto variants = fdaqc::expand_grid(c);
  REQUIRE(variants.size() == 4);
  // truncate_only takes delta; none does not, so its variants fail (recorded when run).
  CHECK_NOTHROW(
      fdaqc::resolve_pipeline(fdaqc::variant_config(c, variants[1]), fdaqc::builtin_registries()));
  CHECK_THROWS_AS(
      fdaqc::resolve_pipeline(fdaqc::variant_config(c, variants[2]), fdaqc::builtin_registries()),
      fdaqc::ConfigError);
}

TEST_CASE("ablation schema errors name the file, line and key", "[ablation]") {
  Base base;
  SECTION("unknown grid key") {
    const auto e = error_of(base,
                            "base: base.yaml\n"
                            "grid:\n"
                            "  registrar.type: [full_dp]\n"
                            "  registrar.tpye: [full_dp]\n");
    CHECK_THAT(e, Contains("abl.yaml:4:3"));
    CHECK_THAT(e, Contains("grid.registrar.tpye"));
    CHECK_THAT(e, Contains("tpye"));
  }
  SECTION("unknown plugin among the alternatives") {
    const auto e = error_of(base,
                            "base: base.yaml\n"
                            "grid:\n"
                            "  registrar.type: [full_dp, fulldp]\n");
    CHECK_THAT(e, Contains("abl.yaml:3:29"));
    CHECK_THAT(e, Contains("grid.registrar.type"));
    CHECK_THAT(e, Contains("'fulldp'"));
    CHECK_THAT(e, Contains("shift_sparse_dp"));  // the valid choices
  }
  SECTION("value out of range") {
    const auto e = error_of(base,
                            "base: base.yaml\n"
                            "grid:\n"
                            "  registrar.params.max_step: [7, 99]\n");
    CHECK_THAT(e, Contains("abl.yaml:3:34"));
    CHECK_THAT(e, Contains("max_step"));
    CHECK_THAT(e, Contains("[1, 20]"));
  }
  SECTION("unknown top-level key") {
    const auto e = error_of(base, "base: base.yaml\ngrid: {registrar.type: [full_dp]}\ngird: 1\n");
    CHECK_THAT(e, Contains("abl.yaml:3:1"));
    CHECK_THAT(e, Contains("gird"));
  }
  SECTION("alternatives not a list") {
    const auto e = error_of(base, "base: base.yaml\ngrid:\n  registrar.type: full_dp\n");
    CHECK_THAT(e, Contains("abl.yaml:3:19"));
    CHECK_THAT(e, Contains("non-empty list"));
  }
  SECTION("nested grid keys") {
    const auto e = error_of(base,
                            "base: base.yaml\ngrid:\n  registrar: [{type: full_dp}]\n"
                            "  registrar.params.max_step: [4]\n");
    CHECK_THAT(e, Contains("abl.yaml:4:3"));
    CHECK_THAT(e, Contains("overlaps grid key 'registrar'"));
  }
  SECTION("the task cannot vary") {
    const auto e = error_of(base, "base: base.yaml\ngrid: {task: [map, analyze]}\n");
    CHECK_THAT(e, Contains("abl.yaml:2:8"));
    CHECK_THAT(e, Contains("grid.task"));
  }
  SECTION("unknown metric") {
    const auto e = error_of(base,
                            "base: base.yaml\ngrid: {registrar.type: [full_dp]}\n"
                            "metrics: [d_fda, ari]\n");
    CHECK_THAT(e, Contains("abl.yaml:3:18"));
    CHECK_THAT(e, Contains("unknown metric 'ari' for a map base"));
  }
  SECTION("plot of a text column") {
    const auto e = error_of(base,
                            "base: base.yaml\ngrid: {registrar.type: [full_dp]}\n"
                            "metrics: [d_fda, branch]\nplot: {metric: branch}\n");
    CHECK_THAT(e, Contains("abl.yaml:4:16"));
    CHECK_THAT(e, Contains("plot.metric"));
  }
  SECTION("missing base file") {
    const auto e = error_of(base, "base: nowhere.yaml\ngrid: {registrar.type: [full_dp]}\n");
    CHECK_THAT(e, Contains("abl.yaml:1:7"));
    CHECK_THAT(e, Contains("nowhere.yaml"));
  }
  SECTION("a base whose task is not map or analyze") {
    std::ofstream(base.dir.path() / "inspect.yaml") << "task: inspect\n";
    const auto e = error_of(base, "base: inspect.yaml\ngrid: {registrar.type: [full_dp]}\n");
    CHECK_THAT(e, Contains("abl.yaml:1:7"));
    CHECK_THAT(e, Contains("task 'inspect'"));
  }
}
