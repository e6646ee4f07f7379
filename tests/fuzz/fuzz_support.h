#pragma once
// Shared by the fuzz targets (tests/fuzz/, docs/reliability.md): readers that take a path get
// the input through a per-process file in the temporary folder; an fdaqc::Error is an expected
// outcome (the input was refused with a message), anything else escaping is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc::fuzz {

/// Writes the input to "<tmp>/fdaqc-fuzz-<pid><suffix>" and returns the path.
inline std::filesystem::path input_file(const uint8_t* data, size_t size,
                                        const std::string& suffix) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("fdaqc-fuzz-" + std::to_string(::getpid()) + suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `f`, accepting fdaqc::Error (a refused input) and nothing else.
template <class F>
int run(F&& f) {
  try {
    f();
  } catch (const fdaqc::Error&) {
  }
  return 0;
}

}  // namespace fdaqc::fuzz
