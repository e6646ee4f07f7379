#include "fdaqc/core/atomic_file.h"

#include <unistd.h>

#include "fdaqc/core/errors.h"

namespace fdaqc {

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  return tmp;
}

void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IOError(path.string() + ": cannot write (" + ec.message() + ")");
  }
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  AtomicOfstream out(path);
  out.stream() << content;
  out.commit();
}

AtomicOfstream::AtomicOfstream(std::filesystem::path path)
    : path_(std::move(path)), tmp_(temporary_path_for(path_)) {
  std::error_code ec;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw IOError(path_.string() + ": cannot open for writing");
  out_.precision(17);
}

AtomicOfstream::~AtomicOfstream() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicOfstream::commit() {
  out_.flush();
  if (!out_) throw IOError(path_.string() + ": write failed");
  out_.close();
  commit_temporary(tmp_, path_);
  committed_ = true;
}

}  // namespace fdaqc
