// Geometric computations do not depend on where a shape lies or on its units
// (docs/reliability.md): area, orientation, simplicity, validation, resampling, SRVF
// registration and meshing give the same answers for a shape scaled by 1e-12 ... 1e12 and moved
// by up to 1e12, to within the rounding of the input coordinates themselves.
#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/file_names.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/core/text.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/io/validation.h"
#include "fdaqc/pipeline/map_pair.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A smooth non-convex blob of radius about 1 (area A0), counter-clockwise.
ClosedCurve blob(int n) {
  ClosedCurve c;
  c.points.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    const double r = 1.0 + 0.3 * std::cos(3.0 * t) + 0.1 * std::sin(5.0 * t);
    c.points.row(i) << r * std::cos(t), r * std::sin(t);
  }
  return c;
}

ClosedCurve moved(const ClosedCurve& c, double scale, double offset) {
  ClosedCurve out = c;
  out.points = (c.points * scale).array() + offset;
  return out;
}

// The representation error of the moved input, relative to its size: an offset o at scale s
// rounds each coordinate by up to ulp(o)/2, i.e. ulp(o)/(2 s) of the unit shape.
double input_rounding(double scale, double offset) {
  const double o = std::abs(offset);
  return (o > 0.0 ? std::nextafter(o, 2.0 * o) - o : 0.0) / scale;
}

struct Case {
  double scale, offset;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (double s : {1e-12, 1e-6, 1.0, 1e6, 1e12})
    for (double ratio : {0.0, 1.0, 1e4, 1e8, 1e12}) {
      const double o = ratio * s;
      if (o <= 1e12 * (1.0 + 1e-9) || ratio == 0.0) out.push_back({s, ratio == 0.0 ? 0.0 : o});
    }
  out.push_back({1.0, -1e12});
  return out;
}

}  // namespace

TEST_CASE("area, orientation, simplicity and validation are invariant to position and units",
          "[core][coordinates]") {
  const ClosedCurve unit = blob(400);
  const double a0 = signed_area(unit);
  ClosedCurve figure_eight;
  figure_eight.points.resize(200, 2);
  for (int i = 0; i < 200; ++i) {
    const double t = 2.0 * kPi * i / 200;
    figure_eight.points.row(i) << std::sin(t), std::sin(t) * std::cos(t);
  }
  for (const Case c : cases()) {
    INFO("scale " << c.scale << ", offset " << c.offset);
    const ClosedCurve m = moved(unit, c.scale, c.offset);
    // Bound: perimeter × rounding, relative to the area (coherent worst case, ×10).
    const double tol = 1e-12 + 10.0 * perimeter(unit) * input_rounding(c.scale, c.offset) / a0;
    CHECK(signed_area(m) / (c.scale * c.scale) == Approx(a0).epsilon(tol));
    CHECK(((area_centroid(m) - Vec2::Constant(c.offset)) / c.scale - area_centroid(unit)).norm() <
          1e-12 + 10 * tol);
    ClosedCurve reversed = m;
    reverse_keep_start(reversed);
    ClosedCurve r1 = m;
    CHECK_FALSE(orient_counter_clockwise(r1));
    ClosedCurve r2 = reversed;
    CHECK(orient_counter_clockwise(r2));
    CHECK_FALSE(is_self_intersecting(m));
    CHECK(is_self_intersecting(moved(figure_eight, c.scale, c.offset)));
    CHECK_NOTHROW(validate_outline(m, "blob"));
    // Arc-length resampling commutes with the similarity.
    const ClosedCurve a = resample_arc_length(unit, 64);
    const ClosedCurve b = resample_arc_length(m, 64);
    const double err =
        ((b.points.array() - c.offset) / c.scale - a.points.array()).abs().maxCoeff();
    CHECK(err < 1e-12 + 100.0 * input_rounding(c.scale, c.offset));
  }
}

TEST_CASE("SRVF registration of a shape with its moved copy gives distance 0",
          "[core][coordinates]") {
  const auto& reg = builtin_registries();
  const auto registrar = reg.registrars.create("shift_sparse_dp");
  const SrvfCurve a = prepare_srvf_curve(blob(400), 100);
  for (const Case c : cases()) {
    INFO("scale " << c.scale << ", offset " << c.offset);
    const SrvfCurve b = prepare_srvf_curve(moved(blob(400), c.scale, c.offset), 100);
    const double d = registrar->register_pair(a, b).distance;
    // The copy differs from the original only by the rounding of its coordinates.
    CHECK(d < 1e-6 + 50.0 * input_rounding(c.scale, c.offset));
  }
}

TEST_CASE("meshing is invariant to position and units", "[core][coordinates]") {
  const auto& reg = builtin_registries();
  const auto mesher = reg.meshers.create("distmesh");
  Specimen s;
  s.id = "blob";
  s.outline = blob(400);
  const PreparedShape ref = prepare_shape(s, 64, *mesher, false);
  for (const Case c :
       {Case{1e-12, 0.0}, Case{1e12, 0.0}, Case{1.0, 1e6}, Case{1e-3, 1e3}, Case{1e6, 1e12}}) {
    INFO("scale " << c.scale << ", offset " << c.offset);
    Specimen t = s;
    t.outline = moved(s.outline, c.scale, c.offset);
    const PreparedShape p = prepare_shape(t, 64, *mesher, false);
    REQUIRE(p.mesh.mesh.n_vertices() == ref.mesh.mesh.n_vertices());
    CHECK(p.mesh.mesh.n_faces() == ref.mesh.mesh.n_faces());
    const double err =
        ((p.mesh.mesh.vertices.array() - c.offset) / c.scale - ref.mesh.mesh.vertices.array())
            .abs()
            .maxCoeff();
    CHECK(err < 1e-6);
    CHECK(p.mesh.quality.min_angle_deg == Approx(ref.mesh.quality.min_angle_deg).epsilon(1e-6));
  }
}

TEST_CASE("degenerate outlines are named", "[core][coordinates]") {
  auto rectangle = [](double w, double h, int per_side) {
    ClosedCurve c;
    c.points.resize(4 * per_side, 2);
    const Vec2 corner[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    for (int s = 0; s < 4; ++s)
      for (int k = 0; k < per_side; ++k)
        c.points.row(s * per_side + k) =
            corner[s] + (double(k) / per_side) * (corner[(s + 1) % 4] - corner[s]);
    return c;
  };
  auto message = [](const ClosedCurve& c) {
    try {
      validate_outline(c, "specimen 'x'");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(message(rectangle(1e6, 1, 10)),
             Catch::Matchers::Contains("specimen 'x': outline is a sliver"));
  CHECK(message(rectangle(100, 1, 10)).empty());
  CHECK_THAT(message(rectangle(1, 0, 10)), Catch::Matchers::Contains("fewer") ||
                                               Catch::Matchers::Contains("zero area") ||
                                               Catch::Matchers::Contains("distinct points"));
  ClosedCurve few = rectangle(1, 1, 2);
  CHECK_THAT(message(few), Catch::Matchers::Contains("8 distinct points; at least 16"));
}

TEST_CASE("file names from ids stay one path component", "[core][paths]") {
  CHECK(safe_file_name("Bone-1") == "Bone-1");
  CHECK(safe_file_name("../../userdata/notes") == "%2E.%2F..%2Fuserdata%2Fnotes");
  CHECK(safe_file_name("..") == "%2E.");
  CHECK(safe_file_name("a b\\c:d%") == "a%20b%5Cc%3Ad%25");
  CHECK(safe_file_name("nul.txt") == "%6Eul.txt");
  CHECK(safe_file_name("COM1") == "%43OM1");
  CHECK(safe_file_name("Ålesund") == "Ålesund");
  CHECK(safe_file_name(std::string("a\nb\x01")) == "a%0Ab%01");
  CHECK(safe_file_name("\xff") == "%FF");
  const std::string longer(400, 'x');
  CHECK(safe_file_name(longer).size() <= 150);
  CHECK(safe_file_name(longer) != safe_file_name(longer + "y"));
  for (const auto& id : {std::string("../x"), std::string("/etc/passwd"), std::string("a/../../b")})
    CHECK(safe_file_name(id).find('/') == std::string::npos);
  CHECK_THROWS_WITH(safe_file_names({"Wing", "wing"}, "m.csv"),
                    Catch::Matchers::Contains("ids 'Wing' and 'wing' give the same file name"));
  CHECK(safe_file_names({"a", "b"}, "m.csv").size() == 2);
}

TEST_CASE("UTF-8 is checked and messages quote short excerpts", "[core][text]") {
  CHECK_FALSE(first_invalid_utf8("plain ascii, Ålesund, 東京"));
  CHECK(first_invalid_utf8("ab\xC3") == 2u);         // truncated sequence
  CHECK(first_invalid_utf8("\xC0\xAF") == 0u);       // overlong '/'
  CHECK(first_invalid_utf8("x\xED\xA0\x80") == 1u);  // surrogate
  CHECK_THROWS_WITH(require_utf8("ok\nab\xE9z", "f.csv"),
                    Catch::Matchers::Contains("f.csv:2: not valid UTF-8 (byte 0xE9 at column 3"));
  CHECK(excerpt(std::string(1000000, 'a')).size() < 70);
  CHECK(excerpt("a\rb") == "a?b");
}

TEST_CASE("the landmark duplicate check finds the first coinciding pair of a large set",
          "[io][landmarks]") {
  Landmarks lm;
  const int n = 20000;
  lm.points.resize(n, 2);
  lm.missing.assign(n, false);
  for (int k = 0; k < n; ++k)  // distinct points on a spiral, many sharing an x column
    lm.points.row(k) << std::round(std::cos(k * 0.01) * k * 0.001 * 64) / 64.0,
        std::sin(k * 0.01) * k * 0.001 + k * 1e-7;
  CHECK_NOTHROW(io::check_duplicate_landmarks(lm, "s", 0.0));
  lm.points.row(17000) = lm.points.row(300);
  lm.points.row(19000) = lm.points.row(12000);
  CHECK_THROWS_WITH(io::check_duplicate_landmarks(lm, "s", 0.0),
                    Catch::Matchers::Contains("landmark index 300 and landmark index 17000"));
  // With a tolerance, a near pair counts; a missing landmark never does.
  Landmarks two;
  two.points.resize(3, 2);
  two.points << 0, 0, 5, 5, 0.05, 0;
  two.missing = {false, false, false};
  CHECK_NOTHROW(io::check_duplicate_landmarks(two, "s", 0.01));
  CHECK_THROWS_WITH(io::check_duplicate_landmarks(two, "s", 0.1),
                    Catch::Matchers::Contains("landmark index 0 and landmark index 2"));
  two.missing = {false, false, true};
  CHECK_NOTHROW(io::check_duplicate_landmarks(two, "s", 0.1));
}
