#pragma once
// One folder per run (docs/method.md §8): the resolved configuration, a provenance record, a log,
// and the results, every file written atomically.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace fdaqc {

/// What produced a run: filled by the CLI, written as provenance.json.
struct Provenance {
  std::vector<std::string> command_line;
  int seed = 0;
  int threads = 0;
  std::vector<std::pair<std::string, std::string>> extra_dependencies;  ///< e.g. Ceres
  /// Absolute input paths of the run ("dataset.manifest" -> "/home/.../manifest.csv"), while
  /// config.resolved.yaml holds them relative to the run folder (relocatable_config()).
  std::vector<std::pair<std::string, std::string>> input_paths;
  int mpi_ranks = 0;  ///< ranks of the MPI job (0 = not run under MPI: no "mpi_ranks" key)
  /// Pairs each MPI rank computed ("mpi_pairs_per_rank"; written when not empty).
  std::vector<long> mpi_pairs_per_rank;
};

/// A copy of the resolved config `resolved` whose input paths (dataset.manifest, map.source,
/// map.target when they name files) are relative to the run folder `dir`, so that the folder
/// and its inputs can be moved together and `fdaqc run DIR/config.resolved.yaml` still finds
/// them. `absolute` (optional) receives each rewritten key with its absolute path.
YAML::Node relocatable_config(const YAML::Node& resolved, const std::filesystem::path& dir,
                              std::vector<std::pair<std::string, std::string>>* absolute);

class RunFolder {
 public:
  /// Creates (or re-opens, for --resume) the folder `dir`. Throws IOError naming it if it
  /// cannot be created.
  explicit RunFolder(std::filesystem::path dir);

  const std::filesystem::path& path() const { return dir_; }
  /// Path of a result file inside the run folder (parents created). Throws InputError if
  /// `relative` is empty, absolute or has a ".." component.
  std::filesystem::path file(const std::string& relative) const;

  /// Writes `config.resolved.yaml` (the config with every default filled in).
  void write_resolved_config(const YAML::Node& resolved) const;
  /// Writes provenance.json with start time now; finish() rewrites it with the end time.
  void start(const Provenance& provenance);
  void finish(const std::string& status);
  /// Records the pairs each MPI rank computed; written into provenance.json by finish().
  void set_mpi_pairs_per_rank(std::vector<long> pairs) {
    provenance_.mpi_pairs_per_rank = std::move(pairs);
  }

  /// Appends a time-stamped line to run.log. Thread-safe.
  void log(const std::string& line);

 private:
  void write_provenance(const std::string& status) const;
  std::filesystem::path dir_;
  Provenance provenance_;
  std::string start_time_;
  std::string end_time_;
  std::mutex log_mutex_;
  std::ofstream log_;
};

/// "2026-12-13T02:10:06Z".
std::string utc_timestamp();
/// Versions of the libraries the framework links (Eigen, OpenCV, Cairo, libpng, FFTW); those of
/// plugin libraries (CHOLMOD, Ceres) come in Provenance::extra_dependencies.
std::vector<std::pair<std::string, std::string>> framework_dependency_versions();

}  // namespace fdaqc
