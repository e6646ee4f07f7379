# One Catch2 executable: unit tests mirror framework/, conformance suites run every registered
# plugin of a family through the same checks, e2e tests run the CLI on shipped data.
file(GLOB_RECURSE FDAQC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FDAQC_TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")  # own targets (tests/fuzz)
list(FILTER FDAQC_TEST_SOURCES EXCLUDE REGEX "/tests/consumer/")  # a project of its own
add_executable(fdaqc_tests ${FDAQC_TEST_SOURCES})
target_include_directories(fdaqc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# cairo: the viz tests read back the PNGs they draw.
target_link_libraries(fdaqc_tests PRIVATE fdaqc_plugins Catch2::Catch2 PkgConfig::CAIRO
                                           nlohmann_json::nlohmann_json)
target_compile_definitions(fdaqc_tests PRIVATE
  FDAQC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FDAQC_CLI="$<TARGET_FILE:fdaqc>")
# Debug builds trap floating-point invalid, divide-by-zero and overflow in the test process
# (tests/main.cpp, tests/fp_trap.h), so a NaN or inf produced by the code under test fails at
# the operation that made it.
if(FDAQC_FP_TRAP)
  target_compile_definitions(fdaqc_tests PRIVATE $<$<CONFIG:Debug>:FDAQC_TRAP_FP=1>)
endif()
add_dependencies(fdaqc_tests fdaqc)
include(Catch)
# Test cases tagged [slow] repeat at size what other cases check on small inputs; the
# sanitizer build leaves them out (they add time there, not code paths).
if(FDAQC_SANITIZE)
  catch_discover_tests(fdaqc_tests TEST_SPEC "~[slow]" WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT 900)
else()
  catch_discover_tests(fdaqc_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES TIMEOUT 900)
endif()

# The module graph: no cycle, every #include of a module is a declared dependency with the
# right visibility, every declared dependency is used, every source is in its module's list
# (scripts/check_modules.sh). The second test proves the check fails on a broken graph.
add_test(NAME module_graph
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_modules.sh ${CMAKE_BINARY_DIR}/fdaqc_modules.txt)
add_test(NAME module_graph_rejects_violations
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_modules.sh --self-test)

# The pairwise analysis across MPI ranks, end to end through the CLI (tests/mpi/mpi_e2e.sh):
# mpirun -n 2 and -n 3 against one process, a killed job resumed, a dead rank, failed pairs, a
# refused task. Open MPI refuses to start as root unless told (CI containers run as root).
set(FDAQC_MPI_SCENARIOS same resume dead_rank failed_pair refused)
set(FDAQC_MPI_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                       OMPI_MCA_rmaps_base_oversubscribe=1)
if(FDAQC_SANITIZE)
  # Open MPI's memory patcher rewrites entry points that ASan intercepts; its developers
  # advise switching it off in sanitizer builds (open-mpi/ompi#13069), never in production.
  list(APPEND FDAQC_MPI_TEST_ENV "OMPI_MCA_memory=^patcher")
endif()
foreach(scenario IN LISTS FDAQC_MPI_SCENARIOS)
  if(FDAQC_MPI_FOUND)
    add_test(NAME mpi_${scenario}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_e2e.sh $<TARGET_FILE:fdaqc>
              ${MPIEXEC_EXECUTABLE} ${scenario})
    set_tests_properties(mpi_${scenario} PROPERTIES LABELS mpi TIMEOUT 600
      ENVIRONMENT "${FDAQC_MPI_TEST_ENV}")
  else()
    add_test(NAME mpi_${scenario}
      COMMAND bash -c "echo 'mpi_${scenario} SKIPPED: fdaqc was built without MPI (FDAQC_WITH_MPI=OFF or Open MPI not found: apt-get install libopenmpi-dev openmpi-bin)'; exit 77")
    set_tests_properties(mpi_${scenario} PROPERTIES LABELS mpi SKIP_RETURN_CODE 77)
  endif()
endforeach()
