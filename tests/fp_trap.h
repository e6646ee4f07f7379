#pragma once
// The floating-point trap of the test process (tests/main.cpp). Debug builds of the tests
// define FDAQC_TRAP_FP (tests/CMakeLists.txt, option FDAQC_FP_TRAP): an invalid operation
// (0/0, inf - inf, sqrt(-1), a NaN compared with <), a division by zero or an overflow then
// raises SIGFPE at the instruction that made it, so the test that produced the NaN or inf fails
// there (Catch2 reports "FATAL ERROR ... SIGFPE") instead of passing it on. Underflow and
// inexact results are not trapped: they are ordinary in floating point.
#include <cfenv>

namespace fdaqc::test {

/// The exceptions the trap turns into SIGFPE.
constexpr int kTrappedFpExceptions = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

/// Turns the trap on for the calling thread and the threads it starts later (they inherit the
/// floating-point environment). Returns false where the platform cannot trap (not glibc).
bool enable_fp_trap();

/// True if every exception of kTrappedFpExceptions traps in the calling thread.
bool fp_trap_enabled();

}  // namespace fdaqc::test
