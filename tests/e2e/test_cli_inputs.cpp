// Users' own files through the real binary: the shipped data without hidden options, tpsDig
// outlines made of semilandmarks, landmarks on the margin, unused landmarks, R and European
// spreadsheet CSV dialects, manifest covariates, and the outline export. Each case checks the
// exit code, the message and the files written.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace {

using Catch::Matchers::Contains;
using fdaqc::test::run_cli;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string q(const fs::path& p) {
  std::string quoted = "'";
  quoted += p.string();
  quoted += "'";
  return quoted;
}

/// The lines of a CSV file split into fields (no quoting needed by these tests).
std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(slurp(p));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

/// The value of column `name` in data row `row` (0-based) of a CSV file.
std::string cell(const fs::path& p, size_t row, const std::string& name) {
  const auto rows = csv_rows(p);
  for (size_t c = 0; c < rows.at(0).size(); ++c)
    if (rows[0][c] == name) return rows.at(row + 1).at(c);
  FAIL("no column " << name << " in " << p);
  return "";
}

}  // namespace

TEST_CASE("the bee wing manifest names its preset: inspect runs without options",
          "[e2e][cli_inputs]") {
  fdaqc::test::TempDir tmp("preset");
  // Two wings are enough: the preset comes from the manifest's preset column.
  const auto images = fdaqc::test::source_path("data/bee_wings/images");
  write(tmp.path() / "wings.csv",
        "id,outline,landmarks,label,preset\n"
        "w1," +
            (images / "AT-0001-031-003682-L.dw.png").string() +
            ",identifly,AT,bee_wing\n"
            "w2," +
            (images / "AT-0002-046-003652-R.dw.png").string() + ",identifly,AT,bee_wing\n");
  auto r = run_cli("inspect " + q(tmp.path() / "wings.csv") +
                   " --set inspect.figures=false --out " + q(tmp.path() / "ok"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(cell(tmp.path() / "ok" / "specimens.csv", 0, "landmarks") == "19");

  // Without the preset the tracing goes wrong; the error says which options to try.
  write(tmp.path() / "nopreset.csv",
        "id,outline,landmarks,label\n"
        "w1," +
            (images / "ES-0006-2095-3-f.dw.png").string() + ",identifly,ES\n");
  r = run_cli("inspect " + q(tmp.path() / "nopreset.csv") + " --out " + q(tmp.path() / "bad"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("nopreset.csv:2: specimen 'w1'") &&
                           Contains("lies outside the outline") && Contains("preset") &&
                           Contains("bee_wing") && Contains("threshold"));
  CHECK_FALSE(fs::exists(tmp.path() / "bad" / "specimens.csv"));
}

TEST_CASE("a tpsDig file whose outline is semilandmarks runs with dataset.outline.from_landmarks",
          "[e2e][cli_inputs]") {
  fdaqc::test::TempDir tmp("forewing");
  const auto tps = fdaqc::test::source_path("data/bee_wings_tps/ForeWing.TPS");
  write(tmp.path() / "m.csv",
        "id,outline,label\nw0," + tps.string() + "#0,g\nw1," + tps.string() + "#1,g\n");
  // Without the option: the message names it.
  auto r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --out " + q(tmp.path() / "a"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("no OUTLINES= or CURVES= block") &&
                           Contains("dataset.outline.from_landmarks"));
  // The author's sliders, 0-based: 1 -> 20..36 -> 12, closed through landmark 2 on the costal
  // margin: [0, 19-35, 11, 1]; 16 landmarks remain.
  r = run_cli(
      "inspect " + q(tmp.path() / "m.csv") +
      " --set 'dataset.outline.from_landmarks=[0, 19-35, 11, 1]' --set inspect.figures=false"
      " --out " +
      q(tmp.path() / "b"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto table = tmp.path() / "b" / "specimens.csv";
  CHECK(cell(table, 0, "outline_points") == "20");
  CHECK(cell(table, 0, "landmarks") == "16");
  // Landmark 2 on its own sits on the straight edge 12 -> 1: in record 1 it is 0.052 mm outside,
  // more than the tolerance (0.25 % of the perimeter, 0.047 mm), and the message says so.
  r = run_cli("inspect " + q(tmp.path() / "m.csv") +
              " --set 'dataset.outline.from_landmarks=[0, 19-35, 11]' --out " +
              q(tmp.path() / "e"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("specimen 'w1'") && Contains("lies outside the outline") &&
                           Contains("outline_tolerance"));
  // A range that runs backwards, or an index the record does not have, is named.
  r = run_cli("inspect " + q(tmp.path() / "m.csv") +
              " --set 'dataset.outline.from_landmarks=[35-19]' --out " + q(tmp.path() / "c"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("dataset.outline.from_landmarks") && Contains("backwards"));
  r = run_cli("inspect " + q(tmp.path() / "m.csv") +
              " --set 'dataset.outline.from_landmarks=[0, 19-40]' --out " + q(tmp.path() / "d"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("landmark index 36") && Contains("has 36 landmarks"));
}

TEST_CASE("landmarks on the margin are moved inside and unused landmarks are not checked",
          "[e2e][cli_inputs]") {
  fdaqc::test::TempDir tmp("margin");
  // A 10 x 10 square with 40 points, landmarks on its edge, on a corner and inside.
  std::ostringstream outline;
  outline << "id,x,y\n";
  for (int k = 0; k < 10; ++k) outline << "sq," << k << ",0\n";
  for (int k = 0; k < 10; ++k) outline << "sq,10," << k << "\n";
  for (int k = 10; k > 0; --k) outline << "sq," << k << ",10\n";
  for (int k = 10; k > 0; --k) outline << "sq,0," << k << "\n";
  write(tmp.path() / "outline.csv", outline.str());
  write(tmp.path() / "lm.csv", "id,x,y\nsq,5,0\nsq,10,10\nsq,5,5\n");
  write(tmp.path() / "m.csv", "id,outline,landmarks\nsq,outline.csv,lm.csv\n");
  auto r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --out " + q(tmp.path() / "a"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string log = slurp(tmp.path() / "a" / "run.log");
  CHECK_THAT(log, Contains("landmark 0 moved inside") && Contains("landmark 1 moved inside"));
  // The strict policy refuses it and names the key that accepts it.
  r = run_cli("inspect " + q(tmp.path() / "m.csv") +
              " --set dataset.loading.landmarks.near_boundary=error --out " + q(tmp.path() / "b"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("m.csv:2: specimen 'sq'") && Contains("lies on the outline") &&
                           Contains("dataset.loading.landmarks.near_boundary"));

  // A landmark far outside is an error, unless the run does not use landmarks.
  write(tmp.path() / "far.csv", "id,x,y\nsq,50,50\n");
  write(tmp.path() / "m2.csv", "id,outline,landmarks\nsq,outline.csv,far.csv\n");
  r = run_cli("inspect " + q(tmp.path() / "m2.csv") + " --out " + q(tmp.path() / "c"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("lies outside the outline"));
  r = run_cli("inspect " + q(tmp.path() / "m2.csv") + " --set dataset.use_landmarks=false --out " +
              q(tmp.path() / "d"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(cell(tmp.path() / "d" / "specimens.csv", 0, "landmarks") == "0");
}

TEST_CASE("R write.csv row names and semicolon files with decimal commas are read",
          "[e2e][cli_inputs]") {
  fdaqc::test::TempDir tmp("dialects");
  // The same 2 x 1 rectangle (area 2) twice: as R writes it and as a German spreadsheet does.
  const double xs[] = {0, 0.5, 1, 1.5, 2, 2, 2, 1.5, 1, 0.5, 0, 0, 0, 0, 0, 0};
  const double ys[] = {0, 0, 0, 0, 0, 0.5, 1, 1, 1, 1, 1, 0.75, 0.5, 0.25, 0.1, 0.05};
  std::ostringstream r_csv, eu_csv;
  r_csv << "\"\",\"id\",\"x\",\"y\"\n";
  eu_csv << "id;x;y\n";
  for (int k = 0; k < 16; ++k) {
    r_csv << "\"" << k + 1 << "\",\"rect\"," << xs[k] << "," << ys[k] << "\n";
    std::ostringstream x, y;
    x << xs[k];
    y << ys[k];
    std::string xe = x.str(), ye = y.str();
    for (auto* s : {&xe, &ye})
      for (char& c : *s)
        if (c == '.') c = ',';
    eu_csv << "rect;" << xe << ";" << ye << "\n";
  }
  write(tmp.path() / "r.csv", r_csv.str());
  write(tmp.path() / "eu.csv", eu_csv.str());
  // Manifests in the same dialects: R's row names, and ';'.
  write(tmp.path() / "m_r.csv", "\"\",\"id\",\"outline\"\n\"1\",\"rect\",\"r.csv\"\n");
  write(tmp.path() / "m_eu.csv", "id;outline;scale\nrect;eu.csv;0,5\n");
  auto r = run_cli("inspect " + q(tmp.path() / "m_r.csv") + " --out " + q(tmp.path() / "a"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(std::stod(cell(tmp.path() / "a" / "specimens.csv", 0, "area")) == Approx(2.0));
  r = run_cli("inspect " + q(tmp.path() / "m_eu.csv") + " --out " + q(tmp.path() / "b"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // scale 0,5 = 0.5 per unit: area 2 * 0.25.
  CHECK(std::stod(cell(tmp.path() / "b" / "specimens.csv", 0, "area")) == Approx(0.5));
  CHECK(std::stod(cell(tmp.path() / "b" / "specimens.csv", 0, "scale")) == Approx(0.5));
  // An unnamed column that is not R's 1, 2, 3 row names is named with the fix.
  write(tmp.path() / "m_bad.csv", ",id,outline\nx,rect,r.csv\n");
  r = run_cli("inspect " + q(tmp.path() / "m_bad.csv") + " --out " + q(tmp.path() / "c"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("m_bad.csv:1: column 1 has no name") && Contains("row.names"));
}

TEST_CASE("manifest columns beyond the reserved ones are covariates and any can be the label",
          "[e2e][cli_inputs]") {
  fdaqc::test::TempDir tmp("covariates");
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  write(tmp.path() / "m.csv", "id,outline,label,sex,site\nb1," + (images / "Bone-1.png").string() +
                                  ",Bone,F,north\nh1," + (images / "Heart-1.png").string() +
                                  ",Heart,M,south\n");
  auto r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --set inspect.figures=false --out " +
                   q(tmp.path() / "a"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto table = tmp.path() / "a" / "specimens.csv";
  CHECK(cell(table, 0, "sex") == "F");
  CHECK(cell(table, 1, "site") == "south");
  CHECK(cell(table, 1, "label") == "Heart");
  r = run_cli("inspect " + q(tmp.path() / "m.csv") +
              " --set dataset.label_column=sex --set inspect.figures=false --out " +
              q(tmp.path() / "b"));
  REQUIRE(r.exit_code == 0);
  CHECK(cell(tmp.path() / "b" / "specimens.csv", 0, "label") == "F");
  r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --set dataset.label_column=colony --out " +
              q(tmp.path() / "c"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("dataset.label_column 'colony' is not a column") &&
                           Contains("sex") && Contains("site"));
}

TEST_CASE("export-outlines writes what the tracer found for Momocs and geomorph",
          "[e2e][cli_inputs]") {
  fdaqc::test::TempDir tmp("export");
  const auto images = fdaqc::test::source_path("data/bee_wings/images");
  write(tmp.path() / "m.csv", "id,outline,landmarks,label,preset\nw1," +
                                  (images / "AT-0001-031-003682-L.dw.png").string() +
                                  ",identifly,AT,bee_wing\n");
  const auto out = tmp.path() / "export";
  auto r = run_cli("export-outlines " + q(tmp.path() / "m.csv") + " --samples 120 --out " + q(out));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto rows = csv_rows(out / "outlines.csv");
  REQUIRE(rows.size() == 121);  // header + 120 points
  CHECK(rows[0] == std::vector<std::string>{"id", "point", "x", "y"});
  CHECK(rows[120][0] == "w1");
  CHECK(rows[120][1] == "119");
  const std::string tps = slurp(out / "outlines.tps");
  CHECK_THAT(tps, Contains("LM=19\n") && Contains("CURVES=1\nPOINTS=120\n") && Contains("ID=w1"));
  // fdaqc reads its own export back: the same outline (its CURVES= block) and landmarks.
  write(tmp.path() / "back.csv", "id,outline,landmarks\nw1," + (out / "outlines.tps").string() +
                                     "#w1," + (out / "outlines.tps").string() + "#w1\n");
  r = run_cli("inspect " + q(tmp.path() / "back.csv") + " --set inspect.figures=false --out " +
              q(tmp.path() / "back"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(cell(tmp.path() / "back" / "specimens.csv", 0, "outline_points") == "120");
  CHECK(cell(tmp.path() / "back" / "specimens.csv", 0, "landmarks") == "19");
}
