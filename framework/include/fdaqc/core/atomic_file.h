#pragma once
// Atomic file writes (docs/method.md §8): content goes to "<path>.tmp-<pid>" and is renamed over
// <path> only when complete, so a killed run never leaves a truncated file that looks whole.
#include <filesystem>
#include <fstream>
#include <string>

namespace fdaqc {

/// Writes `content` to `path` atomically; creates parent folders. Throws IOError naming the
/// file and the system's reason (errno text) if it cannot be written.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// Overwrites `path` in place (not atomic). Only for the last status record of a run when the
/// atomic write failed, e.g. on a full disk, where truncating first frees the blocks the new
/// content needs. Throws IOError with the path and errno text.
void write_file_in_place(const std::filesystem::path& path, const std::string& content);

/// A stream whose file appears under its final name only after commit(). Destroying it
/// without commit() removes the temporary file.
class AtomicOfstream {
 public:
  /// Throws IOError naming `path` if the temporary file cannot be opened.
  explicit AtomicOfstream(std::filesystem::path path);
  ~AtomicOfstream();
  AtomicOfstream(const AtomicOfstream&) = delete;
  AtomicOfstream& operator=(const AtomicOfstream&) = delete;

  std::ofstream& stream() { return out_; }
  template <class T>
  AtomicOfstream& operator<<(const T& value) {
    out_ << value;
    return *this;
  }
  /// Flushes, closes and renames into place. Throws IOError on failure.
  void commit();
  /// Temporary file path (for libraries that write by path, e.g. image encoders).
  const std::filesystem::path& temporary_path() const { return tmp_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// For writers that take a file name (Cairo, OpenCV, OpenMesh): returns a temporary name next
/// to `path`; call commit_temporary(tmp, path) when the writer succeeded.
std::filesystem::path temporary_path_for(const std::filesystem::path& path);
/// Renames `tmp` onto `path`; throws IOError naming `path` on failure (and removes `tmp`).
void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path);

}  // namespace fdaqc
