# The Python package `fdaqc` (docs/python.md): python/fdaqc/*.py and the compiled core _fdaqc
# (pybind11), built for Debian's /usr/bin/python3. The build tree holds a usable package in
# build/<kind>/python (PYTHONPATH=build/release/python); `cmake --install` puts it into the
# prefix's dist-packages folder, where Debian's python3 finds it for /usr/local.
set(FDAQC_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH
    "Python interpreter the fdaqc module is built for (Debian's python3)")
set(Python_EXECUTABLE ${FDAQC_PYTHON_EXECUTABLE})
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module fdaqc not built: needs python3-dev and pybind11-dev "
                 "(scripts/install-deps.sh) for ${FDAQC_PYTHON_EXECUTABLE}")
  set(FDAQC_HAVE_PYTHON OFF PARENT_SCOPE)
  return()
endif()
set(FDAQC_HAVE_PYTHON ON PARENT_SCOPE)

set(FDAQC_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fdaqc)
# NO_EXTRAS: no link-time optimisation of the whole module (slow links on small machines).
pybind11_add_module(fdaqc_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(fdaqc_python PROPERTIES OUTPUT_NAME _fdaqc CXX_VISIBILITY_PRESET hidden
                                              LIBRARY_OUTPUT_DIRECTORY ${FDAQC_PYTHON_PACKAGE_DIR})
target_link_libraries(fdaqc_python PRIVATE fdaqc_plugins nlohmann_json::nlohmann_json)
target_compile_definitions(fdaqc_python PRIVATE FDAQC_VERSION="${PROJECT_VERSION}")

# The pure-Python part, copied next to the compiled core at build time.
file(GLOB FDAQC_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fdaqc/*.py)
set(copied "")
foreach(src IN LISTS FDAQC_PYTHON_SOURCES)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${FDAQC_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src}
                             ${FDAQC_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${src})
  list(APPEND copied ${FDAQC_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(fdaqc_python_sources ALL DEPENDS ${copied})
add_dependencies(fdaqc_python fdaqc_python_sources)

# Debian's python3 searches <prefix>/lib/python3.X/dist-packages for /usr/local.
set(FDAQC_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages" CACHE STRING
    "Folder under the install prefix that receives the Python package fdaqc")
install(TARGETS fdaqc_python LIBRARY DESTINATION ${FDAQC_PYTHON_INSTALL_DIR}/fdaqc
        COMPONENT python)
install(FILES ${FDAQC_PYTHON_SOURCES} DESTINATION ${FDAQC_PYTHON_INSTALL_DIR}/fdaqc
        COMPONENT python)
