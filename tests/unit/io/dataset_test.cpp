// Dataset manifests (docs/method.md §2): every source kind, orientation and index re-mapping, y-up
// and scale, the shipped collections, and manifest:line in every error.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "../../test_support.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/io/image.h"
#include "fdaqc/io/outline_csv.h"
#include "io_test_helpers.h"

using namespace fdaqc;
using namespace fdaqc::io;
using Catch::Matchers::Contains;
using fdaqc::test::message_of;
using fdaqc::test::write_text;

namespace {

/// A clockwise 20-gon (circle of radius 10 around (50, 50)) as "x,y" lines.
std::string clockwise_circle_csv(double cx = 50, double cy = 50, double r = 10, int n = 20) {
  std::string s = "x,y\n";
  for (int i = 0; i < n; ++i) {
    const double a = -2.0 * M_PI * i / n;
    s += std::to_string(cx + r * std::cos(a)) + "," + std::to_string(cy + r * std::sin(a)) + "\n";
  }
  return s;
}

}  // namespace

TEST_CASE("manifest: CSV outlines, reversal and outline landmark re-mapping", "[io]") {
  test::TempDir dir("io-ds-csv");
  write_text(dir.path(), "c.csv", clockwise_circle_csv());
  write_text(dir.path(), "idx.csv", "id,landmark_idx,point_idx\nc,0,0\nc,1,5\n");
  write_text(dir.path(), "lm.csv", "id,x1,y1,x2,y2\nc,50,50,52,49\n");
  const auto manifest = write_text(dir.path(), "m.csv",
                                   "id,outline,landmarks,label,outline_landmarks\n"
                                   "c,c.csv,lm.csv,g1,idx.csv\n");
  DatasetReport report;
  const auto specimens = load_dataset(manifest, {}, &report);
  REQUIRE(specimens.size() == 1);
  const Specimen& s = specimens[0];
  CHECK(s.id == "c");
  CHECK(s.label == "g1");
  CHECK(s.outline_reversed);
  CHECK(signed_area(s.outline) > 0.0);
  REQUIRE(s.outline_landmark_indices.size() == 2);
  CHECK(s.outline_landmark_indices[0] == 0);
  CHECK(s.outline_landmark_indices[1] == 15);  // (20 - 5) % 20
  // The re-mapped index still points at the same coordinates as in the file.
  CHECK(s.outline.points(15, 0) == Approx(50 + 10 * std::cos(-2.0 * M_PI * 5 / 20)));
  CHECK(s.landmarks.size() == 2);
  CHECK(s.landmarks.points(1, 0) == 52.0);  // CSV landmarks next to a CSV outline: as is
  CHECK_FALSE(s.frame);
  REQUIRE(report.specimens.size() == 1);
  CHECK_THAT(report.lines()[0], Contains("outline reversed to CCW"));
}

TEST_CASE("manifest: image outlines with pixel-coordinate landmarks, scale", "[io]") {
  test::TempDir dir("io-ds-img");
  GreyImage img(80, 60, 0);
  for (int y = 10; y < 40; ++y)
    for (int x = 20; x < 60; ++x) img.at(x, y) = 255;
  write_grey_image(dir.path() / "r.png", img);
  write_text(dir.path(), "lm.csv", "r,30,15,50,35\n");  // pixel coordinates, y down
  const auto manifest =
      write_text(dir.path(), "m.csv", "id,outline,landmarks,label,scale\nr,r.png,lm.csv,a,0.5\n");
  const auto s = load_dataset(manifest).front();
  REQUIRE(s.frame);
  CHECK(s.frame->height == 60);
  CHECK(s.frame->scale == 0.5);
  CHECK(s.scale == 0.5);
  CHECK(s.landmarks.points(0, 0) == 15.0);             // 30 px · 0.5
  CHECK(s.landmarks.points(0, 1) == (59 - 15) * 0.5);  // y_up = (h - 1) - y, then scaled
  CHECK(signed_area(s.outline) == Approx(40 * 30 * 0.25).epsilon(0.01));
  const Vec2 px = specimen_to_pixel(*s.frame, s.landmarks.points.row(1).transpose());
  CHECK(px.x() == Approx(50.0));
  CHECK(px.y() == Approx(35.0));
}

TEST_CASE("manifest: TPS records for outline and landmarks", "[io]") {
  test::TempDir dir("io-ds-tps");
  std::string tps;
  for (int r = 0; r < 2; ++r) {
    tps += "LM=2\n4 5\n6 4\nOUTLINES=1\nPOINTS=20\n";
    for (int i = 0; i < 20; ++i) {
      const double a = 2.0 * M_PI * i / 20;
      tps += std::to_string(5 + 3 * std::cos(a)) + " " + std::to_string(5 + 3 * std::sin(a)) + "\n";
    }
    tps += "ID=w" + std::to_string(r) + "\nSCALE=" + (r == 0 ? "2" : "") + "\n";
  }
  write_text(dir.path(), "w.tps", tps);
  const auto manifest = write_text(dir.path(), "m.csv",
                                   "id,outline,landmarks\nw0,w.tps#w0,w.tps\nw1,w.tps#1,w.tps\n");
  DatasetOptions o;
  o.mixed_units = "allow";
  DatasetReport report;
  const auto s = load_dataset(manifest, o, &report);
  REQUIRE(s.size() == 2);
  CHECK(s[0].scale == 2.0);
  CHECK(report.specimens[0].scale_source == "tps");
  CHECK(s[0].landmarks.points(0, 0) == 8.0);  // LM 4 · SCALE 2, from the outline's record
  CHECK(s[1].landmarks.points(0, 0) == 4.0);  // empty SCALE=: unscaled
  CHECK(signed_area(s[0].outline) == Approx(4 * signed_area(s[1].outline)));
  CHECK_THAT(
      message_of<InputError>([&] { load_dataset(manifest); }),
      Contains("m.csv: mixed units") && Contains("'w0' (line 2)") && Contains("'w1' (line 3)"));
  const auto conflict = write_text(dir.path(), "c.csv", "id,outline,scale\nw0,w.tps#w0,3\n");
  CHECK_THAT(
      message_of<InputError>([&] { load_dataset(conflict); }),
      Contains("c.csv:2: specimen 'w0'") && Contains("conflicts with the TPS record's SCALE="));
  const auto lm0 = load_specimen((dir.path() / "w.tps#1").string());
  CHECK(lm0.id == "w1");
  CHECK(lm0.landmarks.size() == 2);
  const auto no_outline = write_text(dir.path(), "n.tps", "LM=3\n1 1\n2 2\n3 1\nID=q\n");
  CHECK_THAT(message_of<InputError>([&] { load_specimen(no_outline.string()); }),
             Contains("n.tps") && Contains("no OUTLINES= or CURVES= block"));
}

TEST_CASE("manifest: errors name the manifest, the line and the specimen", "[io]") {
  test::TempDir dir("io-ds-bad");
  write_text(dir.path(), "c.csv", clockwise_circle_csv());
  write_text(dir.path(), "few.csv", "0,0\n1,0\n1,1\n0,1\n");
  write_text(dir.path(), "bow.csv",
             "0,0\n2,2\n2,0\n0,2\n0,1.5\n0,1\n0,0.5\n0.2,0.2\n0.5,0.2\n0.7,0.3\n"
             "0.9,0.4\n1.1,0.6\n1.3,0.8\n1.5,1\n1.7,1.2\n1.9,1.5\n2.1,1.8\n");
  write_text(dir.path(), "line.csv", [] {
    std::string s;
    for (int i = 0; i < 20; ++i) s += std::to_string(i) + "," + std::to_string(2 * i) + "\n";
    return s;
  }());
  write_text(dir.path(), "lm_out.csv", "c,500,500\n");
  write_text(dir.path(), "lm1.csv", "c,50,50\n");
  write_text(dir.path(), "lm2.csv", "d,50,50,51,51\n");
  auto msg = [&](const std::string& rows) {
    const auto m = write_text(dir.path(), "m.csv", rows);
    try {
      load_dataset(m);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    FAIL("no error for " << rows);
    return std::string();
  };
  CHECK_THAT(msg("id,outline\nc,c.csv\nc,c.csv\n"),
             Contains("m.csv:3") && Contains("duplicate id 'c'") && Contains("first at line 2"));
  // Other columns are covariates (below); an unnamed one is an error that names the R fix.
  CHECK_THAT(msg(",id,outline\nx,c,c.csv\n"),
             Contains("m.csv:1: column 1 has no name") && Contains("row.names = FALSE"));
  {
    const auto m = write_text(dir.path(), "cov.csv", "id,outline,colour,site\nc,c.csv,red,north\n");
    const auto specimens = load_dataset(m);
    REQUIRE(specimens.size() == 1);
    using Pair = std::pair<std::string, std::string>;
    CHECK(specimens[0].covariates == std::vector<Pair>{{"colour", "red"}, {"site", "north"}});
    DatasetOptions by_site;
    by_site.label_column = "site";
    CHECK(load_dataset(m, by_site)[0].label == "north");
    by_site.label_column = "colony";
    CHECK_THROWS_WITH(load_dataset(m, by_site),
                      Contains("dataset.label_column 'colony' is not a column"));
  }
  CHECK_THAT(msg("id,label\nc,x\n"), Contains("m.csv:1") && Contains("no 'outline' column"));
  CHECK_THAT(msg("id,outline\n"), Contains("m.csv") && Contains("no specimens"));
  CHECK_THAT(msg("id,outline\n,c.csv\n"), Contains("m.csv:2") && Contains("empty id"));
  CHECK_THAT(msg("id,outline\nc,c.csv,extra\n"),
             Contains("m.csv:2") && Contains("expected 2 columns"));
  CHECK_THAT(msg("id,outline\nc,missing.csv\n"),
             Contains("m.csv:2: specimen 'c'") && Contains("missing.csv") && Contains("not found"));
  CHECK_THAT(msg("id,outline\nc,c.xyz\n"),
             Contains("m.csv:2: specimen 'c'") && Contains("unknown file type"));
  CHECK_THAT(
      msg("id,outline\nc,few.csv\n"),
      Contains("m.csv:2: specimen 'c'") && Contains("few.csv: outline has 4 distinct points; at "
                                                    "least 16 are needed"));
  CHECK_THAT(msg("id,outline\nc,bow.csv\n"),
             Contains("m.csv:2: specimen 'c'") && Contains("self-intersecting"));
  CHECK_THAT(msg("id,outline\nc,line.csv\n"),
             Contains("m.csv:2: specimen 'c'") && Contains("zero area"));
  CHECK_THAT(msg("id,outline,landmarks\nc,c.csv,lm_out.csv\n"), Contains("m.csv:2: specimen 'c'") &&
                                                                    Contains("landmark index 0") &&
                                                                    Contains("outside"));
  CHECK_THAT(msg("id,outline,landmarks\nc,c.csv,lm1.csv\nd,c.csv,lm2.csv\n"),
             Contains("m.csv:3: specimen 'd'") &&
                 Contains("has 2 landmarks but specimen 'c' (line 2) has 1"));
  CHECK_THAT(msg("id,outline,landmarks\nc,c.csv,identifly\n"),
             Contains("m.csv:2") && Contains("needs an image outline"));
  CHECK_THAT(msg("id,outline,scale\nc,c.csv,-1\n"),
             Contains("m.csv:2") && Contains("not a positive number"));
  CHECK_THAT(msg("id,outline,outline_landmarks\nc,c.csv,idx.csv#c\n"),
             Contains("m.csv:2") && Contains("idx.csv") && Contains("not found"));
  write_text(dir.path(), "idx.csv", "id,point_idx\nc,25\n");
  CHECK_THAT(msg("id,outline,outline_landmarks\nc,c.csv,idx.csv\n"),
             Contains("m.csv:2") && Contains("point index 25 but the outline has 20 points"));
  write_text(dir.path(), "fake.png", "not a png");
  CHECK_THAT(msg("id,outline\nc,fake.png\n"), Contains("m.csv:2: specimen 'c'") &&
                                                  Contains("fake.png") &&
                                                  Contains("not a readable image"));
  CHECK_THAT(message_of<InputError>([&] { load_specimen((dir.path() / "m.csv").string()); }),
             Contains("name one"));
  CHECK_THAT(message_of<InputError>([&] { load_specimen((dir.path() / "m.csv#zz").string()); }),
             Contains("no specimen with id 'zz'"));
}

TEST_CASE("shipped collections load: Kew leaves, MPEG-7, Momocs", "[io]") {
  const auto leaves = load_dataset(test::source_path("data/kew_leaves/manifest.csv"));
  REQUIRE(leaves.size() == 48);
  std::set<std::string> species;
  for (const auto& s : leaves) {
    species.insert(s.label);
    CHECK(s.frame);
    CHECK(signed_area(s.outline) > 0.0);
  }
  CHECK(species.size() == 12);

  const auto shapes = load_dataset(test::source_path("data/mpeg7/manifest.csv"));
  REQUIRE(shapes.size() == 40);
  std::set<std::string> classes;
  for (const auto& s : shapes) classes.insert(s.label);
  CHECK(classes.size() == 8);

  const auto hearts = load_dataset(test::source_path("data/momocs/hearts_manifest.csv"));
  REQUIRE(hearts.size() == 240);
  CHECK(hearts[0].id == "ced1");
  CHECK(hearts[0].label == "ced");
  CHECK(hearts[0].outline_landmark_indices == std::vector<int>{64, 55, 49, 18});
  CHECK_FALSE(hearts[0].outline_reversed);

  const auto fishes = load_dataset(test::source_path("data/momocs/nsfishes_manifest.csv"));
  REQUIRE(fishes.size() == 218);
  const Specimen& f0 = fishes[0];
  CHECK(f0.outline_reversed);  // the Momocs outline is clockwise
  const auto raw = read_outline_csv(test::source_path("data/momocs/nsfishes_coords.csv"), f0.id);
  const int k = f0.outline_landmark_indices[0];  // file index 13, re-mapped
  CHECK(k == (f0.outline.size() - 13) % f0.outline.size());
  CHECK(f0.outline.points.row(k) == raw.curve.points.row(13));

  const auto one =
      load_specimen(test::source_path("data/mpeg7/manifest.csv").string() + "#Heart-1");
  CHECK(one.label == "Heart");
  const auto direct = load_specimen(test::source_path("data/mpeg7/images/apple-1.png").string());
  CHECK(direct.id == "apple-1");
  CHECK(direct.landmarks.size() == 0);
}

TEST_CASE("dataset options: one field list for YAML, defaults and errors", "[io]") {
  const YAML::Node node = YAML::Load(
      "image: {preset: bee_wing, smooth_radius: 12}\n"
      "landmarks: {near_boundary: move_inside, min_boundary_distance: 1.5}\n"
      "image_resolution: ignore\n");
  const auto o = config::read_options<DatasetOptions>(node, "run.yaml", "dataset");
  CHECK(o.image.preset == "bee_wing");
  CHECK(o.image.smooth_radius == 12);
  CHECK(o.landmarks.near_boundary == "move_inside");
  CHECK(o.image_resolution == "ignore");
  CHECK(o.min_outline_points == 16);
  const YAML::Node written = config::write_options(o);
  CHECK(written["image"]["threshold"].as<std::string>() == "otsu");
  CHECK(written["tps"]["missing"].as<std::string>() == "negative");
  CHECK_THAT(message_of<ConfigError>([] {
               config::read_options<DatasetOptions>(YAML::Load("image: {treshold: otsu}"),
                                                    "run.yaml", "dataset");
             }),
             Contains("run.yaml") && Contains("treshold"));
  CHECK_THAT(message_of<ConfigError>([] {
               config::read_options<DatasetOptions>(YAML::Load("image: {polarity: up}"), "run.yaml",
                                                    "dataset");
             }),
             Contains("dataset.image.polarity") && Contains("auto, dark, light"));
  bool has_doc = false;
  for (const auto& d : config::describe_options<DatasetOptions>())
    has_doc |= d.name == "image.smooth_radius" && d.default_value == "0";
  CHECK(has_doc);
}
