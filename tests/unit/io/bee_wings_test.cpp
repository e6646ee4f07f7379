// The shipped honey bee wings (data/bee_wings): with the bee_wing preset every wing's outline is
// extracted, all 19 IdentiFly landmarks fall inside it, and its area is plausible.
#include <catch2/catch.hpp>

#include "../../test_support.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/io/image.h"

using namespace fdaqc;
using namespace fdaqc::io;

namespace {

double hull_area(const Points2& p) {
  // Andrew's monotone chain; only for the plausibility ratio below.
  std::vector<Vec2> pts;
  for (Eigen::Index i = 0; i < p.rows(); ++i) pts.emplace_back(p.row(i).transpose());
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vec2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  double a = 0.0;
  for (size_t i = 0; i + 1 < k; ++i) a += h[i].x() * h[i + 1].y() - h[i + 1].x() * h[i].y();
  return 0.5 * a;
}

}  // namespace

TEST_CASE("bee wings: every shipped wing yields an outline around its 19 landmarks", "[io]") {
  DatasetOptions options;
  options.image.preset = "bee_wing";
  DatasetReport report;
  const auto wings =
      load_dataset(test::source_path("data/bee_wings/manifest.csv"), options, &report);
  REQUIRE(wings.size() == 28);
  int at = 0, es = 0;
  for (size_t i = 0; i < wings.size(); ++i) {
    const Specimen& w = wings[i];
    INFO(w.id << ": " << report.specimens[i].summary());
    (w.label == "AT" ? at : es)++;
    REQUIRE(w.landmarks.size() == 19);
    REQUIRE(w.frame);
    CHECK(w.scale == 1.0);  // the manifest keeps pixels (the ES files have no resolution)
    // All 19 landmarks inside, at least 2 px from the margin (load_dataset checked "inside").
    for (Eigen::Index k = 0; k < 19; ++k)
      CHECK(signed_distance_to_outline(w.outline, w.landmarks.points.row(k).transpose()) > 2.0);
    // Plausible size: a forewing fills 40-62 % of its image and its landmarks' hull covers
    // 25-50 % of the wing (a wrong segmentation - background, veins only, a leg - breaks one).
    const double area = signed_area(w.outline);
    const double image_area = static_cast<double>(w.frame->width) * w.frame->height;
    CHECK(area / image_area > 0.40);
    CHECK(area / image_area < 0.62);
    const double ratio = hull_area(w.landmarks.points) / area;
    CHECK(ratio > 0.25);
    CHECK(ratio < 0.50);
    // The outline spans most of the wing length (tip to base) seen in the image.
    const double length = w.outline.points.col(0).maxCoeff() - w.outline.points.col(0).minCoeff();
    CHECK(length > 0.7 * w.frame->width);
    CHECK_FALSE(w.outline_reversed);
    validate_outline(w.outline, w.id);
  }
  CHECK(at == 23);
  CHECK(es == 5);
}

TEST_CASE("bee wings: the IdentiFly resolution gives millimetres", "[io]") {
  DatasetOptions options;
  options.image.preset = "bee_wing";
  SpecimenLoadNote note;
  const auto w = load_specimen(
      test::source_path("data/bee_wings/manifest_AT.csv").string() + "#AT-0001-031-003682-L",
      options, &note);
  CHECK(note.scale_source == "identifly");
  CHECK(w.scale == Approx(1000.0 / 94488.0));
  CHECK(w.frame->scale == w.scale);
  CHECK(w.label == "AT-0001");
  // A honey bee forewing is about 9 mm long and 17-20 mm² in area.
  const double length = w.outline.points.col(0).maxCoeff() - w.outline.points.col(0).minCoeff();
  CHECK(length == Approx(9.5).margin(1.0));
  CHECK(signed_area(w.outline) == Approx(18.5).margin(3.0));
  // Landmark 0 sits at pixel (218, 144): y_up = (320 - 1 - 144) · scale.
  CHECK(w.landmarks.points(0, 0) == Approx(218 * w.scale));
  CHECK(w.landmarks.points(0, 1) == Approx((319 - 144) * w.scale));
  const Vec2 px = specimen_to_pixel(*w.frame, w.landmarks.points.row(0).transpose());
  CHECK(px.x() == Approx(218.0));
  CHECK(px.y() == Approx(144.0));
}
