#include "fdaqc/pipeline/interrupt.h"

#include <atomic>
#include <csignal>

namespace fdaqc {

namespace {

// Lock-free, so reading and writing it in a signal handler is safe.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the stop flag must be lock-free");

extern "C" void on_stop_signal(int sig) {
  // The second signal restores the default action and re-raises: the user insists.
  if (g_signal.exchange(sig) != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

void install_stop_handlers() {
  static const bool installed = [] {
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    return true;
  }();
  (void)installed;
}

bool stop_requested() { return g_signal.load() != 0; }

std::string stop_signal_name() {
  switch (g_signal.load()) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case 0:
      return "";
    default:
      return "signal " + std::to_string(g_signal.load());
  }
}

}  // namespace fdaqc
