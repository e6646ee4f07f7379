#include "fdaqc/pipeline/run_folder.h"

#include <cairo.h>
#include <fftw3.h>
#include <png.h>

#include <Eigen/Core>
#include <ctime>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>
#include <thread>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"

#ifndef FDAQC_GIT_REVISION
#define FDAQC_GIT_REVISION "unknown"
#endif

namespace fdaqc {

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::vector<std::pair<std::string, std::string>> framework_dependency_versions() {
  auto v3 = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  return {
      {"eigen", v3(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"opencv", CV_VERSION},
      {"cairo", cairo_version_string()},
      {"libpng", png_get_libpng_ver(nullptr)},
      {"fftw", fftw_version},
  };
}

RunFolder::RunFolder(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw IOError(dir_.string() + ": cannot create the run folder (" + ec.message() + ")");
  log_.open(dir_ / "run.log", std::ios::app);
  if (!log_) throw IOError((dir_ / "run.log").string() + ": cannot open the log");
}

std::filesystem::path RunFolder::file(const std::string& relative) const {
  // The last line of defence behind safe_file_name() (core/file_names.h): nothing a run writes
  // may leave its folder.
  const std::filesystem::path rel(relative);
  bool escapes = rel.empty() || rel.is_absolute() || rel.has_root_name();
  for (const auto& part : rel)
    if (part == "..") escapes = true;
  if (escapes)
    throw InputError(dir_.string() + ": refusing to write '" + relative +
                     "', which is not a path inside the run folder");
  std::filesystem::path p = dir_ / rel;
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);
  return p;
}

YAML::Node relocatable_config(const YAML::Node& resolved, const std::filesystem::path& dir,
                              std::vector<std::pair<std::string, std::string>>* absolute) {
  namespace fs = std::filesystem;
  YAML::Node out = YAML::Clone(resolved);
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(fs::absolute(dir), ec);
  auto relocate = [&](const char* section, const char* key) {
    if (!out[section] || !out[section].IsMap() || !out[section][key] ||
        !out[section][key].IsScalar())
      return;
    const std::string value = out[section][key].as<std::string>();
    if (value.empty()) return;
    // `file#selector`: only the file part is a path (a '#' inside an existing name is kept).
    std::string file = value, selector;
    const size_t hash = value.rfind('#');
    if (hash != std::string::npos && !fs::exists(value, ec)) {
      file = value.substr(0, hash);
      selector = value.substr(hash);
    }
    const fs::path p(file);
    if (!p.is_absolute() || !fs::exists(p, ec)) return;  // a specimen id, or not a file
    const fs::path rel = fs::weakly_canonical(p, ec).lexically_relative(base);
    if (rel.empty()) return;
    out[section][key] = rel.generic_string() + selector;
    if (absolute) absolute->emplace_back(std::string(section) + "." + key, value);
  };
  relocate("dataset", "manifest");
  relocate("map", "source");
  relocate("map", "target");
  relocate("template", "compare");
  return out;
}

void RunFolder::write_resolved_config(const YAML::Node& resolved) const {
  YAML::Emitter e;
  e << resolved;
  write_file_atomic(dir_ / "config.resolved.yaml",
                    "# Resolved fdaqc config: every default filled in. Feed it back with\n"
                    "#   fdaqc run config.resolved.yaml\n"
                    "# to reproduce this run. Paths are relative to this folder (the absolute\n"
                    "# ones are in provenance.json).\n" +
                        std::string(e.c_str()) + "\n");
}

void RunFolder::start(const Provenance& provenance) {
  provenance_ = provenance;
  start_time_ = utc_timestamp();
  write_provenance("running");
  log("run started");
}

void RunFolder::finish(const std::string& status) {
  end_time_ = utc_timestamp();
  write_provenance(status);
  log("run finished: " + status);
}

void RunFolder::log(const std::string& line) {
  std::lock_guard<std::mutex> lock(log_mutex_);
  log_ << utc_timestamp() << " " << line << "\n";
  log_.flush();
}

void RunFolder::write_provenance(const std::string& status) const {
  nlohmann::json j;
  j["fdaqc_version"] = FDAQC_VERSION;
  j["git_revision"] = FDAQC_GIT_REVISION;
  j["compiler"] = std::string("g++ ") + __VERSION__;
  nlohmann::json deps = nlohmann::json::object();
  for (const auto& [k, v] : framework_dependency_versions()) deps[k] = v;
  for (const auto& [k, v] : provenance_.extra_dependencies) deps[k] = v;
  j["dependencies"] = deps;
  j["command_line"] = provenance_.command_line;
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& [k, v] : provenance_.input_paths) inputs[k] = v;
  j["input_paths"] = inputs;
  j["seed"] = provenance_.seed;
  j["threads"] = provenance_.threads;
  if (provenance_.mpi_ranks > 0) j["mpi_ranks"] = provenance_.mpi_ranks;
  if (!provenance_.mpi_pairs_per_rank.empty())
    j["mpi_pairs_per_rank"] = provenance_.mpi_pairs_per_rank;
  j["hardware_threads"] = std::thread::hardware_concurrency();
  j["start_time"] = start_time_;
  j["end_time"] = end_time_;
  j["status"] = status;
  const std::string text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  try {
    write_file_atomic(dir_ / "provenance.json", text);
  } catch (const IOError&) {
    // On a full disk the temporary copy cannot be written, but rewriting the file in place
    // reuses its blocks: the status must not stay "running" next to partial results.
    try {
      write_file_in_place(dir_ / "provenance.json", text);
    } catch (const IOError&) {
    }
    throw;
  }
}

}  // namespace fdaqc
