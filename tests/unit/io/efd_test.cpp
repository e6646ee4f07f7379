// Elliptic Fourier descriptor tables (io/efd.h) and EFD outlines in dataset manifests.
#include <catch2/catch.hpp>
#include <cmath>

#include "fdaqc/core/errors.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/io/efd.h"
#include "io_test_helpers.h"
#include "test_support.h"

using fdaqc::InputError;
using fdaqc::test::message_of;
using fdaqc::test::write_text;

TEST_CASE("a single-harmonic EFD is the ellipse x = a1 cos t, y = d1 sin t", "[io][efd]") {
  fdaqc::test::TempDir dir("efd");
  const auto p = write_text(dir.path(), "e.csv", "id,a1,b1,c1,d1\nellipse,3,0,0,2\n");
  REQUIRE(fdaqc::io::is_efd_table(p));
  const auto recs = fdaqc::io::read_efd_table(p);
  REQUIRE(recs.size() == 1);
  CHECK(recs[0].id == "ellipse");
  CHECK(recs[0].line == 2);
  const fdaqc::ClosedCurve c = fdaqc::io::efd_outline(recs[0], 400);
  REQUIRE(c.size() == 400);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    const double t = 2.0 * M_PI * static_cast<double>(k) / 400.0;
    worst = std::max(worst, std::abs(c.points(k, 0) - 3.0 * std::cos(t)));
    worst = std::max(worst, std::abs(c.points(k, 1) - 2.0 * std::sin(t)));
  }
  CHECK(worst < 1e-14);
  // The inscribed 400-gon of an ellipse has area (n/2) sin(2π/n)·a·b.
  CHECK(fdaqc::signed_area(c) == Approx(200.0 * std::sin(2.0 * M_PI / 400.0) * 6.0).epsilon(1e-12));
}

TEST_CASE("EFD constant terms shift the outline and higher harmonics add", "[io][efd]") {
  fdaqc::test::TempDir dir("efd");
  const auto p = write_text(dir.path(), "e.csv",
                            "ID,c0,a0,a1,b1,c1,d1,a2,b2,c2,d2\nlobed,-1,5,1,0,0,1,0.1,0,0,0.2\n");
  const auto recs = fdaqc::io::read_efd_table(p);
  REQUIRE(recs.size() == 1);
  CHECK(recs[0].constant.x() == 5.0);
  CHECK(recs[0].constant.y() == -1.0);
  const fdaqc::ClosedCurve c = fdaqc::io::efd_outline(recs[0], 8);
  // t = π/4: x = 5 + cos t + 0.1 cos 2t, y = -1 + sin t + 0.2 sin 2t.
  const double t = M_PI / 4.0;
  CHECK(c.points(1, 0) == Approx(5.0 + std::cos(t) + 0.1 * std::cos(2 * t)).epsilon(1e-14));
  CHECK(c.points(1, 1) == Approx(-1.0 + std::sin(t) + 0.2 * std::sin(2 * t)).epsilon(1e-14));
}

TEST_CASE("bad EFD tables give errors naming file, line and column", "[io][efd]") {
  fdaqc::test::TempDir dir("efd");
  auto read = [&](const std::string& text) {
    const auto p = write_text(dir.path(), "bad.csv", text);
    return message_of<InputError>([&] { fdaqc::io::read_efd_table(p); });
  };
  CHECK_THAT(read("id,a1,b1,c1,d1,a2,b2,c2\nx,1,0,0,1,0,0,0\n"),
             Catch::Contains("bad.csv:1") && Catch::Contains("no column 'd2'"));
  CHECK_THAT(read("id,a1,b1,c1,d1\nx,1,0,0,1\ny,1,abc,0,1\n"),
             Catch::Contains("bad.csv:3") && Catch::Contains("specimen 'y'") &&
                 Catch::Contains("column 'b1'") && Catch::Contains("'abc' is not a finite number"));
  CHECK_THAT(read("id,a1,b1,c1,d1\nx,1,0,0\n"),
             Catch::Contains("bad.csv:2") && Catch::Contains("expected 5 fields, got 4"));
  CHECK_THAT(read("id,a1,b1,c1,d1\nx,1,0,0,1\nx,2,0,0,1\n"),
             Catch::Contains("bad.csv:3") && Catch::Contains("duplicate id 'x' (first at line 2)"));
  CHECK_THAT(read("name,a1,b1,c1,d1\nx,1,0,0,1\n"),
             Catch::Contains("bad.csv:1") && Catch::Contains("unknown EFD column 'name'"));
  CHECK_THAT(read("a1,b1,c1,d1,id\n1,0,0,1,x\n1,0,0,nan,y\n"),
             Catch::Contains("bad.csv:3") && Catch::Contains("'nan' is not a finite number"));
  CHECK_THAT(read("id,a1,b1,c1,d1\n"), Catch::Contains("has no rows"));
}

TEST_CASE("the shipped Passiflora table: 3217 leaves of 20 harmonics, usable from manifests",
          "[io][efd][data]") {
  const auto table = fdaqc::test::source_path("data/passiflora/efd_20harmonics.csv");
  const auto recs = fdaqc::io::read_efd_table(table);
  REQUIRE(recs.size() == 3217);
  CHECK(recs.front().id == "Pact1_10_1");
  CHECK(recs.front().harmonics.rows() == 20);
  CHECK(recs.front().harmonics(0, 0) == Approx(0.88662226));
  // A manifest-style reference rebuilds the outline, made counter-clockwise and validated.
  const fdaqc::Specimen s = fdaqc::io::load_specimen(table.string() + "#Pcae1_16_1");
  CHECK(s.id == "Pcae1_16_1");
  CHECK(s.outline.size() == fdaqc::io::kEfdOutlinePoints);
  CHECK(fdaqc::signed_area(s.outline) > 0.0);
  CHECK_THAT(
      message_of<InputError>([&] { fdaqc::io::load_specimen(table.string() + "#Pxxx9_1_1"); }),
      Catch::Contains("no EFD record with id 'Pxxx9_1_1'"));
  // The shipped morph series manifest loads every leaf.
  const auto series =
      fdaqc::io::load_dataset(fdaqc::test::source_path("data/passiflora/manifest_vines.csv"));
  CHECK(series.size() >= 4);
}
