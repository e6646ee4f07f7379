// Test main: turns on floating-point exceptions (invalid, divide-by-zero) in debug builds so a
// NaN produced anywhere in the code under test fails loudly (libigl's practice).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#if !defined(NDEBUG) && defined(__GLIBC__)
#include <fenv.h>
#endif

int main(int argc, char* argv[]) {
#if !defined(NDEBUG) && defined(__GLIBC__) && defined(FDAQC_TRAP_FP)
  feenableexcept(FE_INVALID | FE_DIVBYZERO);
#endif
  return Catch::Session().run(argc, argv);
}
