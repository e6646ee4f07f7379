#pragma once
// Input validation rules of docs/method.md §2 that go beyond one outline (validate_outline() in
// core/closed_curve.h covers too few points, non-finite, zero area and self-intersection):
// landmarks inside the shape and away from its boundary, duplicate and missing landmarks, and
// landmark counts across specimens. Every failure is an InputError naming the specimen (or
// file) and the landmark; nothing here returns NaN.
#include <string>
#include <vector>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/landmarks.h"
#include "fdaqc/core/options.h"
#include "fdaqc/core/specimen.h"

namespace fdaqc::io {

/// Removes exactly repeated consecutive points and a repeated closing point, in place.
/// Returns, for every input index i, the index of the point that represents it afterwards,
/// so that landmarks given as outline indices can be re-mapped.
std::vector<int> normalize_outline(ClosedCurve& curve);

struct LandmarkCheckOptions {
  // A landmark closer than this to the outline (in specimen units) counts as "near the
  // boundary" (docs/method.md: half a mesh edge; the pipeline sets it once the mesh size is known).
  double min_boundary_distance = 0.0;
  // What to do with a landmark on the outline (digitised onto the margin), outside it by at most
  // outline_tolerance, or nearer than min_boundary_distance: "move_inside" (the default: moved
  // inward along the outline's normal to max(min_boundary_distance, outline_tolerance) from it,
  // so that it stays an interior constraint of the map), "boundary" (snapped onto the outline: a
  // boundary landmark), or "error".
  std::string near_boundary = "move_inside";
  // How far outside the outline a landmark may lie and still count as on it, as a fraction of
  // the outline's perimeter (0.0025 = half a boundary sample spacing at 200 samples). Further
  // outside is an error whatever near_boundary says (unless max_outside_distance is larger).
  double outline_tolerance = 0.0025;
  // The same limit in specimen units; the larger of the two applies.
  double max_outside_distance = 0.0;
  // Two landmarks closer than this are duplicates (0 = only identical coordinates).
  double duplicate_tolerance = 0.0;
  // Missing landmarks (TPS -1 -1, NA in CSV): "error" or "allow" (skipped by the checks).
  std::string missing = "error";

  template <class V>
  void visit(V& v) {
    v.field("min_boundary_distance", min_boundary_distance,
            "landmarks closer than this to the outline are near the boundary",
            config::Range{0.0, 1e300});
    v.choice("near_boundary", near_boundary,
             "policy for landmarks on, just outside or near the outline",
             {"move_inside", "boundary", "error"});
    v.field("outline_tolerance", outline_tolerance,
            "landmarks outside by at most this fraction of the perimeter count as on the outline",
            config::Range{0.0, 0.5});
    v.field("max_outside_distance", max_outside_distance,
            "landmarks further outside than this (and than outline_tolerance) are errors",
            config::Range{0.0, 1e300});
    v.field("duplicate_tolerance", duplicate_tolerance,
            "distance below which two landmarks "
            "are duplicates",
            config::Range{0.0, 1e300});
    v.choice("missing", missing, "policy for missing landmarks", {"error", "allow"});
  }
};

/// What check_landmarks() did to one landmark.
struct LandmarkAdjustment {
  int landmark = 0;       ///< 0-based landmark index
  std::string action;     ///< "boundary" (snapped onto the outline) or "move_inside"
  double distance = 0.0;  ///< signed distance to the outline before (negative = outside)
  Vec2 before = Vec2::Zero();
  Vec2 after = Vec2::Zero();
  int nearest_vertex = 0;  ///< outline vertex nearest to the landmark before the change
};

/// Signed distance from p to the closed polygon: positive inside, negative outside, 0 on it.
/// `nearest_vertex` (optional) receives the index of the outline vertex nearest to p.
double signed_distance_to_outline(const ClosedCurve& outline, const Vec2& p,
                                  int* nearest_vertex = nullptr);

/// Checks every landmark against the outline (which must be valid, see validate_outline()):
/// finite (unless flagged missing), missing allowed by the options, inside the outline and at
/// least min_boundary_distance from it. Landmarks on the outline, near it, or outside by at most
/// max(outline_tolerance · perimeter, max_outside_distance) are handled by
/// options.near_boundary; the landmarks are changed in place and every change is returned.
/// Duplicates are checked too (check_duplicate_landmarks). Throws InputError "<what>: landmark
/// index k ..." for every violation, and for a move_inside that cannot find a point far enough from
/// the boundary (a part of the shape thinner than twice the distance).
std::vector<LandmarkAdjustment> check_landmarks(const ClosedCurve& outline, Landmarks& landmarks,
                                                const std::string& what,
                                                const LandmarkCheckOptions& options = {});

/// Throws InputError "<what>: landmark indices i and j coincide ..." if two non-missing
/// landmarks are within `tolerance` of each other (identical when tolerance is 0).
void check_duplicate_landmarks(const Landmarks& landmarks, const std::string& what,
                               double tolerance = 0.0);

/// Throws InputError naming both specimens if their landmark counts differ (the QC map pairs
/// landmark k of one specimen with landmark k of the other), or if outline landmark counts
/// differ. An empty list passes.
void check_landmark_counts(const std::vector<Specimen>& specimens);

}  // namespace fdaqc::io
