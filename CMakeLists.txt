cmake_minimum_required(VERSION 3.22)
project(fdaqc VERSION 0.1.0 LANGUAGES CXX)

# fdaqc: planar morphometry by elastic boundary registration (SRVF) and quasi-conformal
# interior maps (FDA-QC). Layout: framework/ (one library per module, knows no plugin; the
# aggregate fdaqc_framework links them all), plugins/ (each links only the framework),
# experiments/ (the `fdaqc` CLI), benchmarks/, tests/. docs/dependencies.md has the module
# graph and which module or plugin uses which library.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FDAQC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FDAQC_NATIVE "Optimise for the build machine (-march=native)" OFF)
option(FDAQC_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FDAQC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(FDAQC_FP_TRAP "Debug builds of the tests trap floating-point invalid, divide-by-zero and overflow" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(FDAQC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FDAQC_NATIVE)
  add_compile_options(-march=native)
endif()

# Fuzz targets (tests/fuzz, scripts/fuzz.sh, docs/reliability.md). With clang every library is
# instrumented for libFuzzer and built with ASan and UBSan.
option(FDAQC_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(FDAQC_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FdaqcModules)
include(FdaqcDependencies)

add_subdirectory(framework)
add_subdirectory(plugins)
# The declared module graph, for scripts/check_modules.sh (the module_graph test).
fdaqc_write_module_graph(${CMAKE_BINARY_DIR}/fdaqc_modules.txt)
add_subdirectory(experiments)
if(FDAQC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(FDAQC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FDAQC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
