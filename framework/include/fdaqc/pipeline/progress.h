#pragma once
// Progress of a long run (docs/method.md §8): on a terminal one self-overwriting line with
// done/total, rate and ETA; otherwise (CI, files) plain lines at every 10 %.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace fdaqc {

class ProgressReporter {
 public:
  /// `total` work items; `out` is where the progress goes (stderr by default).
  ProgressReporter(std::string label, long total, std::FILE* out = stderr);
  /// Marks `n` more items done. Thread-safe.
  void advance(long n = 1);
  /// Prints the closing line (once).
  void finish();
  long done() const { return done_.load(); }

  /// "12/48 (25%) 3.1/s ETA 12s": the text of one progress line.
  static std::string format_line(const std::string& label, long done, long total,
                                 double elapsed_seconds);

 private:
  void print(bool final_line);
  std::string label_;
  long total_;
  std::FILE* out_;
  bool tty_;
  std::atomic<long> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  int last_decile_ = -1;
  bool finished_ = false;
};

}  // namespace fdaqc
