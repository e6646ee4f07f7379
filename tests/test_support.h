#pragma once
// Helpers shared by the tests: paths into the source tree, temporary folders, CLI runs.
#include <filesystem>
#include <string>

namespace fdaqc::test {

/// Absolute path of a file in the source tree, e.g. source_path("data/bee_wings").
inline std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(FDAQC_SOURCE_DIR) / relative;
}

/// A fresh, empty temporary directory removed when the object goes out of scope.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Result of running the fdaqc CLI.
struct CliRun {
  int exit_code = 0;
  std::string output;  ///< stdout and stderr together
};

/// Runs `fdaqc ARGS` (the binary built alongside the tests) in the source directory.
CliRun run_cli(const std::string& args);

}  // namespace fdaqc::test
