// Builds the metric plugin of docs/extending.md, registers it next to the built-in plugins and
// evaluates it on a hand-made map with a known answer.
#include <catch2/catch.hpp>
#include <cmath>

#include "../../../docs/examples/area_change_metric.h"
#include "plugins/register_builtin.h"

TEST_CASE("the docs/extending.md metric example registers and evaluates", "[registry]") {
  fdaqc::Registries registries;
  fdaqc::register_builtin(registries);
  registries.metrics.add<example::AreaChangeMetric>("area_change", "|log area ratio| of the map");
  CHECK(registries.metrics.contains("area_change"));
  REQUIRE(registries.metrics.entry("area_change").options.size() == 1);

  // Unit square split into two triangles, mapped by a uniform scaling by 2 (area ratio 4).
  fdaqc::TriMesh mesh;
  mesh.vertices.resize(4, 2);
  mesh.vertices << 0, 0, 1, 0, 1, 1, 0, 1;
  mesh.faces.resize(2, 3);
  mesh.faces << 0, 1, 2, 0, 2, 3;
  mesh.boundary_loop = {0, 1, 2, 3};
  fdaqc::MapResult map;
  map.mapped = 2.0 * mesh.vertices;
  map.mu = Eigen::VectorXcd::Zero(2);
  fdaqc::Specimen a, b;
  a.id = "a";
  b.id = "b";
  fdaqc::RegistrationResult registration;
  const fdaqc::PairOutcome pair{a, b, mesh, registration, map};

  const auto metric = registries.metrics.create("area_change");
  CHECK(metric->evaluate(pair) == Approx(std::log(4.0)));
  const auto signed_metric =
      registries.metrics.create("area_change", YAML::Load("absolute: false"));
  map.mapped = 0.5 * mesh.vertices;
  CHECK(signed_metric->evaluate(pair) == Approx(std::log(0.25)));
  CHECK_THROWS_WITH(registries.metrics.create("area_change", YAML::Load("absolut: false")),
                    Catch::Matchers::Contains("absolut") &&
                        Catch::Matchers::Contains("unknown key"));
}
