// Image -> outline (docs/method.md §2) on synthetic images with known answers (area, centroid,
// holes, components, polarity, translation invariance) and on the shipped leaves and MPEG-7 shapes.
#include <catch2/catch.hpp>

#include <cmath>

#include "../../test_support.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/image.h"
#include "fdaqc/io/image_outline.h"
#include "io_test_helpers.h"

using namespace fdaqc;
using namespace fdaqc::io;
using Catch::Matchers::Contains;
using fdaqc::test::message_of;

namespace {

void draw_disk(GreyImage& img, double cx, double cy, double r, std::uint8_t value) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) img.at(x, y) = value;
}

void draw_rect(GreyImage& img, int x0, int y0, int w, int h, std::uint8_t value) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) img.at(x, y) = value;
}

long count_if(const GreyImage& img, bool (*pred)(std::uint8_t)) {
  long n = 0;
  for (auto v : img.pixels) n += pred(v);
  return n;
}

/// A shape with a hole, a concavity and a separate small blob, drawn at (ox, oy).
GreyImage test_shape(int w, int h, int ox, int oy) {
  GreyImage img(w, h, 0);
  draw_disk(img, ox + 40, oy + 40, 30, 255);
  draw_rect(img, ox + 40, oy + 20, 60, 25, 255);
  draw_disk(img, ox + 35, oy + 45, 8, 0);      // hole
  draw_rect(img, ox + 60, oy + 30, 30, 4, 0);  // notch wider than the closing disk
  draw_disk(img, ox + 110, oy + 90, 5, 255);   // separate small component
  return img;
}

double max_distance_to(const ClosedCurve& from, const ClosedCurve& to) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < from.size(); i += 7) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < to.size(); ++j)
      best = std::min(best, (from.points.row(i) - to.points.row(j)).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST_CASE("image outline: disk area, centroid and y-up frame", "[io]") {
  GreyImage img(120, 100, 0);
  draw_disk(img, 50.0, 30.0, 20.0, 255);
  const long pixels = count_if(img, [](std::uint8_t v) { return v > 127; });
  const ImageOutline out = outline_from_image(img, {}, "disk");
  CHECK(signed_area(out.outline) > 0.0);  // counter-clockwise
  CHECK(signed_area(out.outline) == Approx(static_cast<double>(pixels)).epsilon(0.01));
  CHECK(signed_area(out.outline) == Approx(M_PI * 400.0).epsilon(0.02));
  const Vec2 c = area_centroid(out.outline);
  CHECK(c.x() == Approx(50.0).margin(0.05));
  CHECK(c.y() == Approx(99.0 - 30.0).margin(0.05));  // y_up = (height - 1) - y_pixel
  CHECK(out.frame.width == 120);
  CHECK(out.frame.height == 100);
  CHECK(out.frame.image_path == "disk");
  CHECK(out.report.components == 1);
  CHECK(out.report.polarity == "light");
  CHECK(out.report.kept_area == pixels);
  CHECK_FALSE(out.report.touches_border);
  validate_outline(out.outline, "disk");
  const Vec2 back = specimen_to_pixel(out.frame, c);
  CHECK(back.y() == Approx(30.0).margin(0.05));
}

TEST_CASE("image outline: rectangle area on pixel edges or centres", "[io]") {
  GreyImage img(100, 80, 255);
  draw_rect(img, 20, 10, 40, 30, 0);  // dark object on a light background
  const ImageOutline edge = outline_from_image(img, {}, "rect");
  CHECK(edge.report.polarity == "dark");
  CHECK(signed_area(edge.outline) == Approx(1200.0).epsilon(0.01));
  ImageOutlineOptions centres;
  centres.pixel_edge = false;
  centres.contour_sigma = 0.0;
  const ImageOutline raw = outline_from_image(img, centres, "rect");
  CHECK(signed_area(raw.outline) == Approx(39.0 * 29.0));  // the polygon through pixel centres
  CHECK(raw.outline.points.col(0).minCoeff() == 20.0);
  CHECK(raw.outline.points.col(1).maxCoeff() == 79.0 - 10.0);
}

TEST_CASE("image outline: holes are filled, the largest component kept", "[io]") {
  GreyImage ring(100, 100, 0);
  draw_disk(ring, 50, 50, 30, 255);
  draw_disk(ring, 50, 50, 12, 0);
  draw_disk(ring, 90, 10, 4, 255);  // a second, smaller component
  GreyImage inner(100, 100, 0);
  draw_disk(inner, 50, 50, 12, 255);
  const ImageOutline out = outline_from_image(ring, {}, "ring");
  CHECK(out.report.components == 2);
  CHECK(static_cast<double>(out.report.filled_hole_area) ==
        Approx(static_cast<double>(count_if(inner, [](std::uint8_t v) {
          return v > 0;
        }))).epsilon(0.02));
  CHECK(signed_area(out.outline) == Approx(M_PI * 900.0).epsilon(0.02));
  CHECK(area_centroid(out.outline).x() == Approx(50.0).margin(0.1));
  ImageOutlineOptions keep_holes;
  keep_holes.fill_holes = false;
  CHECK(outline_from_image(ring, keep_holes, "ring").report.filled_hole_area == 0);
}

TEST_CASE("image outline: auto polarity gives the same outline for inverted images", "[io]") {
  GreyImage light(80, 60, 10);
  draw_disk(light, 40, 30, 15, 240);
  GreyImage dark = light;
  for (auto& v : dark.pixels) v = static_cast<std::uint8_t>(255 - v);
  const auto a = outline_from_image(light, {}, "light");
  const auto b = outline_from_image(dark, {}, "dark");
  CHECK(a.report.polarity == "light");
  CHECK(b.report.polarity == "dark");
  CHECK(a.outline.points == b.outline.points);
}

TEST_CASE("image outline: the result does not depend on where the object sits", "[io]") {
  const int dx = 67, dy = 81;
  const GreyImage a = test_shape(200, 150, 20, 30);
  const GreyImage b = test_shape(300, 260, 20 + dx, 30 + dy);
  const auto oa = outline_from_image(a, {}, "a");
  const auto ob = outline_from_image(b, {}, "b");
  REQUIRE(oa.outline.size() == ob.outline.size());
  Points2 moved = oa.outline.points;
  moved.col(0).array() += dx;
  moved.col(1).array() += (260 - 150) - dy;  // y_up shifts by the height change minus dy
  CHECK((moved - ob.outline.points).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(oa.report.components == 2);
  CHECK(oa.report.filled_hole_area > 150);

  // Same object touching the border vs. well inside: the part inside the image is the same.
  const auto wing =
      read_grey_image(test::source_path("data/bee_wings/images/AT-0001-031-003682-L.dw.png"));
  GreyImage padded(wing.width + 90, wing.height + 50, 0);
  for (int y = 0; y < padded.height; ++y)
    for (int x = 0; x < padded.width; ++x)  // border replication
      padded.at(x, y) =
          wing.at(std::clamp(x - 60, 0, wing.width - 1), std::clamp(y - 20, 0, wing.height - 1));
  const auto options = bee_wing_outline_options();
  const auto w0 = outline_from_image(wing, options, "wing");
  auto w1 = outline_from_image(padded, options, "padded");
  w1.outline.points.col(0).array() -= 60;
  w1.outline.points.col(1).array() -= (padded.height - wing.height) - 20;
  CHECK(signed_area(w1.outline) == Approx(signed_area(w0.outline)).epsilon(0.01));
  CHECK(max_distance_to(w0.outline, w1.outline) < 2.0);
  CHECK(max_distance_to(w1.outline, w0.outline) < 2.0);
}

TEST_CASE("image outline: thresholds, contrast cap, options", "[io]") {
  GreyImage faint(90, 70, 255);
  draw_disk(faint, 45, 35, 20, 245);
  ImageOutlineOptions o;
  o.threshold = "fixed";
  o.threshold_value = 254;
  o.polarity = "dark";
  o.min_contrast = 4;
  const auto out = outline_from_image(faint, o, "faint");
  CHECK(out.report.threshold_capped);
  CHECK(out.report.threshold == 251.0);
  CHECK(out.report.background_level == 255.0);
  CHECK(signed_area(out.outline) == Approx(M_PI * 400.0).epsilon(0.02));

  ImageOutlineOptions bad;
  bad.close_radius = -1;
  CHECK_THAT(message_of<ConfigError>([&] { outline_from_image(faint, bad, "x"); }),
             Contains("image.close_radius") && Contains("[0, 200]"));
  ImageOutlineOptions preset;
  preset.preset = "bee_wing";
  preset.smooth_radius = 7;  // an explicit value wins over the preset
  const auto r = preset.resolved();
  CHECK(r.threshold == "triangle");
  CHECK(r.polarity == "dark");
  CHECK(r.smooth_radius == 7);
  CHECK(r.open_radius == bee_wing_outline_options().open_radius);
  CHECK_FALSE(r.open_restore);
}

TEST_CASE("image outline: empty masks and unreadable files are refused", "[io]") {
  const GreyImage flat(50, 40, 200);
  CHECK_THAT(message_of<InputError>([&] { outline_from_image(flat, {}, "flat.png"); }),
             Contains("flat.png") && Contains("empty mask"));
  ImageOutlineOptions light;
  light.polarity = "light";
  CHECK_THAT(message_of<InputError>([&] { outline_from_image(flat, light, "flat.png"); }),
             Contains("flat.png") && Contains("covers the whole image"));
  test::TempDir dir("io-img");
  const auto text = test::write_text(dir.path(), "not_an_image.png", "hello, I am text\n");
  CHECK_THAT(message_of<IOError>([&] { outline_from_image(text); }),
             Contains("not_an_image.png") && Contains("not a readable image"));
  CHECK_THAT(message_of<IOError>([&] { outline_from_image(dir.path() / "missing.jpg"); }),
             Contains("missing.jpg") && Contains("not found"));
  CHECK_THAT(message_of<IOError>([&] { outline_from_image(dir.path()); }),
             Contains("is a directory"));
}

TEST_CASE("image outline: grey image write/read round trip", "[io]") {
  test::TempDir dir("io-img-rt");
  GreyImage img(31, 17, 3);
  draw_rect(img, 5, 4, 10, 6, 200);
  write_grey_image(dir.path() / "x.png", img);
  const GreyImage back = read_grey_image(dir.path() / "x.png");
  CHECK(back.width == 31);
  CHECK(back.pixels == img.pixels);
  CHECK_THAT(message_of<IOError>([&] { write_grey_image(dir.path() / "x.unknownext", img); }),
             Contains("x.unknownext"));
}

TEST_CASE("image outline: Kew leaf and MPEG-7 silhouettes", "[io]") {
  const auto leaf_path = test::source_path("data/kew_leaves/images/27.jpg");  // Acer palmatum
  const GreyImage leaf = read_grey_image(leaf_path);
  const long leaf_pixels = count_if(leaf, [](std::uint8_t v) { return v > 127; });
  const auto l = outline_from_image(leaf_path);
  CHECK(l.report.threshold == Approx(127).margin(3));  // mid-plateau, not Otsu's first level
  CHECK(signed_area(l.outline) == Approx(static_cast<double>(leaf_pixels)).epsilon(0.01));
  validate_outline(l.outline, leaf_path.string());

  const auto fly = outline_from_image(test::source_path("data/mpeg7/images/butterfly-1.png"));
  CHECK(fly.report.components == 4);  // body, wings and antennae pieces
  CHECK(fly.report.filled_hole_area > 10000);
  CHECK(fly.report.kept_area > 100000);
  validate_outline(fly.outline, "butterfly-1");
  for (const char* f : {"Bone-1.png", "Heart-1.png", "apple-1.png", "key-1.png"}) {
    const auto o = outline_from_image(test::source_path(std::string("data/mpeg7/images/") + f));
    CHECK(o.report.components >= 1);
    validate_outline(o.outline, f);
    CHECK(signed_area(o.outline) == Approx(static_cast<double>(o.report.kept_area)).epsilon(0.01));
  }
}
