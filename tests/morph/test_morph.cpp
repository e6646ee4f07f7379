// FDA-QC morphing (morph/*.h; paper §3.2, docs/method.md §3.6 and §6): known answers for the
// boundary path, the frames f_τ and the growth fields Δ_A, Δ_p.
#include <catch2/catch.hpp>
#include <cmath>

#include <Eigen/Dense>

#include "fdaqc/config/run_config.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/pipeline/morph_pair.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/qc/beltrami.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

namespace {

using fdaqc::Points2;

Eigen::Matrix2d rot(double a) {
  return (Eigen::Matrix2d() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a)).finished();
}

double max_row_distance(const Points2& a, const Points2& b) {
  REQUIRE(a.rows() == b.rows());
  return (a - b).rowwise().norm().maxCoeff();
}

fdaqc::Specimen passiflora(const std::string& id) {
  return fdaqc::io::load_specimen(
      fdaqc::test::source_path("data/passiflora/manifest_vines.csv").string() + "#" + id);
}

/// The plugins of a default run config (what `fdaqc morph` uses without --config).
struct Plugins {
  fdaqc::LoadedConfig loaded = fdaqc::parse_run_config("", "<test>", ".", {});
  fdaqc::ResolvedPipeline p = fdaqc::resolve_pipeline(loaded, fdaqc::builtin_registries());
};

}  // namespace

TEST_CASE("growth fields of an affine step are its determinant and its polar rotation", "[morph]") {
  // A small mesh (two triangles of a square) moved by a known affine map A·x + b.
  Eigen::Matrix<int, Eigen::Dynamic, 3> faces(2, 3);
  faces << 0, 1, 2, 0, 2, 3;
  Points2 from(4, 2);
  from << 0, 0, 1, 0, 1, 1, 0, 1;
  Eigen::Matrix2d a;
  a << 1.7, -0.4, 0.9, 1.2;
  Points2 to = (from * a.transpose()).rowwise() + Eigen::RowVector2d(3.0, -2.0);
  const fdaqc::MorphTransition t = fdaqc::growth_fields(faces, from, to);
  // Independent polar decomposition by SVD: A = U Σ Vᵀ, R = U Vᵀ.
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix2d r = svd.matrixU() * svd.matrixV().transpose();
  const double angle = std::atan2(r(1, 0), r(0, 0));
  for (int f = 0; f < 2; ++f) {
    CHECK(t.area_change(f) == Approx(a.determinant()).epsilon(1e-13));
    CHECK(t.rotation_change(f) == Approx(angle).epsilon(1e-13));
  }
  CHECK(t.weighted_area_change == Approx(a.determinant()).epsilon(1e-13));
  CHECK(t.inverted_faces == 0);
  // A reflection inverts every face: det < 0 and no rotation angle.
  Points2 mirrored = from;
  mirrored.col(0) *= -1.0;
  const fdaqc::MorphTransition m = fdaqc::growth_fields(faces, from, mirrored);
  CHECK(m.inverted_faces == 2);
  CHECK(m.area_change(0) == Approx(-1.0));
  CHECK(std::isnan(m.rotation_change(0)));
}

TEST_CASE("the boundary path starts at the source samples and ends at the registered target",
          "[morph][data]") {
  Plugins plugins;
  const auto a = passiflora("Pedu1_7_1");
  const auto b = passiflora("Pedu1_4_1");
  const auto sa = fdaqc::prepare_shape(a, 150, *plugins.p.mesher, false);
  const auto sb = fdaqc::prepare_shape(b, 150, *plugins.p.mesher, false);
  const auto reg = plugins.p.registrar->register_pair(sa.curve, sb.curve);
  const fdaqc::BoundaryPath path = fdaqc::boundary_path(sa, sb, reg);
  const Points2 targets = fdaqc::boundary_targets(reg, sb.curve);
  const double size = sa.curve.length;
  CHECK(max_row_distance(path.at(0.0).points, sa.curve.original.points) < 1e-12 * size);
  CHECK(max_row_distance(path.at(1.0).points, targets) < 1e-12 * size);
  CHECK(path.at(0.0).closure_iterations == 0);
  CHECK(path.at(1.0).closure_iterations == 0);
  // The geodesic angle is d_FDA evaluated on the sampled correspondence: close to the
  // registrar's distance (which integrates the exact warp).
  CHECK(path.angle() == Approx(reg.distance).margin(0.02));
  fdaqc::ClosedCurve target_curve;
  target_curve.points = targets;
  const double l2 = fdaqc::perimeter(target_curve);
  const Eigen::RowVector2d c1 = sa.curve.original.points.colwise().mean();
  const Eigen::RowVector2d c2 = targets.colwise().mean();
  for (double tau : {0.25, 0.5, 0.8}) {
    const fdaqc::BoundaryFrame f = path.at(tau);
    fdaqc::ClosedCurve c;
    c.points = f.points;
    // Closed intermediate SRVFs needed the projection; the placement fixes length and centroid.
    CHECK(f.closure_residual > 1e-6);
    CHECK(f.closure_iterations > 0);
    CHECK(fdaqc::perimeter(c) ==
          Approx(std::pow(size, 1.0 - tau) * std::pow(l2, tau)).epsilon(1e-12));
    CHECK((f.points.colwise().mean() - ((1.0 - tau) * c1 + tau * c2)).norm() < 1e-12 * size);
    CHECK(fdaqc::is_simple_ccw_polygon(f.points));
  }
  CHECK_THROWS_WITH(path.at(1.5), Catch::Contains("tau must lie in [0, 1]"));
  CHECK_THROWS_WITH(fdaqc::BoundaryPath(sa.curve, targets.topRows(100), reg.rotation),
                    Catch::Contains("100 registered target points for 150 source samples"));
}

TEST_CASE("a similarity morph grows every face by s^(2/K) and turns it by phi/K", "[morph]") {
  Plugins plugins;
  const auto leaf = passiflora("Pedu1_5_1");
  const double s = 1.8, phi = 0.6;
  const Eigen::Vector2d shift(4.0, -1.5);
  fdaqc::Specimen moved = leaf;
  moved.id = "moved";
  for (Eigen::Index i = 0; i < moved.outline.points.rows(); ++i)
    moved.outline.points.row(i) =
        (s * rot(phi) * leaf.outline.points.row(i).transpose() + shift).transpose();
  const auto sa = fdaqc::prepare_shape(leaf, 120, *plugins.p.mesher, false);
  const auto sb = fdaqc::prepare_shape(moved, 120, *plugins.p.mesher, false);
  auto systems = fdaqc::make_lbs_systems(sa, *plugins.p.beltrami_solver);
  fdaqc::MorphOptions options;
  options.steps = 4;
  const fdaqc::PairMorph m = fdaqc::morph_pair(sa, sb, *plugins.p.registrar,
                                               *plugins.p.overlap_corrector, systems, options);
  REQUIRE(m.mapping.registration.distance < 1e-6);
  REQUIRE(m.morph.transitions.size() == 4);
  const double expect_a = std::pow(s, 2.0 / 4.0);
  for (const auto& t : m.morph.transitions) {
    CHECK(t.inverted_faces == 0);
    CHECK((t.area_change.array() - expect_a).abs().maxCoeff() < 1e-6);
    CHECK((t.rotation_change.array() - phi / 4.0).abs().maxCoeff() < 1e-6);
    CHECK(t.outline_area_ratio == Approx(expect_a).epsilon(1e-9));
  }
  // Every frame is the similarity x ↦ s^τ R(τφ)(x - c1) + c_τ.
  const Eigen::Vector2d c1 = sa.curve.original.points.colwise().mean().transpose();
  const Eigen::Vector2d c2 = sb.curve.original.points.colwise().mean().transpose();
  for (const auto& f : m.morph.frames) {
    const Eigen::Matrix2d a = std::pow(s, f.tau) * rot(f.tau * phi);
    const Eigen::Vector2d c = (1.0 - f.tau) * c1 + f.tau * c2;
    Points2 expect(sa.mesh.mesh.n_vertices(), 2);
    for (Eigen::Index v = 0; v < expect.rows(); ++v)
      expect.row(v) = (a * (sa.mesh.mesh.vertices.row(v).transpose() - c1) + c).transpose();
    CHECK(max_row_distance(f.vertices, expect) < 1e-6 * sa.curve.length);
  }
}

TEST_CASE("the shipped Passiflora morph: tau = 0 is the source mesh, tau = 1 the FDA-QC map",
          "[morph][data]") {
  // The series of configs/examples/passiflora_morph.yaml, with its sampling and plugins.
  const fdaqc::LoadedConfig loaded = fdaqc::load_run_config(
      fdaqc::test::source_path("configs/examples/passiflora_morph.yaml").string(), {});
  const fdaqc::ResolvedPipeline p = fdaqc::resolve_pipeline(loaded, fdaqc::builtin_registries());
  const auto specimens = fdaqc::io::load_dataset(
      fdaqc::resolve_path(loaded, loaded.config.dataset.manifest), loaded.config.dataset.loading);
  const auto& ids = loaded.config.morph.series;
  REQUIRE(ids.size() >= 2);
  auto find = [&](const std::string& id) -> const fdaqc::Specimen& {
    for (const auto& s : specimens)
      if (s.id == id) return s;
    FAIL("no specimen " << id);
    return specimens.front();
  };
  fdaqc::MorphOptions options;
  options.steps = loaded.config.morph.steps;
  for (size_t k = 0; k + 1 < ids.size(); ++k) {
    INFO(ids[k] << " -> " << ids[k + 1]);
    const int n = loaded.config.dataset.n_samples;
    const auto sa = fdaqc::prepare_shape(find(ids[k]), n, *p.mesher, false);
    const auto sb = fdaqc::prepare_shape(find(ids[k + 1]), n, *p.mesher, false);
    auto systems = fdaqc::make_lbs_systems(sa, *p.beltrami_solver);
    const fdaqc::PairMorph m =
        fdaqc::morph_pair(sa, sb, *p.registrar, *p.overlap_corrector, systems, options);
    const fdaqc::TriMesh& mesh = sa.mesh.mesh;
    const double size = sa.curve.length;
    REQUIRE(m.mapping.map.bijective());
    CHECK(m.morph.status == fdaqc::Status::kSuccess);
    CHECK(m.morph.truncated_faces == 0);
    REQUIRE(m.morph.frames.size() == static_cast<size_t>(options.steps) + 1);
    CHECK(max_row_distance(m.morph.frames.front().vertices, mesh.vertices) < 1e-6 * size);
    CHECK(max_row_distance(m.morph.frames.back().vertices, m.mapping.map.mapped) < 1e-6 * size);
    const fdaqc::BoundaryPath path = fdaqc::boundary_path(sa, sb, m.mapping.registration);
    for (const auto& f : m.morph.frames) {
      CHECK(f.flipped_faces == 0);
      CHECK(f.boundary_in_order);
      // The boundary of f_τ is γ_τ, vertex for vertex in sample order.
      CHECK(max_row_distance(f.vertices(mesh.boundary_loop, Eigen::all), path.at(f.tau).points) <
            1e-12 * size);
    }
    // f_0 is conformal (the identity); f_1 has the map's own μ.
    CHECK(fdaqc::beltrami_stats(m.morph.frames.front().mu).max_abs < 1e-9);
    CHECK((m.morph.frames.back().mu - m.mapping.map.mu).cwiseAbs().maxCoeff() < 1e-6);
    for (const auto& t : m.morph.transitions) {
      const auto& a = m.morph.frames[static_cast<size_t>(t.from)];
      const auto& b = m.morph.frames[static_cast<size_t>(t.to)];
      CHECK(t.inverted_faces == 0);
      // ∫ Δ_A dA_k / A_k = A_{k+1} / A_k, and the mesh areas are the outline areas.
      CHECK(t.weighted_area_change == Approx(t.outline_area_ratio).epsilon(1e-9));
      CHECK(t.weighted_area_change == Approx(b.area / a.area).epsilon(1e-12));
      CHECK((t.area_change.array() > 0.0).all());
    }
  }
}

TEST_CASE("bad morph inputs give clear errors", "[morph]") {
  Plugins plugins;
  const auto leaf = passiflora("Pedu1_5_1");
  const auto sa = fdaqc::prepare_shape(leaf, 64, *plugins.p.mesher, false);
  auto systems = fdaqc::make_lbs_systems(sa, *plugins.p.beltrami_solver);
  fdaqc::MorphOptions options;
  options.steps = 0;
  CHECK_THROWS_WITH(fdaqc::morph_pair(sa, sa, *plugins.p.registrar, *plugins.p.overlap_corrector,
                                      systems, options),
                    Catch::Contains("steps must be at least 1, got 0"));
  options.steps = 2;
  options.truncate_to = 1.0;
  CHECK_THROWS_WITH(options.validate(), Catch::Contains("truncate_to must lie in (0, 1)"));
  options.truncate_to = 0.9;
  const fdaqc::BoundaryPath path(sa.curve, sa.curve.original.points, 0.0);
  const fdaqc::BeltramiField short_mu = fdaqc::BeltramiField::Zero(3);
  CHECK_THROWS_WITH(fdaqc::morph_frames(sa.mesh.mesh, short_mu, path, systems, options),
                    Catch::Contains("mu has 3 values for"));
  // A μ with a flipped face cannot be scaled to τ = 1: it is truncated and reported.
  fdaqc::BeltramiField mu = fdaqc::BeltramiField::Zero(sa.mesh.mesh.n_faces());
  mu(0) = fdaqc::Complex(1.5, 0.0);
  const fdaqc::MorphResult r = fdaqc::morph_frames(sa.mesh.mesh, mu, path, systems, options);
  CHECK(r.truncated_faces == 1);
  CHECK(r.status == fdaqc::Status::kFallback);
  CHECK_THAT(r.message, Catch::Contains("does not reproduce the map"));
}

TEST_CASE("an intermediate frame that folds is untangled with its boundary kept", "[morph]") {
  Plugins plugins;
  const auto leaf = passiflora("Pedu1_5_1");
  const auto sa = fdaqc::prepare_shape(leaf, 64, *plugins.p.mesher, false);
  auto systems = fdaqc::make_lbs_systems(sa, *plugins.p.beltrami_solver);
  const fdaqc::TriMesh& mesh = sa.mesh.mesh;
  // A wildly anisotropic μ (|μ| = 0.99, argument alternating by face) with the source outline
  // fixed: the discrete LBS solutions of τμ fold faces.
  fdaqc::BeltramiField mu(mesh.n_faces());
  for (Eigen::Index f = 0; f < mu.size(); ++f)
    mu(f) = std::polar(0.99, (f % 2 == 0 ? 0.0 : 0.5 * 3.14159265358979) + 0.37 * (f % 7));
  const fdaqc::BoundaryPath path(sa.curve, sa.curve.original.points, 0.0);
  fdaqc::MorphOptions options;
  options.steps = 4;
  options.untangle_rounds = 0;
  const fdaqc::MorphResult raw = fdaqc::morph_frames(mesh, mu, path, systems, options);
  int folded = 0;
  for (size_t k = 1; k + 1 < raw.frames.size(); ++k) folded += raw.frames[k].flipped_faces;
  REQUIRE(folded > 0);  // the construction does fold
  CHECK(!raw.bijective());
  options.untangle_rounds = 50;
  const fdaqc::MorphResult r = fdaqc::morph_frames(mesh, mu, path, systems, options);
  int untangled = 0;
  for (size_t k = 1; k + 1 < r.frames.size(); ++k) {
    const auto& f = r.frames[k];
    const auto& g = raw.frames[k];
    untangled += f.untangled_faces;
    if (g.flipped_faces == 0) {
      CHECK(f.untangled_faces == 0);
      CHECK(max_row_distance(f.vertices, g.vertices) == 0.0);  // untouched
    } else if (f.untangled_faces > 0) {
      CHECK(f.untangled_faces == g.flipped_faces);
      CHECK(f.flipped_faces == 0);
      CHECK(fdaqc::beltrami_stats(f.mu).flipped == 0);
      // The boundary is γ_τ exactly.
      CHECK(max_row_distance(f.vertices(mesh.boundary_loop, Eigen::all),
                             g.vertices(mesh.boundary_loop, Eigen::all)) == 0.0);
    }
  }
  CHECK(untangled > 0);
  options.untangle_rounds = -1;
  CHECK_THROWS_WITH(options.validate(), Catch::Contains("untangle_rounds must be >= 0"));
}
