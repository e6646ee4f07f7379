// Validation rules of docs/method.md §2 beyond one outline: landmarks inside and away from the
// boundary (with the three policies), duplicates, missing landmarks, counts across specimens.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "fdaqc/core/errors.h"
#include "fdaqc/io/validation.h"
#include "io_test_helpers.h"

using namespace fdaqc;
using namespace fdaqc::io;
using Catch::Matchers::Contains;
using fdaqc::test::message_of;

namespace {

ClosedCurve square(double side, int per_side = 8) {
  // CCW square [0, side]^2 with per_side points per side.
  ClosedCurve c;
  c.points.resize(4 * per_side, 2);
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < per_side; ++i) {
      const double t = side * i / per_side;
      Vec2 p = s == 0   ? Vec2(t, 0)
               : s == 1 ? Vec2(side, t)
               : s == 2 ? Vec2(side - t, side)
                        : Vec2(0, side - t);
      c.points.row(s * per_side + i) = p.transpose();
    }
  return c;
}

Landmarks make(std::initializer_list<Vec2> pts) {
  Landmarks lm;
  lm.points.resize(static_cast<Eigen::Index>(pts.size()), 2);
  Eigen::Index k = 0;
  for (const auto& p : pts) lm.points.row(k++) = p.transpose();
  lm.missing.assign(pts.size(), false);
  return lm;
}

}  // namespace

TEST_CASE("normalize_outline removes duplicates and maps indices", "[io]") {
  ClosedCurve c;
  c.points.resize(6, 2);
  c.points << 0, 0, 1, 0, 1, 0, 1, 1, 0, 1, 0, 0;  // repeated point and repeated closing point
  const auto map = normalize_outline(c);
  CHECK(c.size() == 4);
  CHECK(map == std::vector<int>{0, 1, 1, 2, 3, 0});
}

TEST_CASE("signed distance to an outline", "[io]") {
  const ClosedCurve sq = square(10.0);
  int v = -1;
  CHECK(signed_distance_to_outline(sq, Vec2(5, 3), &v) == Approx(3.0));
  CHECK(v == 4);  // vertex (5, 0)
  CHECK(signed_distance_to_outline(sq, Vec2(12, 5)) == Approx(-2.0));
}

TEST_CASE("landmarks: inside, outside, near the boundary", "[io]") {
  const ClosedCurve sq = square(10.0);
  Landmarks ok = make({Vec2(5, 5), Vec2(2, 3)});
  CHECK(check_landmarks(sq, ok, "spec A").empty());

  Landmarks outside = make({Vec2(5, 5), Vec2(12, 5)});
  CHECK_THAT(message_of<InputError>([&] { check_landmarks(sq, outside, "spec A"); }),
             Contains("spec A: landmark index 1") && Contains("outside the outline") &&
                 Contains("2 from it"));

  LandmarkCheckOptions near;
  near.near_boundary = "error";
  near.min_boundary_distance = 1.0;
  Landmarks close = make({Vec2(5, 5), Vec2(5, 0.4)});
  CHECK_THAT(message_of<InputError>([&] { check_landmarks(sq, close, "spec B", near); }),
             Contains("spec B: landmark index 1") && Contains("0.4 from the outline") &&
                 Contains("min_boundary_distance 1"));

  near.near_boundary = "boundary";
  Landmarks snap = close;
  const auto changes = check_landmarks(sq, snap, "spec B", near);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].landmark == 1);
  CHECK(changes[0].action == "boundary");
  CHECK(changes[0].distance == Approx(0.4));
  CHECK(snap.points(1, 1) == Approx(0.0).margin(1e-12));
  CHECK(snap.points(1, 0) == Approx(5.0));

  near.near_boundary = "move_inside";
  Landmarks moved = close;
  const auto m = check_landmarks(sq, moved, "spec B", near);
  REQUIRE(m.size() == 1);
  CHECK(moved.points(1, 1) == Approx(1.0));
  CHECK(signed_distance_to_outline(sq, moved.points.row(1).transpose()) >= 1.0 - 1e-9);

  // Slightly outside: allowed up to max_outside_distance, then moved; beyond it, an error.
  near.max_outside_distance = 0.5;
  Landmarks out_a_bit = make({Vec2(5, -0.3)});
  CHECK(check_landmarks(sq, out_a_bit, "spec C", near).size() == 1);
  CHECK(out_a_bit.points(0, 1) == Approx(1.0));
  Landmarks out_far = make({Vec2(5, -0.7)});
  CHECK_THAT(message_of<InputError>([&] { check_landmarks(sq, out_far, "spec C", near); }),
             Contains("spec C: landmark index 0") && Contains("outside"));

  // Too thin to move inside.
  near.min_boundary_distance = 6.0;
  Landmarks thin = make({Vec2(5, 5)});
  CHECK_THAT(message_of<InputError>([&] { check_landmarks(sq, thin, "spec D", near); }),
             Contains("spec D: landmark index 0") && Contains("cannot be moved"));
}

TEST_CASE("landmarks on the outline are moved inside by the stated rule instead of refused",
          "[io]") {
  const ClosedCurve sq = square(10.0);  // perimeter 40: the tolerance is 0.0025 * 40 = 0.1
  // Exactly on an edge, exactly on a vertex, and 0.05 outside (rounding of a margin landmark).
  Landmarks on = make({Vec2(5, 0), Vec2(10, 10), Vec2(3, -0.05), Vec2(5, 5)});
  const auto changes = check_landmarks(sq, on, "wing");
  REQUIRE(changes.size() == 3);
  for (int k = 0; k < 3; ++k) {
    CHECK(changes[static_cast<size_t>(k)].action == "move_inside");
    // Moved to the tolerance distance (0.1) inside, along the inward normal.
    CHECK(signed_distance_to_outline(sq, on.points.row(k).transpose()) >= 0.1 - 1e-9);
  }
  CHECK(on.points(0, 0) == Approx(5.0));
  CHECK(on.points(0, 1) == Approx(0.1));
  CHECK(on.points(2, 1) == Approx(0.1));
  // The corner moves along the bisector, at least 0.1 from both edges (the first step of
  // 0.1 along it is 0.071 from them, the next, 0.15, is 0.106).
  CHECK(on.points(1, 0) == Approx(on.points(1, 1)));
  CHECK(on.points(1, 0) == Approx(10.0 - 0.15 / std::sqrt(2.0)));
  CHECK(on.points(3, 0) == 5.0);  // an interior landmark is not touched
  CHECK(on.points(3, 1) == 5.0);
  // Beyond the tolerance it is an error that names the option.
  Landmarks out = make({Vec2(5, -0.2)});
  CHECK_THAT(
      message_of<InputError>([&] { check_landmarks(sq, out, "wing"); }),
      Contains("outside the outline") && Contains("dataset.loading.landmarks.outline_tolerance"));
  // "boundary" keeps it on the outline; "error" refuses it, naming the key that accepts it.
  LandmarkCheckOptions keep;
  keep.near_boundary = "boundary";
  Landmarks kept = make({Vec2(5, 0)});
  REQUIRE(check_landmarks(sq, kept, "wing", keep).size() == 1);
  CHECK(kept.points(0, 1) == Approx(0.0).margin(1e-12));
  keep.near_boundary = "error";
  Landmarks refused = make({Vec2(5, 0)});
  CHECK_THAT(
      message_of<InputError>([&] { check_landmarks(sq, refused, "wing", keep); }),
      Contains("lies on the outline") && Contains("dataset.loading.landmarks.near_boundary"));
}

TEST_CASE("landmarks: missing, non-finite, duplicates", "[io]") {
  const ClosedCurve sq = square(10.0);
  Landmarks missing = make({Vec2(5, 5), Vec2(1, 1)});
  missing.missing[1] = true;
  missing.points.row(1).setConstant(std::numeric_limits<double>::quiet_NaN());
  missing.names = {"a", "b"};
  CHECK_THAT(message_of<InputError>([&] { check_landmarks(sq, missing, "w1"); }),
             Contains("w1: landmark index 1 (b) is missing"));
  LandmarkCheckOptions allow;
  allow.missing = "allow";
  CHECK(check_landmarks(sq, missing, "w1", allow).empty());

  Landmarks nan = make({Vec2(5, 5), Vec2(std::nan(""), 1)});
  CHECK_THAT(message_of<InputError>([&] { check_landmarks(sq, nan, "w2"); }),
             Contains("w2: landmark index 1 has non-finite coordinates"));

  Landmarks dup = make({Vec2(5, 5), Vec2(2, 2), Vec2(5, 5)});
  CHECK_THAT(message_of<InputError>([&] { check_landmarks(sq, dup, "w3"); }),
             Contains("w3: landmark index 0 and landmark index 2 coincide at (5, 5)"));
  Landmarks near_dup = make({Vec2(5, 5), Vec2(5.001, 5)});
  CHECK_NOTHROW(check_duplicate_landmarks(near_dup, "w4"));
  CHECK_THAT(message_of<InputError>([&] { check_duplicate_landmarks(near_dup, "w4", 0.01); }),
             Contains("w4") && Contains("closer than 0.01"));
}

TEST_CASE("landmark counts must agree between specimens", "[io]") {
  Specimen a, b;
  a.id = "a";
  b.id = "b";
  a.landmarks = make({Vec2(1, 1), Vec2(2, 2)});
  b.landmarks = make({Vec2(1, 1)});
  CHECK_THAT(message_of<InputError>([&] {
               check_landmark_counts({a, b});
             }),
             Contains("specimen 'b' has 1 landmarks but specimen 'a' has 2"));
  b.landmarks = a.landmarks;
  b.outline_landmark_indices = {3};
  CHECK_THAT(message_of<InputError>([&] {
               check_landmark_counts({a, b});
             }),
             Contains("'b' has 1 outline landmarks"));
  CHECK_NOTHROW(check_landmark_counts({}));
}
