// Stored results of every shipped overlap corrector on real pairs whose harmonic (μ = 0) map
// folds (paper §3.1 overlap correction, docs/qc.md "Overlap correction"). The values were
// recorded with the correction loop as it stood before the correctors became strategies
// (docs/extending.md); any change of a corrector's μ-update, of the shared loop or of its
// stopping rules changes a branch, an iteration count, a flipped count or d_QC here. The two
// "untangled" rows were re-recorded when the untangler moved from gradient descent to damped
// Newton steps with a smoothing pass (qc/untangle.cpp): the same branches, iterations and
// flipped counts; d_QC −8e-5 and +0.058 (one of the larger changes: over the 1,027 maps of the
// 48 Kew leaves that both versions untangle, mean d_QC 0.4902 → 0.4904, lower in 470). They run on
// the uniform mesh and without the early infeasibility test (both added later, both off in the
// paper's algorithm); test_feasibility.cpp covers the test itself. Tagged [slow]: under the
// sanitizers they take over a minute each and run the same corrector code as the [overlap]
// conformance cases on small meshes, so the sanitizer pass leaves them to the Release pass.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include <yaml-cpp/yaml.h>

#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/map_pair.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

namespace {

struct Expected {
  const char* corrector;
  const char* branch;
  int iterations;
  int log_size;
  int flipped;
  double d_qc;        // mean |μ| of the final map (paper eq. dqc)
  double max_abs_mu;  // over faces with finite μ
  double mu_sum;      // Σ Re μ + Σ Im μ over the faces: a checksum of the whole field
};

// A pair as configs/experiments/bee_wings_analysis.yaml (bee wings: 200 samples, the 19 vein
// landmarks as hard constraints) or kew_leaves_analysis.yaml (200 samples, opening radius 3,
// no landmarks) load it.
struct Case {
  std::string source, target;
  bool bee_wing = false;
};

fdaqc::PreparedShape prepared(const Case& c, const std::string& id) {
  fdaqc::io::DatasetOptions loading;
  if (c.bee_wing)
    loading.image.preset = "bee_wing";
  else
    loading.image.open_radius = 3;
  const std::string manifest =
      c.bee_wing ? "data/bee_wings/manifest.csv" : "data/kew_leaves/manifest.csv";
  const auto spec =
      fdaqc::io::load_specimen(fdaqc::test::source_path(manifest).string() + "#" + id, loading);
  // The uniform mesh these values were recorded on (no narrow-part seeds).
  const auto mesher =
      fdaqc::builtin_registries().meshers.create("distmesh", YAML::Load("{narrow_width: 0}"));
  return fdaqc::prepare_shape(spec, 200, *mesher, c.bee_wing);
}

double mu_checksum(const fdaqc::BeltramiField& mu) {
  double s = 0.0;
  for (Eigen::Index t = 0; t < mu.size(); ++t)
    if (std::isfinite(mu[t].real()) && std::isfinite(mu[t].imag()))
      s += mu[t].real() + mu[t].imag();
  return s;
}

void check_case(const Case& c, const std::vector<Expected>& expected) {
  const auto& regs = fdaqc::builtin_registries();
  const auto a = prepared(c, c.source);
  const auto b = prepared(c, c.target);
  const auto solver = regs.beltrami_solvers.create("lbs_cholmod");
  // Integer start points (the registration these values were recorded with): the test pins
  // the correctors, not the registration (docs/registration.md, "Continuous start point").
  const auto registrar =
      regs.registrars.create("shift_sparse_dp", YAML::Load("{offset_candidates: 0}"));
  auto systems = fdaqc::make_lbs_systems(a, *solver);
  for (const Expected& e : expected) {
    DYNAMIC_SECTION(c.source << " -> " << c.target << " with " << e.corrector) {
      // The loop as recorded: no early infeasibility test (the paper's; `none` has no options).
      const auto corrector = std::string(e.corrector) == "none"
                                 ? regs.overlap_correctors.create(e.corrector)
                                 : regs.overlap_correctors.create(
                                       e.corrector, YAML::Load("{infeasibility_test: false}"));
      const auto m = fdaqc::map_pair(a, b, *registrar, *corrector, systems);
      INFO(m.map.message);
      CHECK(m.map.log[0].flipped_faces > 0);  // the harmonic map folds
      CHECK(m.map.branch == e.branch);
      CHECK(m.map.iterations == e.iterations);
      CHECK(static_cast<int>(m.map.log.size()) == e.log_size);
      CHECK(m.map.flipped_faces == e.flipped);
      CHECK(std::abs(m.map.mean_abs_mu - e.d_qc) < 1e-12);
      CHECK(std::abs(m.map.max_abs_mu - e.max_abs_mu) < 1e-12);
      CHECK(std::abs(mu_checksum(m.map.mu) - e.mu_sum) < 1e-9);
    }
  }
}

}  // namespace

TEST_CASE("the shipped correctors reproduce their stored results on folding bee wing pairs",
          "[e2e][overlap][slow]") {
  // Needs 17 truncate_smooth iterations (configs/experiments/ablation_bee_wing_correctors.yaml).
  check_case(
      {"AT-0001-031-003682-L", "AT-0003-066-003677-L", true},
      {
          {"truncate_smooth", "corrected", 17, 18, 0, 0.11241098501572958, 0.99550843837996905,
           204.06162877983917},
          {"truncate_only", "corrected", 2, 3, 0, 0.062150926326509634, 0.99978580749865875,
           202.64543126838495},
          {"laplacian_smooth", "corrected", 1, 2, 0, 0.064293840048477213, 0.72919907314183585,
           201.06982682189172},
          {"none", "none", 0, 1, 1, 0.062136236886342344, 1.3461183115529034, 202.81278459483477},
      });
  // A Spanish wing: truncate_smooth reaches its cap and relaxes the landmarks.
  check_case(
      {"AT-0001-031-003682-L", "ES-0014-2103-1-f", true},
      {
          {"truncate_smooth", "fallback_soft_landmarks", 100, 102, 0, 0.62741864828734706,
           0.91159981110711163, -521.42822704102866},
          {"truncate_only", "fallback_soft_landmarks", 100, 102, 3, 0.20940809775408142,
           1.0156698681345455, -249.25724940926435},
          {"laplacian_smooth", "untangled", 14, 16, 0, 0.26120007744306384, 0.98249993782650469,
           -361.24877013698716},
          {"none", "none", 0, 1, 34, 0.21413391855686864, 64.920093782023571, -116.62839589976545},
      });
}

TEST_CASE("the shipped correctors reproduce their stored results on folding Kew leaf pairs",
          "[e2e][overlap][slow]") {
  // A lobed maple onto a birch: truncate_smooth stays at its cap, laplacian_smooth untangles.
  check_case(
      {"Acer_Palmatum_27", "Betula_Pendula_339", false},
      {
          {"truncate_smooth", "cap", 100, 101, 17, 0.84705313645413582, 1.3912487735146746,
           -170.63433210977598},
          {"truncate_only", "corrected", 15, 16, 0, 0.52016427087736661, 0.9999949732893918,
           -186.02322564230681},
          {"laplacian_smooth", "untangled", 6, 8, 0, 0.57404602118578818, 0.99237916394096171,
           -197.13713001131347},
          {"none", "none", 0, 1, 10, 0.52175465632963913, 1.347997176795324, -186.79298630332408},
      });
  // laplacian_smooth stalls with flips left (no landmarks to relax: cap).
  check_case(
      {"Acer_Palmatum_27", "Ilex_Aquifolium_155", false},
      {
          {"truncate_smooth", "corrected", 21, 22, 0, 0.75911936031522687, 0.99691048933078052,
           10.18270470412406},
          {"truncate_only", "corrected", 27, 28, 0, 0.59014095352865492, 0.99999999999990175,
           26.013621495479981},
          {"laplacian_smooth", "cap", 8, 9, 19, 0.64994678526552663, 1.3040531620942679,
           20.051009232787614},
          {"none", "none", 0, 1, 38, 0.5946951412722209, 2.1157033099992417, 22.440917295916467},
      });
}
