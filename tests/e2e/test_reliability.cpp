// Reliability of run folders through the real binary (docs/reliability.md): a resumed or
// merged run never reuses pairs of another config or dataset, a torn journal line is dropped
// with a warning, a new run starts a new journal, specimen ids never make files outside the run
// folder, write errors are reported with their path and cause, and bad bytes are refused at
// the boundary.
#include <sys/wait.h>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "test_support.h"

namespace {

using fdaqc::test::run_cli;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// Four MPEG-7 silhouettes; `swap` makes Heart-2 another image under the same id.
fs::path manifest(const fs::path& dir, const std::string& name, bool swap = false) {
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  std::ofstream out(dir / name);
  out << "id,outline,label\n";
  for (const char* id : {"Bone-1", "Bone-2", "Heart-1", "Heart-2"}) {
    std::string file = std::string(id) + ".png";
    if (swap && std::string(id) == "Heart-2") file = "Heart-3.png";
    out << id << "," << (images / file).string() << "," << std::string(id).substr(0, 4) << "\n";
  }
  return dir / name;
}

fs::path config(const fs::path& dir, const std::string& name, const fs::path& manifest_path) {
  std::ofstream out(dir / name);
  out << "task: analyze\ndataset: {manifest: " << manifest_path.string() << ", n_samples: 64}\n"
      << "analysis: {permutations: 0, figures: false}\n";
  return dir / name;
}

// Every regular file under `root`.
std::set<std::string> files_under(const fs::path& root) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), root).string());
  return out;
}

// Runs a shell command line (stdout and stderr together).
fdaqc::test::CliRun run_shell(const std::string& command) {
  fdaqc::test::CliRun run;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return {127, "popen failed"};
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return run;
}

}  // namespace

TEST_CASE(
    "resume refuses a journal of another config or dataset, drops a torn line, new runs truncate",
    "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-resume");
  const auto m = manifest(tmp.path(), "m.csv");
  const auto cfg = config(tmp.path(), "run.yaml", m);
  const auto k = tmp.path() / "K";
  auto r = run_cli("analyze " + q(cfg) + " --threads 2 --out " + q(k));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string journal = slurp(k / "pairs.journal.jsonl");
  // Header + 12 ordered pairs.
  CHECK(count_lines(journal) == 13);
  CHECK_THAT(journal.substr(0, journal.find('\n')),
             Catch::Matchers::Contains("fdaqc_journal_header"));
  const std::string resolved = slurp(k / "config.resolved.yaml");
  const std::string matrix = slurp(k / "matrices/d_fda.csv");

  SECTION("another registrar") {
    r = run_cli("analyze " + q(cfg) + " --out " + q(k) + " --resume --set registrar.type=full_dp");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Matchers::Contains(
                             "registrar.type: 'shift_sparse_dp' in the journal, 'full_dp' now"));
    // Refused before anything was written.
    CHECK(slurp(k / "config.resolved.yaml") == resolved);
    CHECK(slurp(k / "pairs.journal.jsonl") == journal);
  }
  SECTION("another sampling") {
    r = run_cli("analyze " + q(cfg) + " --out " + q(k) + " --resume --set dataset.n_samples=80");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output,
               Catch::Matchers::Contains("dataset.n_samples: '64' in the journal, '80' now"));
  }
  SECTION("a specimen swapped under the same id") {
    const auto swapped = config(tmp.path(), "swapped.yaml", manifest(tmp.path(), "s.csv", true));
    r = run_cli("analyze " + q(swapped) + " --out " + q(k) + " --resume");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output,
               Catch::Matchers::Contains("specimen 'Heart-2': its outline or landmarks changed"));
  }
  SECTION("threads and analysis options do not change pairs") {
    r = run_cli("analyze " + q(cfg) + " --out " + q(k) +
                " --resume --threads 1 --set analysis.beta_steps=50");
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK_THAT(slurp(k / "run.log"), Catch::Matchers::Contains("12 from the journal"));
  }
  SECTION("a journal without a header is refused") {
    spit(k / "pairs.journal.jsonl", journal.substr(journal.find('\n') + 1));
    r = run_cli("analyze " + q(cfg) + " --out " + q(k) + " --resume");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Matchers::Contains("no fingerprint header"));
  }
  SECTION("a torn last line is dropped with a warning; a new run truncates the journal") {
    const size_t last = journal.rfind('\n', journal.size() - 2);
    const std::string torn = journal.substr(0, last + 1) + journal.substr(last + 1, 40);
    spit(k / "pairs.journal.jsonl", torn);
    r = run_cli("analyze " + q(cfg) + " --out " + q(k) + " --resume");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output,
               Catch::Matchers::Contains(":13: warning: dropped an incomplete last line"));
    CHECK_THAT(slurp(k / "run.log"), Catch::Matchers::Contains("11 from the journal"));
    CHECK(slurp(k / "matrices/d_fda.csv") == matrix);
    // A run without --resume into the folder is refused (it holds a run); with --force it
    // replaces the torn journal with a new one, and that resumes cleanly.
    spit(k / "pairs.journal.jsonl", torn);
    r = run_cli("analyze " + q(cfg) + " --out " + q(k));
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Matchers::Contains("the run folder is not empty"));
    r = run_cli("analyze " + q(cfg) + " --out " + q(k) + " --force");
    REQUIRE(r.exit_code == 0);
    CHECK(count_lines(slurp(k / "pairs.journal.jsonl")) == 13);
    r = run_cli("analyze " + q(cfg) + " --out " + q(k) + " --resume");
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.output, !Catch::Matchers::Contains("malformed"));
    CHECK(slurp(k / "matrices/d_fda.csv") == matrix);
  }
}

TEST_CASE("merge refuses shards of another registrar or dataset", "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-merge");
  const auto m = manifest(tmp.path(), "m.csv");
  const auto cfg = config(tmp.path(), "run.yaml", m);
  const auto s0 = tmp.path() / "s0", s1 = tmp.path() / "s1";
  REQUIRE(run_cli("analyze " + q(cfg) + " --shard 0/2 --out " + q(s0)).exit_code == 0);
  REQUIRE(
      run_cli("analyze " + q(cfg) + " --shard 1/2 --out " + q(s1) + " --set registrar.type=full_dp")
          .exit_code == 0);
  auto r =
      run_cli("merge " + q(cfg) + " " + q(s0) + " " + q(s1) + " --out " + q(tmp.path() / "merged"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("s1/pairs.journal.jsonl"));
  CHECK_THAT(r.output, Catch::Matchers::Contains("registrar.type"));
  CHECK_FALSE(fs::exists(tmp.path() / "merged/matrices"));

  REQUIRE(run_cli("analyze " + q(cfg) + " --shard 1/2 --force --out " + q(s1)).exit_code == 0);
  const auto swapped = config(tmp.path(), "swapped.yaml", manifest(tmp.path(), "s.csv", true));
  r = run_cli("merge " + q(swapped) + " " + q(s0) + " " + q(s1) + " --out " +
              q(tmp.path() / "merged2"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("specimen 'Heart-2'"));
  r = run_cli("merge " + q(cfg) + " " + q(s0) + " " + q(s1) + " --out " +
              q(tmp.path() / "merged3"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
}

TEST_CASE("specimen ids and morph series never write outside the run folder",
          "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-paths");
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  fs::create_directories(tmp.path() / "work/userdata");
  spit(tmp.path() / "work/userdata/notes.png", "precious");
  {
    std::ofstream out(tmp.path() / "m.csv");
    out << "id,outline,label\n"
        << "../../work/userdata/notes," << (images / "Bone-1.png").string() << ",a\n"
        << "x/../../../victim," << (images / "Bone-2.png").string() << ",a\n"
        << "CON," << (images / "Heart-1.png").string() << ",b\n"
        << ".hidden," << (images / "Heart-2.png").string() << ",b\n";
  }
  {
    std::ofstream cfg(tmp.path() / "morph.yaml");
    cfg << "task: morph\ndataset: {manifest: " << (tmp.path() / "m.csv").string()
        << ", n_samples: 64}\nmorph: {series: ['../../work/userdata/notes', 'x/../../../victim'], "
           "steps: 2, figures: false}\n";
  }
  const auto before = files_under(tmp.path());
  const auto out = tmp.path() / "work/run";
  auto r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --out " + q(out));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(slurp(tmp.path() / "work/userdata/notes.png") == "precious");
  CHECK(fs::exists(out / "figures/%2E.%2F..%2Fwork%2Fuserdata%2Fnotes.png"));
  CHECK(fs::exists(out / "figures/%43ON.png"));
  CHECK(fs::exists(out / "figures/%2Ehidden.svg"));

  const auto morph_out = tmp.path() / "work/morph";
  r = run_cli("run " + q(tmp.path() / "morph.yaml") + " --out " + q(morph_out));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // Everything new is inside one of the two run folders.
  for (const auto& f : files_under(tmp.path())) {
    if (before.count(f)) continue;
    INFO(f);
    CHECK((f.rfind("work/run/", 0) == 0 || f.rfind("work/morph/", 0) == 0));
  }
  CHECK_FALSE(fs::exists(tmp.path() / "victim"));

  SECTION("two ids that differ only in case are one file name on some systems: refused") {
    std::ofstream m2(tmp.path() / "m2.csv");
    m2 << "id,outline\nWing," << (images / "Bone-1.png").string() << "\nwing,"
       << (images / "Bone-2.png").string() << "\n";
    m2.close();
    r = run_cli("inspect " + q(tmp.path() / "m2.csv") + " --out " + q(tmp.path() / "run2"));
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output,
               Catch::Matchers::Contains("ids 'Wing' and 'wing' give the same file name"));
  }
}

TEST_CASE("write errors are reported with their path and cause and the status becomes failed",
          "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-write");
  const auto m = manifest(tmp.path(), "m.csv");
  const auto cfg = config(tmp.path(), "run.yaml", m);
  // A file size limit makes writes beyond it fail with EFBIG ("File too large"), as a full disk
  // does with ENOSPC; SIGXFSZ is ignored so the write returns the error.
  auto limited = [&](int kib, const fs::path& out) {
    // /bin/sh counts ulimit -f in 512-byte blocks (POSIX).
    return run_shell("cd " + q(tmp.path()) + " && trap '' XFSZ && ulimit -f " +
                     std::to_string(kib * 2) + " && '" + FDAQC_CLI + "' analyze " + q(cfg) +
                     " --threads 1 --out " + q(out));
  };
  SECTION("the journal") {
    const auto out = tmp.path() / "j";
    const auto r = limited(4, out);
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output,
               Catch::Matchers::Contains("pairs.journal.jsonl: write failed (File too large)"));
    CHECK_THAT(slurp(out / "provenance.json"), Catch::Matchers::Contains("\"status\": \"failed\""));
  }
  // A result written after the pairs: the complete journal is reused by --resume, so the first
  // write that fails is the result file, which is blocked by a directory of the same name (the
  // rename of the finished temporary file onto it fails). That file, not provenance.json,
  // must be the error reported, and the status must become "failed".
  auto blocked_resume = [&](const fs::path& out, const fs::path& blocked) {
    fs::remove(out / blocked);
    fs::create_directories(out / blocked / "in-the-way");
    return run_cli("analyze " + q(cfg) + " --threads 1 --resume --out " + q(out));
  };
  const auto out = tmp.path() / "results";
  REQUIRE(run_cli("analyze " + q(cfg) + " --threads 1 --out " + q(out)).exit_code == 0);
  SECTION("pairs.csv") {
    const auto r = blocked_resume(out, "pairs.csv");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output,
               Catch::Matchers::Contains((out / "pairs.csv").string() + ": cannot write"));
    CHECK_THAT(r.output, !Catch::Matchers::Contains("provenance.json: write failed"));
    CHECK_THAT(slurp(out / "provenance.json"), Catch::Matchers::Contains("\"status\": \"failed\""));
    CHECK_THAT(slurp(out / "run.log"), Catch::Matchers::Contains("pairs.csv: cannot write"));
  }
  SECTION("a matrix") {
    fs::path matrix;
    for (const auto& e : fs::directory_iterator(out / "matrices"))
      if (e.path().extension() == ".csv") matrix = fs::relative(e.path(), out);
    REQUIRE(!matrix.empty());
    const auto r = blocked_resume(out, matrix);
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Matchers::Contains((out / matrix).string() + ": cannot write"));
    CHECK_THAT(slurp(out / "provenance.json"), Catch::Matchers::Contains("\"status\": \"failed\""));
  }
}

TEST_CASE("bytes that are not UTF-8 are refused at the boundary", "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-utf8");
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  spit(tmp.path() / "m.csv", "id,outline\nBone\xE9-1," + (images / "Bone-1.png").string() +
                                 "\nB2," + (images / "Bone-2.png").string() + "\n");
  auto r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --out " + q(tmp.path() / "a"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output,
             Catch::Matchers::Contains("m.csv:2: not valid UTF-8 (byte 0xE9 at column 5"));
  CHECK_THAT(r.output, !Catch::Matchers::Contains("internal error"));
  r = run_cli("inspect " + q(fdaqc::test::source_path("data/mpeg7/manifest.csv")) + " --out " +
              q(tmp.path() / "b\xff"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("is not valid UTF-8"));
  CHECK_THAT(r.output, !Catch::Matchers::Contains("internal error"));
}

namespace {

// A unit circle (or a w-by-h rectangle) as an outline CSV, shifted by `offset`.
fs::path circle_csv(const fs::path& dir, const std::string& name, double offset) {
  std::ofstream out(dir / name);
  out.precision(17);
  out << "x,y\n";
  for (int i = 0; i < 200; ++i) {
    const double t = 2.0 * 3.14159265358979323846 * i / 200;
    out << offset + std::cos(t) << "," << offset + std::sin(t) << "\n";
  }
  return dir / name;
}

fs::path rectangle_csv(const fs::path& dir, const std::string& name, double w, double h) {
  std::ofstream out(dir / name);
  out.precision(17);
  out << "x,y\n";
  const double c[4][2] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < 100; ++k) {
      const double f = k / 100.0;
      out << c[s][0] + f * (c[(s + 1) % 4][0] - c[s][0]) << ","
          << c[s][1] + f * (c[(s + 1) % 4][1] - c[s][1]) << "\n";
    }
  return dir / name;
}

}  // namespace

TEST_CASE("coordinates far from the origin do not fool area, orientation or registration",
          "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-coords");
  const auto c0 = circle_csv(tmp.path(), "c0.csv", 0.0);
  const auto c12 = circle_csv(tmp.path(), "c12.csv", 1e12);
  // The copy at 1e12 carries its coordinates' rounding (ulp(1e12) = 1.2e-4): the distance is
  // of that order, not 1.46 (a reversed orientation) and not a "zero area" refusal.
  auto r = run_cli("register " + q(c0) + " " + q(c12) + " --json");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto at = r.output.find("\"distance\": ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(r.output.substr(at + 12)) < 0.01);
  {
    std::ofstream m(tmp.path() / "m.csv");
    m << "id,outline\nc0," << c0.string() << "\n";
    for (double o : {1e8, 1e10, 1e12}) {
      const std::string id = "c" + std::to_string(static_cast<int>(std::log10(o)));
      m << id << "," << circle_csv(tmp.path(), id + ".csv", o).string() << "\n";
    }
  }
  r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --out " + q(tmp.path() / "i"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::stringstream rows(slurp(tmp.path() / "i/specimens.csv"));
  std::string row;
  std::getline(rows, row);
  int n = 0;
  while (std::getline(rows, row)) {
    // index,id,label,source,outline_points,landmarks,area,...
    std::stringstream fields(row);
    std::string f;
    for (int k = 0; k <= 6; ++k) std::getline(fields, f, ',');
    INFO(row);
    // The 200-gon's area, π·sin(2π/200)·100/π ≈ 3.1411; the bound is the input rounding.
    CHECK(std::stod(f) ==
          Approx(100.0 * std::sin(2.0 * 3.14159265358979323846 / 200)).epsilon(2e-3));
    ++n;
  }
  CHECK(n == 4);
}

TEST_CASE("degenerate outlines are named with the specimen", "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-degenerate");
  const auto c0 = circle_csv(tmp.path(), "c0.csv", 0.0);
  // 1000:1 is a valid outline but too thin for 200 samples: with the uniform mesh
  // (narrow_width 0) its mesh has no interior vertex.
  const auto thin = rectangle_csv(tmp.path(), "thin.csv", 1000.0, 1.0);
  auto r = run_cli("map " + q(thin) + " " + q(c0) + " --set mesher.params.narrow_width=0 --out " +
                   q(tmp.path() / "a"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("specimen 'thin': the outline is too thin"));
  CHECK_THAT(r.output, !Catch::Matchers::Contains("LbsAssembly"));
  // The default mesh puts a row of free vertices along narrow parts, so it maps.
  r = run_cli("map " + q(thin) + " " + q(c0) + " --out " + q(tmp.path() / "a2"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  const auto sliver = rectangle_csv(tmp.path(), "sliver.csv", 1e6, 1.0);
  r = run_cli("map " + q(sliver) + " " + q(c0) + " --out " + q(tmp.path() / "b"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("outline is a sliver"));
  // The file is named once, not "sliver.csv: sliver.csv: ...".
  const std::string first = r.output.substr(r.output.find("error: "));
  const std::string name = sliver.string();
  CHECK(first.find(name) != std::string::npos);
  CHECK(first.find(name, first.find(name) + 1) == std::string::npos);
}

TEST_CASE("config mistakes get the valid choices, not a YAML library error", "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-config");
  const auto m = manifest(tmp.path(), "m.csv");
  const auto cfg = config(tmp.path(), "run.yaml", m);
  spit(tmp.path() / "short.yaml",
       "task: analyze\ndataset: {manifest: " + m.string() + "}\nmesher: nonexistent\n");
  auto r = run_cli("run " + q(tmp.path() / "short.yaml") + " --out " + q(tmp.path() / "a"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("short.yaml:3:"));
  CHECK_THAT(r.output, Catch::Matchers::Contains("unknown mesher 'nonexistent'; valid choices"));
  r = run_cli("run " + q(cfg) + " --set registrar=fulldp --out " + q(tmp.path() / "b"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("unknown registrar 'fulldp'; valid choices"));
  spit(tmp.path() / "key.yaml", "task: analyze\n? [a, b]\n: 1\n");
  r = run_cli("run " + q(tmp.path() / "key.yaml") + " --out " + q(tmp.path() / "c"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("key.yaml:2:"));
  CHECK_THAT(r.output, Catch::Matchers::Contains("a key must be a plain name"));
  CHECK_THAT(r.output, !Catch::Matchers::Contains("internal error"));
}

TEST_CASE("an outline landmark index of INT_MIN with index base 1 is refused, not wrapped",
          "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-index");
  const auto c0 = circle_csv(tmp.path(), "c0.csv", 0.0);
  spit(tmp.path() / "lm.csv", "id,point\nc0,-2147483648\n");
  spit(tmp.path() / "m.csv", "id,outline,outline_landmarks\nc0," + c0.string() + "," +
                                 (tmp.path() / "lm.csv").string() + "\n");
  const auto r =
      run_cli("inspect " + q(tmp.path() / "m.csv") +
              " --set dataset.loading.landmark_csv.index_base=1 --out " + q(tmp.path() / "o"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains(
                           "lm.csv:2: point index '-2147483648' is not a valid outline index"));
}

TEST_CASE("unique labels skip PERMANOVA instead of aborting the analysis", "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-labels");
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  {
    std::ofstream out(tmp.path() / "m.csv");
    out << "id,outline,label\n";
    for (const char* id : {"Bone-1", "Heart-1", "apple-1"})
      out << id << "," << (images / (std::string(id) + ".png")).string() << "," << id << "\n";
  }
  const auto cfg = config(tmp.path(), "run.yaml", tmp.path() / "m.csv");
  const auto r = run_cli("analyze " + q(cfg) + " --out " + q(tmp.path() / "k"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(tmp.path() / "k/scores.csv"));
  CHECK_THAT(slurp(tmp.path() / "k/run.log"),
             Catch::Matchers::Contains("permanova: skipped, every specimen has its own label"));
}

TEST_CASE("shards on a task other than analyze are refused, not ignored", "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-shard");
  const auto m = manifest(tmp.path(), "m.csv");
  spit(tmp.path() / "map.yaml", "task: map\ndataset: {manifest: " + m.string() +
                                    ", n_samples: 64}\nmap: {source: Bone-1, target: Bone-2}\n");
  const auto r =
      run_cli("run " + q(tmp.path() / "map.yaml") + " --shard 0/2 --out " + q(tmp.path() / "o"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("only the analyze task runs in shards"));
  CHECK_FALSE(fs::exists(tmp.path() / "o"));
}

TEST_CASE("an image with more pixels than the limit is refused before it is decoded",
          "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-pixels");
  // A PNG signature and an IHDR chunk claiming 16000 x 16000 (the rest is missing: nothing is
  // decoded, the size alone is refused).
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\0\x3e\x80\0\0\x3e\x80\x08\0\0\0\0", 13);
  spit(tmp.path() / "big.png", png);
  spit(tmp.path() / "m.csv", "id,outline\nbig," + (tmp.path() / "big.png").string() + "\n");
  auto r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --out " + q(tmp.path() / "a"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains(
                           "image is 16000 x 16000 = 256000000 pixels, more than the limit of "
                           "100000000 (set FDAQC_MAX_IMAGE_PIXELS to raise it)"));
  // The limit is configurable; a real image over a lowered limit is refused as well.
  r = run_shell("FDAQC_MAX_IMAGE_PIXELS=1000 '" + std::string(FDAQC_CLI) + "' inspect " +
                q(fdaqc::test::source_path("data/mpeg7/manifest.csv")) + " --out " +
                q(tmp.path() / "b"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("more than the limit of 1000"));
}

TEST_CASE("a specimen with more landmarks than the limit is refused", "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-landmarks");
  const auto c0 = circle_csv(tmp.path(), "c0.csv", 0.0);
  {
    std::ofstream lm(tmp.path() / "lm.csv");
    lm << "id,x,y\n";
    for (int k = 0; k < 30; ++k) lm << "c0," << 0.01 * k << "," << 0.005 * k << "\n";
  }
  spit(tmp.path() / "m.csv",
       "id,outline,landmarks\nc0," + c0.string() + "," + (tmp.path() / "lm.csv").string() + "\n");
  auto r = run_shell("FDAQC_MAX_LANDMARKS=20 '" + std::string(FDAQC_CLI) + "' inspect " +
                     q(tmp.path() / "m.csv") + " --out " + q(tmp.path() / "a"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains(
                           "30 landmarks, more than the limit of 20 (set FDAQC_MAX_LANDMARKS"));
  r = run_cli("inspect " + q(tmp.path() / "m.csv") + " --out " + q(tmp.path() / "b"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
}

TEST_CASE("a clusterer that cannot cluster the dataset fails before the pairs are computed",
          "[e2e][reliability]") {
  fdaqc::test::TempDir tmp("reliability-spectral");
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  {
    std::ofstream out(tmp.path() / "m.csv");
    out << "id,outline,label\n";
    for (const char* id : {"Bone-1", "Heart-1", "apple-1"})
      out << id << "," << (images / (std::string(id) + ".png")).string() << "," << id << "\n";
  }
  const auto cfg = config(tmp.path(), "run.yaml", tmp.path() / "m.csv");
  const auto r = run_cli("analyze " + q(cfg) + " --set clusterer.type=spectral" +
                         " --set clusterer.params.k=4 --out " + q(tmp.path() / "k"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("spectral: k = 4 exceeds the 3 specimens"));
  CHECK_FALSE(fs::exists(tmp.path() / "k/pairs.journal.jsonl"));
}
