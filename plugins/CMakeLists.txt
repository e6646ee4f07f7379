# Plugins: each links only the framework. register_builtin.cpp lists every one explicitly (no
# static-initialiser self-registration: static libraries would drop it).
#
# A plugin that needs a library of its own is a target of its own that links it, so the
# library is linked only where it is called: CHOLMOD (lbs_cholmod), CGAL (the meshers), Ceres
# (ceres_continuous; optional: without Ceres the target is not built and the plugin not
# registered). Every other plugin is picked up from its .cpp file by the glob below.
file(GLOB_RECURSE FDAQC_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(FDAQC_OWN_TARGET_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/beltrami/lbs_cholmod.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/registrars/ceres_continuous.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/meshers/cgal_delaunay.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/meshers/distmesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/meshers/mesher_common.cpp)
list(REMOVE_ITEM FDAQC_PLUGIN_SOURCES ${FDAQC_OWN_TARGET_SOURCES})

# Both meshers share the constrained Delaunay triangulation of cgal_delaunay.cpp.
fdaqc_add_plugin_target(fdaqc_plugin_meshers
  SOURCES meshers/cgal_delaunay.cpp meshers/distmesh.cpp meshers/mesher_common.cpp
  PUBLIC fdaqc_framework
  PRIVATE CGAL::CGAL)

fdaqc_add_plugin_target(fdaqc_plugin_lbs_cholmod
  SOURCES beltrami/lbs_cholmod.cpp
  PUBLIC fdaqc_framework
  PRIVATE fdaqc_cholmod)

set(FDAQC_PLUGIN_TARGETS fdaqc_plugin_meshers fdaqc_plugin_lbs_cholmod)
if(Ceres_FOUND)
  fdaqc_add_plugin_target(fdaqc_plugin_ceres_continuous
    SOURCES registrars/ceres_continuous.cpp
    PUBLIC fdaqc_framework
    PRIVATE Ceres::ceres)
  list(APPEND FDAQC_PLUGIN_TARGETS fdaqc_plugin_ceres_continuous)
else()
  fdaqc_plugin_switched_off(registrars/ceres_continuous.cpp)
endif()

# The plugins without a library of their own and register_builtin.cpp; fdaqc_plugins is what
# the CLI, benchmarks and tests link.
fdaqc_add_plugin_target(fdaqc_plugins
  SOURCES ${FDAQC_PLUGIN_SOURCES}
  PUBLIC fdaqc_framework Eigen3::Eigen ${FDAQC_PLUGIN_TARGETS})
if(Ceres_FOUND)
  target_compile_definitions(fdaqc_plugins PRIVATE FDAQC_HAVE_CERES=1)
endif()
