#pragma once
// Progress of a long run (docs/method.md §8): on a terminal one self-overwriting line with
// done/total, rate and ETA; otherwise (CI, files) plain lines at every 10 %. Items kept from an
// earlier run (--resume) count as done but not towards the rate; the ETA appears only once the
// rate means something (see format_line()).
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
  /// Starts the clock now (the work proper begins: set-up such as shape preparation is not part
  /// of the rate) with `kept` items already done by an earlier run. Call before advance().
  void begin(long kept = 0);
  /// Marks `n` more items done. Thread-safe.
  void advance(long n = 1);
  /// Prints the closing line (once).
  void finish();
  long done() const { return done_.load(); }

  /// "pairs: 12/48 (25%) 3.1/s ETA 12s": the text of one progress line. `done` includes the
  /// `kept` items of an earlier run; the rate is (done - kept) / elapsed. The ETA is printed only
  /// once at least 5 % of this run's work and 3 s have passed (the first items of a source pay
  /// for its factorisation, so an earlier estimate overshoots by an order of magnitude);
  /// before that the line says "ETA after 5 %".
  static std::string format_line(const std::string& label, long done, long total,
                                 double elapsed_seconds, long kept = 0);

 private:
  void print(bool final_line);
  std::string label_;
  long total_;
  std::FILE* out_;
  bool tty_;
  std::atomic<long> done_{0};
  long kept_ = 0;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  int last_decile_ = -1;
  bool finished_ = false;
};

}  // namespace fdaqc
