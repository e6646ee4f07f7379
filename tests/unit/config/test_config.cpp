// Strict YAML configs: unknown keys, wrong types, out-of-range values and unknown plugins are
// errors that name file:line:col and the key path; --set overrides; resolved round trip.
#include <catch2/catch.hpp>
#include <filesystem>

#include "fdaqc/config/run_config.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/registry/registry.h"

namespace {

struct Inner {
  double tolerance = 1e-6;
  template <class V>
  void visit(V& v) {
    v.field("tolerance", tolerance, "stop tolerance", fdaqc::config::Range{0, 1, true, false});
  }
};

// A nested struct with a cross-field check that names its field.
struct Bounds {
  double lo = 0.0;
  double hi = 1.0;
  template <class V>
  void visit(V& v) {
    v.field("lo", lo, "lower bound");
    v.field("hi", hi, "upper bound");
  }
  void validate() const {
    if (hi < lo) throw fdaqc::config::FieldError("hi", "must not be below lo");
  }
};

struct ToyOptions {
  int neighbourhood = 7;
  bool refit = true;
  std::string mode = "auto";
  std::vector<double> weights{1.0, 2.0};
  Inner inner;
  Bounds bounds;
  template <class V>
  void visit(V& v) {
    v.field("neighbourhood", neighbourhood, "DP steps", fdaqc::config::Range{1, 20});
    v.field("refit", refit, "refit rotation");
    v.choice("mode", mode, "mode", {"auto", "simplicial", "supernodal"});
    v.field("weights", weights, "weights");
    v.field("inner", inner, "nested options");
    v.field("bounds", bounds, "nested options with a cross-field check");
  }
  void validate() const {
    if (weights.size() != 2) throw fdaqc::config::FieldError("weights", "must have 2 entries");
    // A check of several fields that names none of them: reported at the options map.
    if (mode == "simplicial" && !refit) throw fdaqc::ConfigError("mode simplicial needs refit");
  }
};

struct Toy {
  virtual ~Toy() = default;
  virtual int value() const = 0;
};
struct ToyPlugin : Toy {
  using Options = ToyOptions;
  explicit ToyPlugin(const Options& o) : options(o) {}
  int value() const override { return options.neighbourhood; }
  Options options;
};

ToyOptions read(const std::string& text) {
  return fdaqc::config::read_options<ToyOptions>(YAML::Load(text), "toy.yaml", "registrar.params");
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const fdaqc::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("options read strictly with defaults", "[config]") {
  const ToyOptions d = read("{}");
  CHECK(d.neighbourhood == 7);
  CHECK(d.refit);
  const ToyOptions o =
      read("neighbourhood: 4\nrefit: false\nmode: supernodal\ninner: {tolerance: 0.5}");
  CHECK(o.neighbourhood == 4);
  CHECK_FALSE(o.refit);
  CHECK(o.mode == "supernodal");
  CHECK(o.inner.tolerance == 0.5);
}

TEST_CASE("config errors name file, line, key path and valid choices", "[config]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(error_of("neighbourhood: 4\nneighbourhod: 3\n"),
             Contains("toy.yaml:2:1") && Contains("registrar.params.neighbourhod") &&
                 Contains("unknown key") && Contains("neighbourhood"));
  CHECK_THAT(error_of("neighbourhood: seven\n"),
             Contains("toy.yaml:1:16") && Contains("expected an integer") && Contains("seven"));
  CHECK_THAT(error_of("neighbourhood: 4.5\n"), Contains("expected an integer"));
  CHECK_THAT(error_of("neighbourhood: 40\n"),
             Contains("registrar.params.neighbourhood") && Contains("[1, 20]"));
  CHECK_THAT(error_of("mode: fast\n"),
             Contains("'fast' is not allowed") && Contains("auto, simplicial, supernodal"));
  CHECK_THAT(error_of("refit: maybe\n"), Contains("expected true or false"));
  CHECK_THAT(error_of("inner: {tolerance: 0}\n"),
             Contains("registrar.params.inner.tolerance") && Contains("(0, 1]"));
  CHECK_THAT(error_of("inner: {tol: 1}\n"), Contains("registrar.params.inner.tol"));
  CHECK(error_of("neighbourhood: 4\nweights: [1, 2, 3]\n") ==
        "toy.yaml:2:10: registrar.params.weights: must have 2 entries");
  CHECK_THAT(error_of("[1, 2]\n"), Contains("expected a map"));
  CHECK_THAT(error_of("inner: {tolerance: .nan}\n"), Contains("expected a finite number"));
}

TEST_CASE("write then read reproduces the options exactly", "[config]") {
  ToyOptions o;
  o.neighbourhood = 10;
  o.mode = "simplicial";
  o.inner.tolerance = 0.123456789012345678;
  o.weights = {0.1, 1e-300};
  const YAML::Node written = fdaqc::config::write_options(o);
  const ToyOptions back =
      fdaqc::config::read_options<ToyOptions>(YAML::Load(YAML::Dump(written)), "resolved.yaml", "");
  CHECK(back.neighbourhood == 10);
  CHECK(back.mode == "simplicial");
  CHECK(back.inner.tolerance == o.inner.tolerance);
  CHECK(back.weights == o.weights);
}

TEST_CASE("field docs list every field with its default", "[config]") {
  const auto docs = fdaqc::config::describe_options<ToyOptions>();
  REQUIRE(docs.size() == 7);
  CHECK(docs[0].name == "neighbourhood");
  CHECK(docs[0].default_value == "7");
  CHECK(docs[0].allowed == "[1, 20]");
  CHECK(docs[4].name == "inner.tolerance");
  CHECK(docs[2].allowed == "one of auto, simplicial, supernodal");
}

TEST_CASE("registry creates plugins and rejects unknown names with the choices", "[config]") {
  fdaqc::Registry<Toy> registry("registrar");
  registry.add<ToyPlugin>("toy", "a toy plugin");
  CHECK_THROWS_AS(registry.add<ToyPlugin>("toy", "again"), fdaqc::ConfigError);
  CHECK(registry.create("toy")->value() == 7);
  YAML::Node resolved;
  CHECK(registry.create("toy", YAML::Load("neighbourhood: 3"), "f.yaml", "", &resolved)->value() ==
        3);
  CHECK(resolved["refit"].as<bool>());
  CHECK_THROWS_WITH(registry.create("nope"),
                    Catch::Matchers::Contains("unknown registrar 'nope'") &&
                        Catch::Matchers::Contains("valid choices: toy"));
  const auto root = YAML::Load("registrar:\n  type: tyo\n");
  fdaqc::config::PluginSlot slot;
  fdaqc::config::read_scalar(root["registrar"], "run.yaml", "registrar", slot);
  CHECK_THROWS_WITH(registry.create(slot, "run.yaml"),
                    Catch::Matchers::Contains("run.yaml:2:9") &&
                        Catch::Matchers::Contains("registrar.type") &&
                        Catch::Matchers::Contains("valid choices: toy"));
}

TEST_CASE("run config: --set overrides and strict top level", "[config]") {
  using Catch::Matchers::Contains;
  const std::string text = "task: analyze\ndataset:\n  manifest: m.csv\n  n_samples: 100\n";
  auto loaded = fdaqc::parse_run_config(
      text, "run.yaml", "/base",
      {"dataset.n_samples=300", "registrar.type=full_dp", "registrar.params.neighbourhood=4"});
  CHECK(loaded.config.task == "analyze");
  CHECK(loaded.config.dataset.n_samples == 300);
  CHECK(loaded.config.registrar.type == "full_dp");
  CHECK(loaded.config.registrar.params["neighbourhood"].as<int>() == 4);
  CHECK(fdaqc::resolve_path(loaded, "m.csv") == "/base/m.csv");
  CHECK_THROWS_WITH(fdaqc::parse_run_config("task: analyse\n", "run.yaml", "/", {}),
                    Contains("run.yaml:1:7") && Contains("task") && Contains("analyze"));
  CHECK_THROWS_WITH(fdaqc::parse_run_config("dataset: {n_sample: 3}\n", "run.yaml", "/", {}),
                    Contains("dataset.n_sample") && Contains("unknown key"));
  CHECK_THROWS_WITH(fdaqc::parse_run_config("", "run.yaml", "/", {"novalue"}),
                    Contains("expected key.path=value"));
  CHECK_THROWS_WITH(fdaqc::parse_run_config("a: [1,\n", "bad.yaml", "/", {}),
                    Contains("bad.yaml:") && Contains("invalid YAML"));
  CHECK_THROWS_WITH(fdaqc::parse_run_config("registrar: {type: x, parms: {}}\n", "r.yaml", "/", {}),
                    Contains("registrar.parms") && Contains("type, params"));
  // A slot's params without a type keep the slot's default plugin, from YAML or from --set on a
  // config that does not name the slot; a metric (no default plugin) must name its type.
  auto defaulted = fdaqc::parse_run_config("overlap_corrector: {params: {delta: 0.8}}\n", "r.yaml",
                                           "/", {"registrar.params.max_step=4"});
  CHECK(defaulted.config.overlap_corrector.type == "laplacian_smooth");
  CHECK(defaulted.config.overlap_corrector.params["delta"].as<double>() == 0.8);
  CHECK(defaulted.config.registrar.type == "shift_sparse_dp");
  CHECK(defaulted.config.registrar.params["max_step"].as<int>() == 4);
  CHECK_THROWS_WITH(fdaqc::parse_run_config("metrics:\n  - {params: {}}\n", "r.yaml", "/", {}),
                    Contains("metrics[0]") && Contains("missing 'type'"));
}

TEST_CASE("preset: paper fills the keys a config does not set with the paper's choices",
          "[config]") {
  using Catch::Matchers::Contains;
  // Nothing set: the paper's corrector and loop, the uniform mesh.
  const auto paper = fdaqc::parse_run_config("preset: paper\n", "p.yaml", "/", {});
  CHECK(paper.config.preset == "paper");
  CHECK(paper.config.overlap_corrector.type == "truncate_smooth");
  CHECK(paper.config.overlap_corrector.params["stall_iterations"].as<int>() == 0);
  CHECK(paper.config.overlap_corrector.params["untangle_rounds"].as<int>() == 0);
  CHECK(!paper.config.overlap_corrector.params["infeasibility_test"].as<bool>());
  CHECK(paper.config.mesher.type == "distmesh");
  CHECK(paper.config.mesher.params["narrow_width"].as<double>() == 0.0);
  CHECK(!paper.config.registration.once_per_pair);  // both directions registered
  // --set preset=paper works on any config; what the config sets wins.
  const auto kept = fdaqc::parse_run_config(
      "mesher: cgal_delaunay\noverlap_corrector: {type: truncate_smooth, params: "
      "{stall_iterations: 7}}\n",
      "k.yaml", "/", {"preset=paper"});
  CHECK(kept.config.mesher.type == "cgal_delaunay");
  CHECK(kept.config.mesher.params["narrow_width"].as<double>() == 0.0);
  CHECK(kept.config.overlap_corrector.params["stall_iterations"].as<int>() == 7);
  CHECK(!kept.config.overlap_corrector.params["infeasibility_test"].as<bool>());
  // Another corrector named by the config keeps its own defaults.
  const auto other = fdaqc::parse_run_config("preset: paper\noverlap_corrector: laplacian_smooth\n",
                                             "o.yaml", "/", {});
  CHECK(other.config.overlap_corrector.type == "laplacian_smooth");
  CHECK(!other.config.overlap_corrector.params["stall_iterations"]);
  // No preset: the defaults (laplacian_smooth, narrow-part seeds).
  const auto none = fdaqc::parse_run_config("task: analyze\n", "n.yaml", "/", {});
  CHECK(none.config.preset == "none");
  CHECK(none.config.overlap_corrector.type == "laplacian_smooth");
  CHECK(none.config.registration.once_per_pair);
  CHECK_THROWS_WITH(fdaqc::parse_run_config("preset: papr\n", "u.yaml", "/", {}),
                    Contains("u.yaml:1") && Contains("unknown preset 'papr'"));
}

namespace {

// The message of the ConfigError that `f` throws ("" if none).
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const fdaqc::ConfigError& e) {
    return e.what();
  }
  return "";
}

fdaqc::Registry<Toy> toy_registry(const std::string& family) {
  fdaqc::Registry<Toy> registry(family);
  registry.add<ToyPlugin>("toy", "a toy plugin");
  return registry;
}

// Loads `text` as run.yaml with `overrides` and builds its registrar from the toy registry.
std::string registrar_error(const std::string& text, const std::vector<std::string>& overrides) {
  const auto registry = toy_registry("registrar");
  return config_error([&] {
    const auto loaded = fdaqc::parse_run_config(text, "run.yaml", "/", overrides);
    registry.create(loaded.config.registrar, loaded.file);
  });
}

}  // namespace

TEST_CASE("plugin parameter errors name the line and column of the value in the file", "[config]") {
  // Columns are 1-based: "    neighbourhood: " is 19 characters, so the value is at column 20.
  CHECK(registrar_error("task: inspect\nregistrar:\n  type: toy\n  params:\n"
                        "    neighbourhood: 40\n",
                        {}) ==
        "run.yaml:5:20: registrar.params.neighbourhood: value 40 is outside the allowed range "
        "[1, 20]");
  CHECK_THAT(registrar_error("registrar:\n  type: toy\n  params:\n    neighbourhod: 3\n", {}),
             Catch::Matchers::StartsWith(
                 "run.yaml:4:5: registrar.params.neighbourhod: unknown key; valid keys here: "));
  CHECK(registrar_error("registrar:\n  type: toy\n  params:\n    inner: {tolerance: 0}\n", {}) ==
        "run.yaml:4:24: registrar.params.inner.tolerance: value 0 is outside the allowed range "
        "(0, 1]");
  CHECK(registrar_error("registrar:\n  type: toy\n  params: {mode: fast}\n", {}) ==
        "run.yaml:3:18: registrar.params.mode: 'fast' is not allowed; valid choices: auto, "
        "simplicial, supernodal");
  CHECK(registrar_error("registrar:\n  type: toy\n  params: {refit: maybe}\n", {}) ==
        "run.yaml:3:19: registrar.params.refit: expected true or false, got 'maybe'");
  // An extra metric (a list entry) too.
  const auto metrics = toy_registry("metric");
  const std::string metric_error = config_error([&] {
    const auto loaded = fdaqc::parse_run_config(
        "task: analyze\nmetrics:\n  - {type: toy, params: {neighbourhood: 0}}\n", "run.yaml", "/",
        {});
    metrics.create(loaded.config.metrics.at(0), loaded.file);
  });
  CHECK(metric_error ==
        "run.yaml:3:41: metrics[0].params.neighbourhood: value 0 is outside the allowed range "
        "[1, 20]");
}

TEST_CASE("validate() failures name the field's line and column, or the options map", "[config]") {
  // FieldError("weights", ...) from validate(): the position of the weights value.
  CHECK(registrar_error("registrar:\n  type: toy\n  params:\n    weights: [1, 2, 3]\n", {}) ==
        "run.yaml:4:14: registrar.params.weights: must have 2 entries");
  // A nested struct's validate() runs too, and its FieldError points into the nested map.
  CHECK(error_of("bounds: {lo: 2, hi: 1}\n") ==
        "toy.yaml:1:21: registrar.params.bounds.hi: must not be below lo");
  // A plain ConfigError names no field: reported at the options map ("  params: " is 10 wide).
  CHECK(registrar_error("registrar:\n  type: toy\n  params: {refit: false, mode: simplicial}\n",
                        {}) == "run.yaml:3:11: registrar.params: mode simplicial needs refit");
  // Options built in code: validate_options() gives the key path of the field.
  ToyOptions o;
  o.bounds.lo = 2.0;
  CHECK(config_error([&] { fdaqc::config::validate_options(o, "registrar"); }) ==
        "registrar.bounds.hi: must not be below lo");
  o.bounds.lo = 0.0;
  o.weights = {1.0};
  CHECK(config_error([&] { fdaqc::config::validate_options(o, "registrar"); }) ==
        "registrar.weights: must have 2 entries");
  o.weights = {1.0, 2.0};
  o.neighbourhood = 0;
  CHECK(config_error([&] { fdaqc::config::validate_options(o, "registrar"); }) ==
        "registrar.neighbourhood: value 0 is outside the allowed range [1, 20]");
}

TEST_CASE("errors in --set overrides name the override, not a file position", "[config]") {
  using Catch::Matchers::StartsWith;
  auto run_error = [](const std::string& text, const std::vector<std::string>& overrides) {
    return config_error([&] { fdaqc::parse_run_config(text, "run.yaml", "/", overrides); });
  };
  const std::string range = "dataset.n_samples: value 8 is outside the allowed range [16, 20000]";
  CHECK(run_error("", {"dataset.n_samples=8"}) == "--set dataset.n_samples=8: " + range);
  // The override replaces a value of the file: the override is named, not line 3.
  CHECK(run_error("task: analyze\ndataset:\n  n_samples: 100\n", {"dataset.n_samples=8"}) ==
        "--set dataset.n_samples=8: " + range);
  CHECK(run_error("", {"threads=x"}) == "--set threads=x: threads: expected an integer, got 'x'");
  CHECK_THAT(run_error("", {"task=analyse"}),
             StartsWith("--set task=analyse: task: 'analyse' is not allowed; valid choices: "));
  // A key the override creates: an unknown key is the override's, also below a new map.
  CHECK_THAT(run_error("task: analyze\n", {"treads=2"}),
             StartsWith("--set treads=2: treads: unknown key; valid keys here: "));
  CHECK_THAT(run_error("", {"dataset.n_sampels=300"}),
             StartsWith("--set dataset.n_sampels=300: dataset.n_sampels: unknown key"));
  CHECK_THAT(run_error("", {"dataset.loading.image={treshold: 3}"}),
             StartsWith("--set dataset.loading.image={treshold: 3}: "
                        "dataset.loading.image.treshold: unknown key"));
  // Other keys still point into the file when overrides are given.
  CHECK_THAT(run_error("threads: 2\ntask: analyse\n", {"dataset.n_samples=300"}),
             StartsWith("run.yaml:2:7: task: 'analyse' is not allowed"));
  // Plugin slots: type and params from --set, a whole params map from --set.
  CHECK_THAT(registrar_error("task: inspect\n", {"registrar.type=tyo"}),
             StartsWith("--set registrar.type=tyo: registrar.type: unknown registrar 'tyo'"));
  CHECK(registrar_error("registrar: {type: toy}\n", {"registrar.params.neighbourhood=40"}) ==
        "--set registrar.params.neighbourhood=40: registrar.params.neighbourhood: value 40 is "
        "outside the allowed range [1, 20]");
  // A slot given by name keeps its plugin when --set sets its params.
  CHECK(registrar_error("registrar: toy\n", {"registrar.params={neighbourhood: 40}"}) ==
        "--set registrar.params={neighbourhood: 40}: registrar.params.neighbourhood: value 40 "
        "is outside the allowed range [1, 20]");
  CHECK_THAT(registrar_error("registrar: {type: toy, params: {refit: true}}\n",
                             {"registrar.params.neighbourhod=4"}),
             StartsWith("--set registrar.params.neighbourhod=4: "
                        "registrar.params.neighbourhod: unknown key"));
  // A list entry addressed by index.
  const auto metrics = toy_registry("metric");
  CHECK_THAT(config_error([&] {
               const auto loaded =
                   fdaqc::parse_run_config("metrics:\n  - {type: toy}\n", "run.yaml", "/",
                                           {"metrics.0.params.neighbourhood=99"});
               metrics.create(loaded.config.metrics.at(0), loaded.file);
             }),
             StartsWith("--set metrics.0.params.neighbourhood=99: "
                        "metrics[0].params.neighbourhood: value 99 is outside"));
}

TEST_CASE("run config: the top level and the resolved config", "[config]") {
  CHECK(config_error([] { fdaqc::parse_run_config("[1, 2]\n", "run.yaml", "/", {}); }) ==
        "run.yaml:1:1: the top level of a run config must be a map");
  // Override tags stay out of what is written back.
  const auto loaded =
      fdaqc::parse_run_config("registrar: toy\n", "run.yaml", "/",
                              {"registrar.params={neighbourhood: 4}", "dataset.n_samples=300"});
  const std::string written = YAML::Dump(fdaqc::config::write_options(loaded.config));
  CHECK_THAT(written, Catch::Matchers::Contains("neighbourhood: 4") &&
                          Catch::Matchers::Contains("n_samples: 300"));
  CHECK_THAT(written, !Catch::Matchers::Contains("--set") && !Catch::Matchers::Contains("!"));
  CHECK(loaded.config.registrar.type == "toy");
}

TEST_CASE("user overrides: relative file paths are read from the current folder", "[config]") {
  const std::string here = std::filesystem::current_path().lexically_normal().string();
  auto value_of = [](const std::string& assignment) {
    return YAML::Load(assignment.substr(assignment.find('=') + 1)).Scalar();
  };
  // Plain and quoted (the Python package quotes what is not a bare word) relative paths.
  CHECK(value_of(fdaqc::user_override("dataset.manifest=data/m.csv")) ==
        (std::filesystem::path(here) / "data/m.csv").string());
  CHECK(value_of(fdaqc::user_override("template.compare=\"runs/a b: c.csv\"")) ==
        (std::filesystem::path(here) / "runs/a b: c.csv").string());
  CHECK(value_of(fdaqc::user_override("dataset.manifest=./x/../m.csv")) ==
        (std::filesystem::path(here) / "m.csv").string());
  // Absolute paths, other keys, empty values and non-strings are left as they are.
  CHECK(fdaqc::user_override("dataset.manifest=/abs/m.csv") == "dataset.manifest=/abs/m.csv");
  CHECK(fdaqc::user_override("map.source=apple-1") == "map.source=apple-1");
  CHECK(fdaqc::user_override("dataset.manifest=") == "dataset.manifest=");
  CHECK(fdaqc::user_override("dataset.manifest=[a, b]") == "dataset.manifest=[a, b]");
  CHECK(fdaqc::user_override("no assignment") == "no assignment");
  // The result reads back through the strict reader as the absolute path.
  const fdaqc::LoadedConfig c = fdaqc::parse_run_config(
      "", "<test>", "/elsewhere", fdaqc::user_overrides({"dataset.manifest=\"a: b.csv\""}));
  CHECK(c.config.dataset.manifest == (std::filesystem::path(here) / "a: b.csv").string());
}
