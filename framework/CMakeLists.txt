# The framework library: core types, curve/mesh/QC/analysis algorithms, interfaces, registry,
# config, IO, figures and pipelines. It knows no plugin.
file(GLOB_RECURSE FDAQC_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fdaqc_framework STATIC ${FDAQC_FRAMEWORK_SOURCES})
target_include_directories(fdaqc_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdaqc_framework
  PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE OpenMeshCore fdaqc_cholmod fdaqc_opencv PkgConfig::CAIRO PkgConfig::PNG PkgConfig::FFTW)
target_compile_definitions(fdaqc_framework PRIVATE
  FDAQC_VERSION="${PROJECT_VERSION}" FDAQC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE FDAQC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FDAQC_GIT_REVISION)
  set(FDAQC_GIT_REVISION "unknown")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/pipeline/run_folder.cpp PROPERTIES
  COMPILE_DEFINITIONS "FDAQC_GIT_REVISION=\"${FDAQC_GIT_REVISION}\"")
