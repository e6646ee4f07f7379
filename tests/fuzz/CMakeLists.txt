# Fuzz targets of the readers (docs/reliability.md). With clang the targets link libFuzzer
# (-fsanitize=fuzzer; the top-level FDAQC_BUILD_FUZZERS block instruments every library with
# -fsanitize=fuzzer-no-link,address,undefined); with another compiler they link replay_main.cpp,
# which runs each input file once (seed replay, no mutation). scripts/fuzz.sh builds and runs
# them.
#
# Each target links only the module its reader lives in, so building the CI set (the readers
# and the YAML config parser) compiles core, io and config, not the whole framework.
# fuzz_run_config also resolves the plugin slots and so needs every plugin; it is for longer
# runs by hand (scripts/fuzz.sh run_config).
set(FDAQC_FUZZ_TARGETS tps outline_csv landmark_csv efd identifly manifest yaml_config run_config)
set(fuzz_deps_tps fdaqc_io)
set(fuzz_deps_outline_csv fdaqc_io)
set(fuzz_deps_landmark_csv fdaqc_io)
set(fuzz_deps_efd fdaqc_io)
set(fuzz_deps_identifly fdaqc_io)
set(fuzz_deps_manifest fdaqc_io)
set(fuzz_deps_yaml_config fdaqc_config)
set(fuzz_deps_run_config fdaqc_plugins)
foreach(name ${FDAQC_FUZZ_TARGETS})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${fuzz_deps_${name}})
endforeach()
