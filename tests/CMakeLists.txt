# One Catch2 executable: unit tests mirror framework/, conformance suites run every registered
# plugin of a family through the same checks, e2e tests run the CLI on shipped data.
file(GLOB_RECURSE FDAQC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FDAQC_TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")  # own targets (tests/fuzz)
add_executable(fdaqc_tests ${FDAQC_TEST_SOURCES})
target_include_directories(fdaqc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdaqc_tests PRIVATE fdaqc_plugins Catch2::Catch2)
target_compile_definitions(fdaqc_tests PRIVATE
  FDAQC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FDAQC_CLI="$<TARGET_FILE:fdaqc>")
add_dependencies(fdaqc_tests fdaqc)
include(Catch)
catch_discover_tests(fdaqc_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES TIMEOUT 900)
