# The `fdaqc` command-line tool: run, inspect, plugins, register, map, morph, analyze, ...
file(GLOB FDAQC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fdaqc ${FDAQC_CLI_SOURCES})
target_link_libraries(fdaqc PRIVATE fdaqc_plugins CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(fdaqc PRIVATE FDAQC_VERSION_STRING="${PROJECT_VERSION}")
