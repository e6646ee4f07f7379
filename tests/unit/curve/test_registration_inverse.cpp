// j → i derived from i → j (curve/registration_inverse.h) on real outlines: the derived warp is
// the inverse correspondence, it has the forward's value in the one SRVF model, and it is as good
// as registering j → i directly.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/registration_inverse.h"
#include "fdaqc/curve/warp.h"
#include "fdaqc/io/dataset.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

namespace {

using fdaqc::RegistrationResult;
using fdaqc::SrvfCurve;

SrvfCurve load_shape(const std::string& manifest_ref, int n) {
  const fdaqc::Specimen s =
      fdaqc::io::load_specimen(fdaqc::test::source_path(manifest_ref).string());
  return fdaqc::prepare_srvf_curve(s.outline, n);
}

// Distance between two parameters on the circle [0, 1).
double circular(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1.0 - d);
}

// The largest |a(b(t)) - t| over t = m/(4N), m = 0..4N-1 (samples and between), in samples:
// a = u_ij after b = u_ji tests the inverse on j's samples and between them, and the other way
// round on i's.
double round_trip_error(const RegistrationResult& a, const RegistrationResult& b) {
  const int n = b.n_samples;
  double worst = 0.0;
  for (int m = 0; m < 4 * n; ++m) {
    const double t = static_cast<double>(m) / (4 * n);
    worst = std::max(worst, circular(a.correspondence(b.correspondence(t)), t));
  }
  return worst * n;
}

// Pairs of real outlines: Kew leaves of several genera and MPEG-7 silhouettes.
const std::vector<std::pair<std::string, std::string>> kPairs = {
    {"data/kew_leaves/manifest.csv#Acer_Palmatum_27",
     "data/kew_leaves/manifest.csv#Acer_Palmatum_118"},
    {"data/kew_leaves/manifest.csv#Acer_Palmatum_203",
     "data/kew_leaves/manifest.csv#Acer_Palmatum_324"},
    {"data/mpeg7/manifest.csv#Bone-1", "data/mpeg7/manifest.csv#Bone-2"},
    {"data/mpeg7/manifest.csv#Heart-1", "data/mpeg7/manifest.csv#apple-1"},
    {"data/mpeg7/manifest.csv#fish-1", "data/mpeg7/manifest.csv#bell-1"},
};

}  // namespace

TEST_CASE("invert_registration inverts a constructed warp and checks its input",
          "[curve][inverse]") {
  // γ linear between knots on the target grid (a DP path at an integer start point): the
  // inverse is exact and inverting twice gives the warp back.
  const int n = 8;
  RegistrationResult r;
  r.n_samples = n;
  r.shift = 3.0 / n;
  r.rotation = 0.4;
  r.rotation_matrix << std::cos(0.4), -std::sin(0.4), std::sin(0.4), std::cos(0.4);
  // Path vertices (source index, target index): (0,0) (2,1) (3,3) (5,4) (8,8).
  r.gamma.resize(n + 1);
  r.gamma << 0, 0.5, 1, 3, 3.5, 4, 16.0 / 3, 20.0 / 3, 8;
  r.gamma /= n;
  r.inner_product = 0.9;
  r.distance = std::acos(0.9);
  const RegistrationResult inv = fdaqc::invert_registration(r);
  // Target sample 0 = forward target parameter 5/8 relative to the seed: between (3,3) and
  // (5,4)... target 5 is on the segment (5,4)->(8,8) at source 5 + 3/4 = 5.75.
  CHECK(inv.shift == Approx(5.75 / n).margin(1e-15));
  CHECK(inv.rotation == Approx(-0.4));
  CHECK((inv.rotation_matrix * r.rotation_matrix - Eigen::Matrix2d::Identity()).norm() < 1e-15);
  CHECK(inv.distance == r.distance);
  CHECK(inv.dp_calls == 0);
  CHECK(round_trip_error(r, inv) < 1e-12);
  CHECK(round_trip_error(inv, r) < 1e-12);
  const RegistrationResult back = fdaqc::invert_registration(inv);
  CHECK(circular(back.shift, r.shift) < 1e-12);
  CHECK((back.gamma - r.gamma).cwiseAbs().maxCoeff() < 1e-12);

  RegistrationResult bad = r;
  bad.gamma[4] = 0.1;  // decreasing
  CHECK_THROWS_AS(fdaqc::invert_registration(bad), fdaqc::InputError);
  bad = r;
  bad.gamma.resize(n);
  CHECK_THROWS_AS(fdaqc::invert_registration(bad), fdaqc::InputError);
  bad = r;
  bad.shift = std::nan("");
  CHECK_THROWS_AS(fdaqc::invert_registration(bad), fdaqc::InputError);
}

TEST_CASE("j -> i derived from i -> j on real outlines", "[curve][inverse][registrar]") {
  const auto& regs = fdaqc::builtin_registries();
  const int n = 200;
  const bool integer = GENERATE(true, false);
  // Integer start points (offset_candidates: 0): every knot of u_ij is a target sample, so the
  // inverse warp is exact. Continuous start points (the default): the target of i → j is j
  // re-sampled at s, which j → i, whose source is j's own samples, cannot reproduce.
  const auto registrar = regs.registrars.create(
      "shift_sparse_dp", YAML::Load(integer ? "{offset_candidates: 0}" : "{}"));
  for (const auto& [ref_i, ref_j] : kPairs) {
    const SrvfCurve ci = load_shape(ref_i, n), cj = load_shape(ref_j, n);
    const RegistrationResult ij = registrar->register_pair(ci, cj);
    const RegistrationResult ji = fdaqc::invert_registration(ij);
    const RegistrationResult direct = registrar->register_pair(cj, ci);
    INFO(ref_i << " -> " << ref_j << (integer ? " (integer start)" : " (continuous start)"));
    // The pair has one distance.
    CHECK(ji.distance == ij.distance);
    // The warp is a warp.
    REQUIRE(ji.gamma.size() == n + 1);
    CHECK(ji.gamma[0] == 0.0);
    CHECK(ji.gamma[n] == 1.0);
    for (int k = 0; k < n; ++k) CHECK(ji.gamma[k + 1] >= ji.gamma[k]);
    // Its correspondence is the inverse of i → j's.
    const double trip = std::max(round_trip_error(ij, ji), round_trip_error(ji, ij));
    CHECK(trip < (integer ? 1e-9 : 1.0));
    // Its value in the one SRVF model, evaluated with j → i's own roles (source j's samples,
    // target i): against i's cells at the continuous start s' (no re-sampling) it is the forward
    // value exactly when the start is an integer; with i re-sampled at s' (the registrars' model
    // for a continuous start) it differs by what re-sampling at a sub-sample offset changes.
    const fdaqc::WarpEvaluator cells(cj.q_complex, ci.q_complex);
    const double f_cells = cells.inner_product(ji.gamma, ji.shift, ji.rotation);
    const double f_model = fdaqc::evaluate_registration(ji, cj, ci);
    const double f_forward_check = fdaqc::evaluate_registration(ij, ci, cj);
    CHECK(f_forward_check == Approx(ij.inner_product).margin(1e-12));
    if (integer) {
      CHECK(f_cells == Approx(ij.inner_product).margin(1e-9));
    } else {
      // Measured on these pairs: |ΔF| ≤ 8.8e-3 (cells), ≤ 1.3e-2 (re-sampled), and a direct
      // registration j → i within 3.7e-3 rad of d_ij (either side): the registrar's own
      // asymmetry, which the derived direction removes (docs/registration.md).
      CHECK(std::abs(f_cells - ij.inner_product) < 0.02);
      CHECK(std::abs(f_model - ij.inner_product) < 0.02);
    }
    CHECK(std::abs(direct.distance - ji.distance) < 0.01);
    std::printf(
        "inverse %-5s %-22s -> %-22s d_ij %.9f  d_direct_ji %.9f  (direct - derived %+.2e)  "
        "F cells %+.2e  F resampled %+.2e  trip %.2e samples  s' %.4f samples\n",
        integer ? "int" : "cont", ref_i.substr(ref_i.find('#') + 1).c_str(),
        ref_j.substr(ref_j.find('#') + 1).c_str(), ij.distance, direct.distance,
        direct.distance - ji.distance, f_cells - ij.inner_product, f_model - ij.inner_product, trip,
        ji.shift * n);
  }
}
