#include "fdaqc/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

std::string errno_text(int err) { return err ? std::strerror(err) : "unknown error"; }

}  // namespace

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  return tmp;
}

void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IOError(path.string() + ": cannot write (" + ec.message() + ")");
  }
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  // POSIX calls, so the reported cause is the errno of the call that failed (ENOSPC, EFBIG...).
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = temporary_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw IOError(path.string() + ": cannot open for writing (" + errno_text(errno) + ")");
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      std::filesystem::remove(tmp, ec);
      throw IOError(path.string() + ": write failed (" + errno_text(err) + ")");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    std::filesystem::remove(tmp, ec);
    throw IOError(path.string() + ": write failed (" + errno_text(err) + ")");
  }
  commit_temporary(tmp, path);
}

void write_file_in_place(const std::filesystem::path& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw IOError(path.string() + ": cannot open for writing (" + errno_text(errno) + ")");
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw IOError(path.string() + ": write failed (" + errno_text(err) + ")");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0) throw IOError(path.string() + ": write failed (" + errno_text(errno) + ")");
}

AtomicOfstream::AtomicOfstream(std::filesystem::path path)
    : path_(std::move(path)), tmp_(temporary_path_for(path_)) {
  std::error_code ec;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  errno = 0;
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_)
    throw IOError(path_.string() + ": cannot open for writing (" + errno_text(errno) + ")");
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
  // A stream keeps no errno; the one left by the failing write(2) is the best cause known.
  const int before = errno;
  out_.flush();
  if (!out_)
    throw IOError(path_.string() + ": write failed (" + errno_text(errno ? errno : before) + ")");
  errno = 0;
  out_.close();
  if (out_.fail()) throw IOError(path_.string() + ": write failed (" + errno_text(errno) + ")");
  commit_temporary(tmp_, path_);
  committed_ = true;
}

}  // namespace fdaqc
