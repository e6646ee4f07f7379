// Test main: Debug builds turn on the floating-point trap (tests/fp_trap.h: invalid,
// divide-by-zero and overflow raise SIGFPE), so a NaN or inf produced anywhere in the code
// under test fails loudly at the operation that made it (libigl's practice).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>

#include "fp_trap.h"

#if defined(__GLIBC__)
#include <fenv.h>
#endif

namespace fdaqc::test {

bool enable_fp_trap() {
#if defined(__GLIBC__)
  std::feclearexcept(FE_ALL_EXCEPT);
  return feenableexcept(kTrappedFpExceptions) != -1;
#else
  return false;
#endif
}

bool fp_trap_enabled() {
#if defined(__GLIBC__)
  return (fegetexcept() & kTrappedFpExceptions) == kTrappedFpExceptions;
#else
  return false;
#endif
}

}  // namespace fdaqc::test

int main(int argc, char* argv[]) {
#if defined(FDAQC_TRAP_FP)
  if (!fdaqc::test::enable_fp_trap()) {
    std::fprintf(stderr, "fdaqc_tests: cannot enable the floating-point trap on this platform\n");
    return 2;
  }
#endif
  return Catch::Session().run(argc, argv);
}
