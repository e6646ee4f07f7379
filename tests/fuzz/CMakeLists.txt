# Fuzz targets of the readers (docs/reliability.md). With clang the targets link libFuzzer
# (-fsanitize=fuzzer; the top-level FDAQC_BUILD_FUZZERS block instruments every library with
# -fsanitize=fuzzer-no-link,address,undefined); with another compiler they link replay_main.cpp,
# which runs each input file once (seed replay, no mutation). scripts/fuzz.sh builds and runs
# them.
set(FDAQC_FUZZ_TARGETS tps outline_csv landmark_csv efd identifly manifest yaml_config)
foreach(name ${FDAQC_FUZZ_TARGETS})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE fdaqc_plugins)
endforeach()
