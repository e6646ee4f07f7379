// The README's commands run as written: every `fdaqc ...` line of its ```sh blocks (with --out
// pointed into a temporary folder) and its example YAML config, on the shipped data.
#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_support.h"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Block {
  std::string language;
  std::string text;
};

std::vector<Block> fenced_blocks(const std::string& markdown) {
  std::vector<Block> out;
  std::stringstream in(markdown);
  std::string line;
  Block* open = nullptr;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (open) {
        open = nullptr;
      } else {
        out.push_back({line.substr(3), ""});
        open = &out.back();
      }
    } else if (open) {
      open->text += line + "\n";
    }
  }
  return out;
}

/// The `fdaqc ...` commands of a shell block, continuation lines joined.
std::vector<std::string> fdaqc_commands(const std::string& block) {
  std::vector<std::string> out;
  std::stringstream in(block);
  std::string line, joined;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\\') {
      joined += line.substr(0, line.size() - 1) + " ";
      continue;
    }
    joined += line;
    if (joined.rfind("fdaqc ", 0) == 0) out.push_back(joined.substr(6));
    joined.clear();
  }
  return out;
}

}  // namespace

TEST_CASE("every fdaqc command of the README runs as written", "[e2e][readme][slow]") {
  fdaqc::test::TempDir tmp("readme");
  const auto blocks = fenced_blocks(slurp(fdaqc::test::source_path("README.md")));
  int commands = 0, yaml = 0;
  for (const auto& b : blocks) {
    if (b.language == "sh") {
      for (std::string args : fdaqc_commands(b.text)) {
        // Results go to the temporary folder instead of runs/.
        const std::string out = (tmp.path() / ("cmd" + std::to_string(commands))).string();
        args = std::regex_replace(args, std::regex("--out \\S+"), "--out '" + out + "'");
        INFO("fdaqc " << args);
        const auto r = fdaqc::test::run_cli(args);
        INFO(r.output);
        CHECK(r.exit_code == 0);
        if (args.rfind("map data/kew_leaves", 0) == 0) {
          // The README states d_FDA 0.2650 (4 decimals) for this pair.
          const auto at = r.output.find("d_FDA ");
          REQUIRE(at != std::string::npos);
          CHECK(std::stod(r.output.substr(at + 6)) == Approx(0.2650).margin(5e-5));
        }
        ++commands;
      }
    } else if (b.language == "yaml" && b.text.rfind("task:", 0) == 0) {
      // The example config, placed where its relative paths point (configs/examples/ is two
      // levels below the data).
      const auto dir = tmp.path() / "configs" / "examples";
      fs::create_directories(dir);
      fs::create_directory_symlink(fdaqc::test::source_path("data"), tmp.path() / "data");
      std::ofstream(dir / "readme.yaml") << b.text;
      const auto r = fdaqc::test::run_cli("run '" + (dir / "readme.yaml").string() +
                                          "' --set inspect.figures=false --out '" +
                                          (tmp.path() / "yaml").string() + "'");
      INFO(b.text << r.output);
      CHECK(r.exit_code == 0);
      ++yaml;
    }
  }
  CHECK(commands >= 4);
  CHECK(yaml == 1);
}
