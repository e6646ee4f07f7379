// Strict YAML configs: unknown keys, wrong types, out-of-range values and unknown plugins are
// errors that name file:line:col and the key path; --set overrides; resolved round trip.
#include <catch2/catch.hpp>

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

struct ToyOptions {
  int neighbourhood = 7;
  bool refit = true;
  std::string mode = "auto";
  std::vector<double> weights{1.0, 2.0};
  Inner inner;
  template <class V>
  void visit(V& v) {
    v.field("neighbourhood", neighbourhood, "DP steps", fdaqc::config::Range{1, 20});
    v.field("refit", refit, "refit rotation");
    v.choice("mode", mode, "mode", {"auto", "simplicial", "supernodal"});
    v.field("weights", weights, "weights");
    v.field("inner", inner, "nested options");
  }
  void validate() const {
    if (weights.size() != 2) throw fdaqc::ConfigError("weights must have 2 entries");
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
  CHECK_THAT(error_of("weights: [1, 2, 3]\n"), Contains("weights must have 2 entries"));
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
  REQUIRE(docs.size() == 5);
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
  CHECK_THROWS_WITH(
      fdaqc::parse_run_config("", "run.yaml", "/", {"dataset.n_samples=8"}),
      Contains("(--set)") && Contains("dataset.n_samples") && Contains("[16, 20000]"));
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
  CHECK(defaulted.config.overlap_corrector.type == "truncate_smooth");
  CHECK(defaulted.config.overlap_corrector.params["delta"].as<double>() == 0.8);
  CHECK(defaulted.config.registrar.type == "shift_sparse_dp");
  CHECK(defaulted.config.registrar.params["max_step"].as<int>() == 4);
  CHECK_THROWS_WITH(fdaqc::parse_run_config("metrics:\n  - {params: {}}\n", "r.yaml", "/", {}),
                    Contains("metrics[0]") && Contains("missing 'type'"));
}
