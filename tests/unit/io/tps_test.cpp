// TPS reader and writer (docs/method.md §2): the tpsDig grammar and its corners (LM=0, missing -1
// -1, empty SCALE=, keywords inside names, case), the shipped ForeWing.TPS, round trips, and the
// file / record / line in every error.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "../../test_support.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/tps.h"
#include "io_test_helpers.h"

using namespace fdaqc;
using namespace fdaqc::io;
using Catch::Matchers::Contains;
using fdaqc::test::message_of;

namespace {

std::vector<TpsRecord> parse(const std::string& text, const TpsReadOptions& options = {}) {
  std::istringstream in(text);
  return parse_tps(in, "t.tps", options);
}

std::string parse_error(const std::string& text) {
  return message_of<InputError>([&] { parse(text); });
}

}  // namespace

TEST_CASE("TPS: the shipped honey bee forewing file", "[io]") {
  const auto path = test::source_path("data/bee_wings_tps/ForeWing.TPS");
  const auto records = read_tps(path);
  REQUIRE(records.size() == 51);
  for (const auto& r : records) CHECK(r.landmarks.size() == 36);
  const TpsRecord& r0 = records.front();
  CHECK(r0.image == "eb008.TIF");
  CHECK(r0.id == "0");  // "ID=0 " in the file: the value is trimmed
  REQUIRE(r0.scale);
  CHECK(*r0.scale == 0.008961);
  CHECK(r0.scale_applied);
  CHECK(r0.landmarks.points(0, 0) == Approx(213.0 * 0.008961));
  CHECK(r0.landmarks.points(0, 1) == Approx(1679.0 * 0.008961));
  CHECK(r0.line == 1);
  CHECK(records[1].line == 41);  // 1 + LM line + 36 coordinates + IMAGE, ID, SCALE

  TpsReadOptions raw;
  raw.apply_scale = false;
  const auto unscaled = read_tps(path, raw);
  CHECK(unscaled[0].landmarks.points(35, 0) == 633.0);
  CHECK(unscaled[0].landmarks.points(35, 1) == 1315.0);
  CHECK_FALSE(unscaled[0].scale_applied);
  // A selector matches ID= first (the file's IDs do not follow the record order exactly).
  CHECK(find_tps_record(records, "50", path.string()).id == "50");
}

TEST_CASE("TPS: grammar corners", "[io]") {
  const std::string text =
      "lm=3\n"                 // lower-case keyword
      "1 2\n-1 -1\n3.5e1 4\n"  // -1 -1 = missing
      "CURVES=2\nPOINTS=2\n0 0\n1 1\npoints=1\n5 5\n"
      "IMAGE=LM=3.jpg\n"  // a keyword inside a name
      "ID = spec A\n"
      "SCALE=\n"  // empty SCALE=: no scale
      "COMMENT=OUTLINES=2 is not a keyword here\n"
      "VARIABLES=sex,age\n"
      "FOO=bar\n"
      "\n"
      "LM=0\n"  // outline-only record
      "OUTLINES=1\nPOINTS=4\n0 0\n2 0\n2 2\n0 2\n"
      "RADII=2\n1.5\n2 3\n"
      "SCALE=0.5\n"
      "LM3=1\n1 2 3\nID=three\n";
  const auto r = parse(text);
  REQUIRE(r.size() == 3);
  CHECK(r[0].landmarks.size() == 3);
  CHECK(r[0].landmarks.missing == std::vector<bool>{false, true, false});
  CHECK(std::isnan(r[0].landmarks.points(1, 0)));
  CHECK(r[0].landmarks.points(2, 0) == 35.0);
  REQUIRE(r[0].curves.size() == 2);
  CHECK(r[0].curves[1].rows() == 1);
  CHECK(r[0].image == "LM=3.jpg");
  CHECK(r[0].id == "spec A");
  CHECK_FALSE(r[0].scale);
  CHECK(r[0].comment == "OUTLINES=2 is not a keyword here");
  CHECK(r[0].variables == "sex,age");
  REQUIRE(r[0].other_fields.size() == 1);
  CHECK(r[0].other_fields[0].first == "FOO");
  CHECK(r[1].landmarks.size() == 0);
  REQUIRE(r[1].outlines.size() == 1);
  CHECK(r[1].outlines[0](2, 0) == 1.0);  // 2 · SCALE 0.5
  CHECK(r[1].radii.size() == 2);
  CHECK(r[1].radii[1] == std::vector<double>{2, 3});
  CHECK(r[2].dimension == 3);
  CHECK(r[2].z(0) == 3.0);
  CHECK(&find_tps_record(r, "three", "t.tps") == &r[2]);
  CHECK(&find_tps_record(r, "1", "t.tps") == &r[1]);
  CHECK_THAT(message_of<InputError>([&] { find_tps_record(r, "7", "t.tps"); }),
             Contains("t.tps") && Contains("out of range"));
  CHECK_THAT(message_of<InputError>([&] { find_tps_record(r, "zz", "t.tps"); }),
             Contains("no record with ID=zz"));

  TpsReadOptions minus_one;
  minus_one.missing = "minus_one";
  CHECK(parse("LM=2\n-2 5\n-1 -1\n", minus_one)[0].landmarks.missing ==
        std::vector<bool>{false, true});
  TpsReadOptions none;
  none.missing = "none";
  CHECK_FALSE(parse("LM=1\n-1 -1\n", none)[0].landmarks.any_missing());
}

TEST_CASE("TPS: errors name file, record and line", "[io]") {
  CHECK_THAT(parse_error("LM=3\n1 2\n3 4\nIMAGE=a\n"),
             Contains("t.tps:4") && Contains("record index 0") &&
                 Contains("LM=3 at line 1 announced 3 lines but found 2"));
  CHECK_THAT(parse_error("LM=1\n1 2\nID=a\nLM=2\n1 2\n"),
             Contains("t.tps:6") && Contains("record index 1") && Contains("the end of the file"));
  CHECK_THAT(parse_error("LM=1\n1 2\n3 4\n"), Contains("t.tps:3") && Contains("record index 0") &&
                                                  Contains("unexpected line '3 4'"));
  CHECK_THAT(parse_error("LM=2\n1 2\n3 x\n"),
             Contains("t.tps:3") && Contains("value 'x' is not a number"));
  CHECK_THAT(parse_error("LM=1\n1 2 3\n"),
             Contains("t.tps:2") && Contains("expected 2 coordinates"));
  CHECK_THAT(parse_error("LM=1\n1 nan\n"), Contains("t.tps:2") && Contains("non-finite"));
  CHECK_THAT(parse_error("LM=abc\n"), Contains("t.tps:1") && Contains("non-negative integer"));
  CHECK_THAT(parse_error("LM=0\nPOINTS=2\n"), Contains("t.tps:2") && Contains("POINTS= outside"));
  CHECK_THAT(
      parse_error("LM=0\nCURVES=2\nPOINTS=1\n0 0\nID=x\n"),
      Contains("t.tps:5") && Contains("CURVES=2 at line 2 announced 2 POINTS= blocks but found 1"));
  CHECK_THAT(parse_error("LM=0\nID=a\nID=b\n"), Contains("t.tps:3") && Contains("ID= given twice"));
  CHECK_THAT(parse_error("LM=0\nSCALE=abc\n"), Contains("t.tps:2") && Contains("SCALE=abc"));
  CHECK_THAT(parse_error("LM=0\nSCALE=-2\n"), Contains("positive number"));
  CHECK_THAT(parse_error("IMAGE=a.jpg\nLM=0\n"),
             Contains("t.tps:1") && Contains("before the first LM="));
  CHECK_THAT(parse_error("hello\n"), Contains("t.tps:1") && Contains("expected LM="));
  CHECK_THAT(message_of<IOError>([] { read_tps("/nonexistent/x.tps"); }), Contains("x.tps"));
}

TEST_CASE("TPS: write -> read round trip", "[io]") {
  test::TempDir dir("io-tps");
  const auto original = read_tps(test::source_path("data/bee_wings_tps/ForeWing.TPS"));
  write_tps(dir.path() / "fore.tps", original);
  const auto back = read_tps(dir.path() / "fore.tps");
  REQUIRE(back.size() == original.size());
  for (size_t i = 0; i < back.size(); ++i) {
    CHECK(back[i].id == original[i].id);
    CHECK(back[i].image == original[i].image);
    CHECK(*back[i].scale == *original[i].scale);
    CHECK((back[i].landmarks.points - original[i].landmarks.points).cwiseAbs().maxCoeff() < 1e-12);
  }
  // Missing landmarks, curves, outlines, LM3 and free fields survive too.
  const auto synthetic = parse(
      "LM=2\n1.25 2\n-1 -1\nCURVES=1\nPOINTS=2\n0 0\n1 1\nOUTLINES=1\nPOINTS=3\n0 0\n1 0\n0 1\n"
      "IMAGE=a b.jpg\nID=x\nCOMMENT=c\nVARIABLES=v\nEXTRA=1\nLM3=1\n1 2 3\n");
  const std::string text = format_tps(synthetic);
  std::istringstream in(text);
  const auto again = parse_tps(in, "again.tps");
  REQUIRE(again.size() == 2);
  CHECK(again[0].landmarks.missing == synthetic[0].landmarks.missing);
  CHECK(again[0].landmarks.points(0, 0) == 1.25);
  CHECK(again[0].curves[0] == synthetic[0].curves[0]);
  CHECK(again[0].outlines[0] == synthetic[0].outlines[0]);
  CHECK(again[0].image == "a b.jpg");
  CHECK(again[0].other_fields == synthetic[0].other_fields);
  CHECK(again[1].z(0) == 3.0);
}
