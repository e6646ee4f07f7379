// Outline and landmark CSV readers (docs/method.md §2): layouts, known values from shipped data,
// and the file:line of every bad-input message.
#include <catch2/catch.hpp>

#include "../../test_support.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/landmark_csv.h"
#include "fdaqc/io/outline_csv.h"
#include "io_test_helpers.h"

using namespace fdaqc;
using namespace fdaqc::io;
using Catch::Matchers::Contains;
using fdaqc::test::message_of;
using fdaqc::test::write_text;

TEST_CASE("CSV header detection and quoting", "[io]") {
  const CsvTable a = parse_csv("id,x,y\na,1,2\n", "a.csv");
  CHECK(a.has_header());
  CHECK(a.rows.size() == 1);
  const CsvTable b = parse_csv("spec1,1.5,2\nspec2,3,4\n", "b.csv");
  CHECK_FALSE(b.has_header());
  CHECK(b.rows.size() == 2);
  const CsvTable c =
      parse_csv("\xEF\xBB\xBF\"shape, one\",\"x\"\r\n# comment\n\n\"a \"\"q\"\"\",2\r\n", "c.csv");
  REQUIRE(c.has_header());
  CHECK(c.header[0] == "shape, one");
  CHECK(c.rows[0].fields[0] == "a \"q\"");
  CHECK(c.rows[0].line == 4);
  const CsvTable t = parse_csv("1\t2\n3\t4\n", "t.tsv");
  CHECK(t.delimiter == '\t');
  CHECK(t.rows[1].fields[1] == "4");
  CHECK_THAT(message_of<IOError>([] { parse_csv("a,\"b\n", "q.csv"); }),
             Contains("q.csv:1") && Contains("unterminated"));
}

TEST_CASE("outline CSV: x,y and id,x,y layouts", "[io]") {
  test::TempDir dir("io-outline-csv");
  const auto one = write_text(dir.path(), "square.csv", "x,y\n0,0\n1,0\n1,1\n0,1\n");
  const NamedOutline s = read_outline_csv(one);
  CHECK(s.id == "square");
  REQUIRE(s.curve.size() == 4);
  CHECK(s.curve.points(2, 0) == 1.0);
  CHECK(signed_area(s.curve) == Approx(1.0));

  const auto bare = write_text(dir.path(), "bare.txt", "0 0\n2 0\n2 2\n");
  CHECK(read_outline_csv(bare).curve.size() == 3);

  const auto many =
      write_text(dir.path(), "many.csv", "a,0,0\na,1,0\na,0,1\nb,5,5\nb,6,5\nb,5,6\n");
  const auto shapes = read_outlines_csv(many);
  REQUIRE(shapes.size() == 2);
  CHECK(shapes[1].id == "b");
  CHECK(shapes[1].first_line == 4);
  CHECK(read_outline_csv(many, "b").curve.points(0, 0) == 5.0);
  CHECK_THAT(message_of<InputError>([&] { read_outline_csv(many); }), Contains("holds 2 shapes"));
  CHECK_THAT(message_of<InputError>([&] { read_outline_csv(many, "zz"); }),
             Contains("no shape with id 'zz'") && Contains("a, b"));

  // Write -> read round trip keeps ids and values exactly.
  const auto out = dir.path() / "out.csv";
  write_outlines_csv(out, shapes);
  const auto back = read_outlines_csv(out);
  REQUIRE(back.size() == 2);
  CHECK(back[0].curve.points == shapes[0].curve.points);
  CHECK(back[1].id == "b");
}

TEST_CASE("outline CSV: Momocs long format from data/momocs", "[io]") {
  const auto hearts = read_outlines_csv(test::source_path("data/momocs/hearts_coords.csv"));
  REQUIRE(hearts.size() == 240);
  CHECK(hearts[0].id == "ced1");  // shape_name is preferred over the numeric shape_id
  REQUIRE(hearts[0].curve.size() == 80);
  CHECK(hearts[0].curve.points(0, 0) == -0.4753);
  CHECK(hearts[0].curve.points(0, 1) == -0.0022);
  OutlineCsvOptions by_number;
  by_number.id_column = "shape_id";
  CHECK(read_outline_csv(test::source_path("data/momocs/hearts_coords.csv"), "1", by_number)
            .curve.size() == 80);
}

TEST_CASE("outline CSV: bad input names file and line", "[io]") {
  test::TempDir dir("io-outline-bad");
  const auto bad_number = write_text(dir.path(), "n.csv", "x,y\n0,0\n1,abc\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(bad_number); }),
             Contains("n.csv:3") && Contains("y value 'abc' is not a number"));
  const auto bad_count = write_text(dir.path(), "c.csv", "0,0\n1,0\n1,1,7\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(bad_count); }),
             Contains("c.csv:3") && Contains("expected 2 columns, got 3"));
  const auto four = write_text(dir.path(), "f.csv", "0,0,0,0\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(four); }),
             Contains("f.csv:1") && Contains("expected 2 columns (x,y) or 3 (id,x,y)"));
  const auto inf = write_text(dir.path(), "i.csv", "x,y\n0,0\ninf,1\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(inf); }),
             Contains("i.csv:3") && Contains("non-finite x coordinate 'inf'"));
  const auto missing = write_text(dir.path(), "m.csv", "x,y\n0,0\nNA,1\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(missing); }),
             Contains("m.csv:3") && Contains("missing x value"));
  const auto split = write_text(dir.path(), "s.csv", "a,0,0\nb,1,1\na,2,2\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(split); }),
             Contains("s.csv:3") && Contains("shape 'a' are not contiguous") && Contains("line 1"));
  const auto no_xy = write_text(dir.path(), "h.csv", "a,b,c,d\n1,2,3,4\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(no_xy); }),
             Contains("h.csv:1") && Contains("no 'x' column"));
  const auto empty = write_text(dir.path(), "e.csv", "x,y\n");
  CHECK_THAT(message_of<InputError>([&] { read_outlines_csv(empty); }),
             Contains("no outline points"));
  CHECK_THAT(message_of<IOError>([&] { read_outlines_csv(dir.path() / "nope.csv"); }),
             Contains("nope.csv") && Contains("not found"));
}

TEST_CASE("landmark CSV: wide format of the shipped bee landmarks", "[io]") {
  const auto sets = read_landmarks_csv(test::source_path("data/bee_wings/landmarks.csv"));
  REQUIRE(sets.size() == 28);
  CHECK(sets[0].id == "AT-0001-031-003682-L.dw.png");  // the `file` column
  REQUIRE(sets[0].landmarks.size() == 19);
  CHECK(sets[0].landmarks.points(0, 0) == 218);
  CHECK(sets[0].landmarks.points(0, 1) == 144);
  CHECK(sets[0].landmarks.points(18, 0) == 89);
  CHECK(sets[0].landmarks.points(18, 1) == 73);
  CHECK_FALSE(sets[0].landmarks.any_missing());
}

TEST_CASE("landmark CSV: wide and long layouts, missing values, index bases", "[io]") {
  test::TempDir dir("io-lm-csv");
  const auto wide = write_text(dir.path(), "w.csv", "s1,1,2,3,4\ns2,5,6,NA,8\n");
  auto w = read_landmarks_csv(wide);
  REQUIRE(w.size() == 2);
  CHECK(w[0].landmarks.size() == 2);
  CHECK(w[0].landmarks.points(1, 1) == 4);
  CHECK(w[1].landmarks.missing == std::vector<bool>{false, true});
  CHECK(std::isnan(w[1].landmarks.points(1, 0)));

  const auto long1 =
      write_text(dir.path(), "l1.csv", "id,k,x,y\na,2,3,4\na,1,1,2\nb,1,9,9\nb,2,8,8\n");
  auto l = read_landmarks_csv(long1);  // 1-based k, rows in any order
  REQUIRE(l.size() == 2);
  CHECK(l[0].landmarks.points(0, 0) == 1);
  CHECK(l[0].landmarks.points(1, 0) == 3);
  const auto long0 = write_text(dir.path(), "l0.csv", "a,0,1,2\na,1,3,4\n");
  CHECK(read_landmark_csv(long0, "a").landmarks.points(1, 1) == 4);

  // Round trip through the writer (0-based long format).
  write_landmarks_csv(dir.path() / "rt.csv", w);
  const auto rt = read_landmarks_csv(dir.path() / "rt.csv");
  REQUIRE(rt.size() == 2);
  CHECK(rt[0].landmarks.points == w[0].landmarks.points);
  CHECK(rt[1].landmarks.missing[1]);
}

TEST_CASE("landmark CSV: bad input names file and line", "[io]") {
  test::TempDir dir("io-lm-bad");
  auto msg = [&](const std::string& name, const std::string& text) {
    const auto p = write_text(dir.path(), name, text);
    return message_of<InputError>([&] { read_landmarks_csv(p); });
  };
  CHECK_THAT(msg("a.csv", "s1,1,2\ns1,3,4\n"),
             Contains("a.csv:2") && Contains("duplicate specimen 's1'") && Contains("line 1"));
  CHECK_THAT(msg("b.csv", "s1,1,2\ns2,3,x\n"),
             Contains("b.csv:2") && Contains("landmark 0 y value 'x' is not a number"));
  CHECK_THAT(msg("c.csv", "s1,1,2\ns2,3\n"), Contains("c.csv:2") && Contains("expected 3 columns"));
  CHECK_THAT(msg("d.csv", "id,k,x,y\na,0,1,1\na,2,1,1\n"),
             Contains("d.csv") && Contains("specimen 'a'") && Contains("without gaps"));
  CHECK_THAT(msg("e.csv", "id,k,x,y\na,0,1,1\na,0,2,2\n"),
             Contains("e.csv") && Contains("landmark 0 appears twice"));
  CHECK_THAT(msg("f.csv", "id,x1,y1,x2\na,1,2,3\n"),
             Contains("f.csv:1") && Contains("x2 has no matching y2"));
  CHECK_THAT(msg("g.csv", "s1,1,2,inf,3\n"), Contains("g.csv:1") && Contains("non-finite"));
  CHECK_THAT(msg("h.csv", "a,b\n1,2\n"), Contains("h.csv:1") && Contains("neither x,y"));
  CHECK_THAT(msg("i.csv", "s,1,2,3,4,5\n"),
             Contains("i.csv:1") && Contains("6 columns without a header"));
}

TEST_CASE("outline landmark indices (Momocs $ldk)", "[io]") {
  const auto idx = read_outline_landmark_indices_csv(
      test::source_path("data/momocs/hearts_landmark_point_idx.csv"));
  REQUIRE(idx.size() == 240);
  CHECK(idx.at("0") == std::vector<int>{64, 55, 49, 18});
  test::TempDir dir("io-idx");
  const auto bad = write_text(dir.path(), "b.csv", "id,point_idx\na,1\na,-4\n");
  CHECK_THAT(message_of<InputError>([&] { read_outline_landmark_indices_csv(bad); }),
             Contains("b.csv:3") && Contains("point index '-4'"));
  const auto none = write_text(dir.path(), "n.csv", "id,foo\na,1\n");
  CHECK_THAT(message_of<InputError>([&] { read_outline_landmark_indices_csv(none); }),
             Contains("n.csv:1") && Contains("no point index column"));
}
