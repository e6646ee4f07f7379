# Plugins: each links only the framework. register_builtin.cpp lists every one explicitly (no
# static-initialiser self-registration: static libraries would drop it).
file(GLOB_RECURSE FDAQC_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT CGAL_FOUND)
  list(FILTER FDAQC_PLUGIN_SOURCES EXCLUDE REGEX "meshers/cgal_.*\\.cpp$")
endif()
add_library(fdaqc_plugins STATIC ${FDAQC_PLUGIN_SOURCES})
target_include_directories(fdaqc_plugins PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fdaqc_plugins PUBLIC fdaqc_framework PRIVATE fdaqc_cholmod Ceres::ceres PkgConfig::FFTW)
if(CGAL_FOUND)
  target_link_libraries(fdaqc_plugins PRIVATE CGAL::CGAL)
  target_compile_definitions(fdaqc_plugins PRIVATE FDAQC_HAVE_CGAL=1)
endif()
