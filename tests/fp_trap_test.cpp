// The floating-point trap of the test main (tests/fp_trap.h): it really turns invalid,
// divide-by-zero and overflow into SIGFPE, and Debug builds run every test with it on.
#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <csignal>
#include <cstdlib>

#include <catch2/catch.hpp>

#include "fp_trap.h"

namespace {

enum class Op { kDivideByZero, kInvalid, kOverflow, kUnderflow };

// Runs `op` in a forked child (optionally enabling the trap first); returns the signal that
// ended the child, or 0 if it exited normally.
int signal_of_child(Op op, bool enable) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::signal(SIGFPE, SIG_DFL);  // not Catch2's handler: die of the signal itself
    if (enable && !fdaqc::test::enable_fp_trap()) _exit(3);
    volatile double zero = 0.0;
    volatile double big = DBL_MAX;
    volatile double tiny = DBL_MIN;
    volatile double r = 0.0;
    switch (op) {
      case Op::kDivideByZero:
        r = 1.0 / zero;
        break;
      case Op::kInvalid:
        r = zero / zero;
        break;
      case Op::kOverflow:
        r = big * 10.0;
        break;
      case Op::kUnderflow:
        r = tiny * tiny;  // not trapped: underflow is ordinary
        break;
    }
    (void)r;
    _exit(0);
  }
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  if (WIFSIGNALED(status)) return WTERMSIG(status);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  return 0;
}

}  // namespace

TEST_CASE("the floating-point trap raises SIGFPE for invalid, divide-by-zero and overflow",
          "[fp_trap]") {
#if defined(__GLIBC__)
  CHECK(signal_of_child(Op::kDivideByZero, true) == SIGFPE);
  CHECK(signal_of_child(Op::kInvalid, true) == SIGFPE);
  CHECK(signal_of_child(Op::kOverflow, true) == SIGFPE);
  CHECK(signal_of_child(Op::kUnderflow, true) == 0);
#else
  WARN("no floating-point trap on this platform");
#endif
}

TEST_CASE("Debug test builds run with the floating-point trap on", "[fp_trap]") {
#if defined(FDAQC_TRAP_FP)
  // The trap of main() is on in this process: a child inherits it and dies of 1/0 unasked.
  CHECK(fdaqc::test::fp_trap_enabled());
  CHECK(signal_of_child(Op::kDivideByZero, false) == SIGFPE);
  CHECK(signal_of_child(Op::kInvalid, false) == SIGFPE);
#else
  // Release builds: off, and the same operations just give inf and NaN.
  CHECK_FALSE(fdaqc::test::fp_trap_enabled());
  CHECK(signal_of_child(Op::kDivideByZero, false) == 0);
  CHECK(signal_of_child(Op::kInvalid, false) == 0);
#endif
}
