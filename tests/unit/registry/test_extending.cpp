// The metric plugin of docs/extending.md (plugins/metrics/area_change.h): registered like every
// built-in, with known answers on a hand-made map. The family's conformance suite runs it too
// (tests/conformance/metric_conformance.cpp iterates the registry), and tests/e2e/
// test_metric_record.cpp shows it fused, ablated and printed by `fdaqc map --json`.
#include <catch2/catch.hpp>
#include <cmath>

#include "plugins/register_builtin.h"

using Catch::Matchers::Contains;

TEST_CASE("the docs/extending.md metric example is registered and has known answers",
          "[registry][metric]") {
  const auto& registries = fdaqc::builtin_registries();
  REQUIRE(registries.metrics.contains("area_change"));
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

  const auto total = registries.metrics.create("area_change");
  const auto faces = registries.metrics.create("area_change", YAML::Load("reduce: faces"));
  CHECK(total->evaluate(pair) == Approx(std::log(4.0)));
  CHECK(faces->evaluate(pair) == Approx(std::log(4.0)));
  // Move vertex 2 (shared by both faces) so that face 0 grows and face 1 shrinks by the same
  // area: the total is unchanged (0) while the per-face measure is not.
  map.mapped = mesh.vertices;
  map.mapped.row(2) << 1.5, 0.5;  // face 0: area 0.25 (ratio 0.5); face 1: area 0.75 (1.5)
  CHECK(total->evaluate(pair) == Approx(0.0).margin(1e-15));
  CHECK(faces->evaluate(pair) == Approx(0.5 * std::log(2.0) + 0.5 * std::log(1.5)));
  // A flipped face has no log area ratio.
  map.mapped.row(2) << 2.5, -1.0;
  CHECK_THROWS_WITH(faces->evaluate(pair), Contains("area_change") && Contains("face"));
  CHECK_THROWS_WITH(registries.metrics.create("area_change", YAML::Load("reduce: median")),
                    Contains("reduce"));
  CHECK_THROWS_WITH(registries.metrics.create("area_change", YAML::Load("reduse: faces")),
                    Contains("reduse") && Contains("unknown key"));
}
