# Benchmarks: one executable, `fdaqc_bench`, prints tables comparing plugins side by side.
file(GLOB FDAQC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FDAQC_BENCH_SOURCES)
  add_executable(fdaqc_bench ${FDAQC_BENCH_SOURCES})
  target_link_libraries(fdaqc_bench PRIVATE fdaqc_plugins)
  # Shipped data (data/...) is found from any working directory.
  target_compile_definitions(fdaqc_bench PRIVATE FDAQC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
