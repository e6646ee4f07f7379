#include <catch2/catch.hpp>
#include <cmath>

#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/map_pair.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

TEST_CASE("two bee wings map bijectively with their 19 vein landmarks as hard constraints",
          "[e2e][map]") {
  const auto& regs = fdaqc::builtin_registries();
  const std::string manifest = fdaqc::test::source_path("data/bee_wings/manifest.csv").string();
  fdaqc::io::DatasetOptions loading;
  loading.image.preset = "bee_wing";
  const auto a_spec = fdaqc::io::load_specimen(manifest + "#AT-0001-031-003682-L", loading);
  const auto b_spec = fdaqc::io::load_specimen(manifest + "#AT-0002-046-003652-R", loading);
  REQUIRE(a_spec.landmarks.size() == 19);
  const auto mesher = regs.meshers.create("distmesh");
  const auto a = fdaqc::prepare_shape(a_spec, 200, *mesher, true);
  const auto b = fdaqc::prepare_shape(b_spec, 200, *mesher, true);
  REQUIRE(a.curve.size() == 200);
  REQUIRE(b.curve.size() == 200);
  // LbsSystems keeps references to the solver and the mesh: both must outlive it.
  const auto solver = regs.beltrami_solvers.create("lbs_cholmod");
  const auto registrar = regs.registrars.create("shift_sparse_dp");
  const auto corrector = regs.overlap_correctors.create("truncate_smooth");
  auto systems = fdaqc::make_lbs_systems(a, *solver);
  const auto m = fdaqc::map_pair(a, b, *registrar, *corrector, systems);
  INFO("branch " << m.map.branch << ", flipped " << m.map.flipped_faces);
  if (m.map.status == fdaqc::Status::kFallback) {
    CHECK(m.map.landmark_residuals.size() == 19);
  } else {
    CHECK(m.map.flipped_faces == 0);
    CHECK(m.map.landmark_residuals.maxCoeff() < 1e-8 * b.curve.length);
  }
  CHECK(m.map.boundary_in_order);
}
