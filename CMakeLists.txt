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
# The Python package fdaqc (python/; docs/python.md) and the install rules with the CMake and
# pkg-config packages (cmake/FdaqcInstall.cmake).
# A sanitized module could not be imported by an uninstrumented python3, so the ASan build
# leaves it out (and its pytest suite, and the consumer test, which links the sanitized
# libraries): both run in the Release pass.
if(FDAQC_SANITIZE OR FDAQC_BUILD_FUZZERS)
  set(fdaqc_python_default OFF)
else()
  set(fdaqc_python_default ON)
endif()
option(FDAQC_BUILD_PYTHON "Build the Python module fdaqc (needs pybind11-dev, python3-dev)"
       ${fdaqc_python_default})
set(FDAQC_HAVE_PYTHON OFF)
if(FDAQC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(FdaqcInstall)
if(FDAQC_BUILD_TESTS AND NOT FDAQC_SANITIZE AND NOT FDAQC_BUILD_FUZZERS)
  # tests/python: the pytest suite of the module, against the build tree's package.
  if(FDAQC_HAVE_PYTHON)
    add_test(NAME python_module
      COMMAND ${FDAQC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${PROJECT_SOURCE_DIR}/tests/python
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_module PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FDAQC_CLI=$<TARGET_FILE:fdaqc>;PYTHONDONTWRITEBYTECODE=1")
  endif()
  # tests/consumer: a project built against this build installed into a fresh prefix.
  find_program(FDAQC_CCACHE ccache)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_BINARY_DIR}/consumer "-DLAUNCHER=$<$<BOOL:${FDAQC_CCACHE}>:${FDAQC_CCACHE}>"
            -P ${PROJECT_SOURCE_DIR}/tests/consumer/run.cmake)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 900)
endif()
