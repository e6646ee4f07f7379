// The FDA-QC map of a pair (registration → boundary condition → LBS → correction) on shipped
// shapes, with known answers.
#include <catch2/catch.hpp>
#include <cmath>

#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/map_pair.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

namespace {

fdaqc::Specimen similar_copy(const fdaqc::Specimen& s, double angle, double scale,
                             const fdaqc::Vec2& shift) {
  fdaqc::Specimen copy = s;
  copy.id = s.id + "-moved";
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  for (Eigen::Index i = 0; i < copy.outline.points.rows(); ++i)
    copy.outline.points.row(i) =
        (scale * r * s.outline.points.row(i).transpose() + shift).transpose();
  for (Eigen::Index i = 0; i < copy.landmarks.points.rows(); ++i)
    copy.landmarks.points.row(i) =
        (scale * r * s.landmarks.points.row(i).transpose() + shift).transpose();
  return copy;
}

}  // namespace

TEST_CASE("a leaf mapped onto a rotated, scaled, translated copy is conformal", "[e2e][map]") {
  const auto& regs = fdaqc::builtin_registries();
  const fdaqc::Specimen leaf = fdaqc::io::load_specimen(
      fdaqc::test::source_path("data/kew_leaves/manifest.csv").string() + "#Acer_Palmatum_27");
  const fdaqc::Specimen moved = similar_copy(leaf, 0.7, 2.5, {40.0, -13.0});
  const auto mesher = regs.meshers.create("distmesh");
  const auto registrar = regs.registrars.create("shift_sparse_dp");
  const auto solver = regs.beltrami_solvers.create("lbs_cholmod");
  const auto corrector = regs.overlap_correctors.create("truncate_smooth");
  const auto a = fdaqc::prepare_shape(leaf, 100, *mesher, true);
  const auto b = fdaqc::prepare_shape(moved, 100, *mesher, true);
  auto systems = fdaqc::make_lbs_systems(a, *solver);
  const auto m = fdaqc::map_pair(a, b, *registrar, *corrector, systems);
  CHECK(m.registration.distance < 1e-3);
  CHECK(m.map.mean_abs_mu < 1e-3);
  CHECK(m.map.flipped_faces == 0);
  CHECK(m.map.bijective());
  // The map is the similarity itself: every vertex lands where the similarity sends it.
  const Eigen::Matrix2d r =
      (Eigen::Matrix2d() << std::cos(0.7), -std::sin(0.7), std::sin(0.7), std::cos(0.7)).finished();
  double worst = 0.0;
  for (Eigen::Index v = 0; v < a.mesh.mesh.n_vertices(); ++v) {
    const Eigen::Vector2d expect =
        2.5 * r * a.mesh.mesh.vertices.row(v).transpose() + Eigen::Vector2d(40.0, -13.0);
    worst = std::max(worst, (m.map.mapped.row(v).transpose() - expect).norm());
  }
  CHECK(worst < 1e-6 * 2.5 * a.curve.length);
}
