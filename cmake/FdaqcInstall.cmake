# Install rules and the CMake package (docs/python.md, "Installing"): `cmake --install` puts
#   bin/fdaqc                                  the command line               (component Runtime)
#   include/fdaqc/**, include/fdaqc/plugins/register_builtin.h               (Development)
#   lib/libfdaqc_*.a                           one static library per module and plugin target
#   lib/cmake/fdaqc/fdaqcConfig.cmake, ...     find_package(fdaqc): imported targets fdaqc::core,
#                                              ..., fdaqc::pipeline, fdaqc::plugins (everything)
#   lib/pkgconfig/fdaqc.pc                     the same for pkg-config
#   lib/python3.X/dist-packages/fdaqc/         the Python package (python/CMakeLists.txt)
# The libraries are position-independent (cmake/FdaqcModules.cmake), so consumers may link them
# into shared objects too.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS fdaqc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/framework/include/fdaqc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT Development
        FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_SOURCE_DIR}/plugins/register_builtin.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdaqc/plugins COMPONENT Development)

# Everything the exported libraries link: the modules, the plugin targets, the aggregate
# fdaqc_framework and the two INTERFACE wrappers of libraries without a CMake package.
get_property(FDAQC_EXPORTED GLOBAL PROPERTY FDAQC_EXPORTED_TARGETS)
set_target_properties(fdaqc_framework PROPERTIES EXPORT_NAME framework)
set_target_properties(fdaqc_opencv PROPERTIES EXPORT_NAME opencv)
set_target_properties(fdaqc_cholmod PROPERTIES EXPORT_NAME cholmod)
install(TARGETS ${FDAQC_EXPORTED} fdaqc_framework fdaqc_opencv fdaqc_cholmod
        EXPORT fdaqcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(FDAQC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fdaqc)
install(EXPORT fdaqcTargets NAMESPACE fdaqc:: DESTINATION ${FDAQC_CMAKE_DIR}
        COMPONENT Development)

set(FDAQC_WITH_CERES ${Ceres_FOUND})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fdaqcConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/fdaqcConfig.cmake
                              INSTALL_DESTINATION ${FDAQC_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/fdaqcConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/fdaqcConfig.cmake ${CMAKE_BINARY_DIR}/fdaqcConfigVersion.cmake
        DESTINATION ${FDAQC_CMAKE_DIR} COMPONENT Development)

# pkg-config: the static libraries in link order (plugins first, then the modules from the top
# of the graph down), then what they link: the libraries with a .pc file as Requires (public,
# since a static library needs them at the consumer's link), the others by path or name.
set(FDAQC_PC_LIBS " -lfdaqc_plugins")  # register_builtin.cpp, which names every plugin
foreach(target IN LISTS FDAQC_EXPORTED)
  if(target MATCHES "^fdaqc_plugin_")
    string(APPEND FDAQC_PC_LIBS " -l${target}")
  endif()
endforeach()
get_property(FDAQC_PC_MODULES GLOBAL PROPERTY FDAQC_MODULES)
list(REVERSE FDAQC_PC_MODULES)
foreach(name IN LISTS FDAQC_PC_MODULES)
  get_target_property(type fdaqc_${name} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    string(APPEND FDAQC_PC_LIBS " -lfdaqc_${name}")
  endif()
endforeach()
set(FDAQC_PC_PRIVATE_LIBS "")
foreach(lib IN LISTS CHOLMOD_LIBRARY SUITESPARSE_CONFIG_LIBRARY OPENCV_LIBRARIES)
  string(APPEND FDAQC_PC_PRIVATE_LIBS " ${lib}")
endforeach()
if(Ceres_FOUND)
  string(APPEND FDAQC_PC_PRIVATE_LIBS " -lceres")
endif()
# CGAL is header-only; its number types use GMP and MPFR.
string(APPEND FDAQC_PC_PRIVATE_LIBS " -lgmp -lmpfr -pthread")
set(FDAQC_PC_CFLAGS "-I\${includedir} -I\${includedir}/fdaqc -I${CHOLMOD_INCLUDE_DIR} -I${OPENCV_INCLUDE_DIR}")
# The prefix relative to the .pc file, so the file stays right for any `cmake --install --prefix`.
string(REGEX MATCHALL "[^/]+" FDAQC_PC_PARTS "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
set(FDAQC_PC_UP "")
foreach(part IN LISTS FDAQC_PC_PARTS)
  string(APPEND FDAQC_PC_UP "../")
endforeach()
string(REGEX REPLACE "/$" "" FDAQC_PC_UP "${FDAQC_PC_UP}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/fdaqc.pc.in ${CMAKE_BINARY_DIR}/fdaqc.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/fdaqc.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT Development)
