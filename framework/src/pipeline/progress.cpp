#include "fdaqc/pipeline/progress.h"

#include <unistd.h>

#include <cmath>
#include <sstream>

namespace fdaqc {

ProgressReporter::ProgressReporter(std::string label, long total, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      tty_(out && ::isatty(::fileno(out))),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

std::string ProgressReporter::format_line(const std::string& label, long done, long total,
                                          double elapsed, long kept) {
  std::ostringstream s;
  const double pct =
      total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  const long fresh = done - kept;
  const double rate = elapsed > 0 ? static_cast<double>(fresh) / elapsed : 0.0;
  s << label << ": " << done << "/" << total << " (" << static_cast<int>(std::floor(pct)) << "%)";
  if (kept > 0) s << ", " << kept << " kept";
  s.precision(3);
  s << " " << rate << "/s";
  const long to_do = total - kept;
  if (done < total) {
    const bool meaningful = rate > 0 && 20 * fresh >= to_do && elapsed >= 3.0;
    if (meaningful)
      s << " ETA " << static_cast<long>(std::ceil(static_cast<double>(total - done) / rate)) << "s";
    else if (20 * fresh < to_do)
      s << " ETA after 5%";
    // else: 5 % done in under 3 s, a short run; an estimate from so little time would jump.
  } else {
    s << " elapsed " << static_cast<long>(std::ceil(elapsed)) << "s";
  }
  return s.str();
}

void ProgressReporter::begin(long kept) {
  std::lock_guard<std::mutex> lock(mutex_);
  kept_ = kept;
  done_.store(kept);
  start_ = std::chrono::steady_clock::now();
  last_print_ = start_;
  last_decile_ = total_ > 0 ? static_cast<int>(10 * kept / total_) : 10;
}

void ProgressReporter::advance(long n) {
  const long now_done = done_.fetch_add(n) + n;
  if (!out_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_print_ > std::chrono::milliseconds(200) || now_done == total_) {
      last_print_ = now;
      print(false);
    }
  } else {
    const int decile = total_ > 0 ? static_cast<int>(10 * now_done / total_) : 10;
    if (decile != last_decile_) {
      last_decile_ = decile;
      print(false);
    }
  }
}

void ProgressReporter::finish() {
  if (!out_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  print(true);
}

void ProgressReporter::print(bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string line = format_line(label_, done_.load(), total_, elapsed, kept_);
  if (tty_) {
    std::fprintf(out_, "\r%s\033[K%s", line.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

}  // namespace fdaqc
