# One CMake target per framework module, and the declared module graph that
# scripts/check_modules.sh checks the #include lines against (docs/dependencies.md).
#
#   fdaqc_add_module(NAME [INTERFACE] SOURCES a.cpp ... PUBLIC dep ... PRIVATE dep ...)
#
# makes the library fdaqc_NAME from framework/src/NAME/ (an explicit source list; INTERFACE:
# header-only) with framework/include as its include root. A dependency is either a module
# declared before (by its short name: core, curve, ...) or an imported target (Eigen3::Eigen).
# Because a module can only name modules declared before it, the target graph has no cycle by
# construction; the check script proves the same of the #include lines. PUBLIC is for what the
# module's public headers (framework/include/fdaqc/NAME/) include, PRIVATE for what only its
# sources (framework/src/NAME/) include.
#
#   fdaqc_add_plugin_target(TARGET SOURCES a.cpp ... PUBLIC dep ... PRIVATE dep ...)
#
# declares a plugin library (plugins/) to the same graph, so its external dependencies are
# checked too. fdaqc_header_owner(REGEX TARGET) says which target an external header belongs to
# (`^Eigen/` -> Eigen3::Eigen); the check uses it to find undeclared or unused dependencies.
# fdaqc_write_module_graph(FILE) writes everything declared (one fact per line).

set_property(GLOBAL PROPERTY FDAQC_MODULE_GRAPH "")
set_property(GLOBAL PROPERTY FDAQC_MODULES "")
set_property(GLOBAL PROPERTY FDAQC_EXPORTED_TARGETS "")

function(_fdaqc_graph_line line)
  set_property(GLOBAL APPEND PROPERTY FDAQC_MODULE_GRAPH "${line}")
endfunction()

function(fdaqc_header_owner regex target)
  _fdaqc_graph_line("header ${regex} ${target}")
endfunction()

# Records the dependencies of `unit`; module names become fdaqc_<name> targets.
function(_fdaqc_link unit target scope kind)
  get_property(modules GLOBAL PROPERTY FDAQC_MODULES)
  set(resolved "")
  foreach(dep IN LISTS ARGN)
    if(dep IN_LIST modules)
      list(APPEND resolved fdaqc_${dep})
      _fdaqc_graph_line("dep ${unit} ${scope} module ${dep}")
    elseif(TARGET ${dep})
      list(APPEND resolved ${dep})
      _fdaqc_graph_line("dep ${unit} ${scope} external ${dep}")
    else()
      message(FATAL_ERROR "${unit}: '${dep}' is neither a module declared before it nor a "
                          "target (modules so far: ${modules})")
    endif()
  endforeach()
  if(resolved)
    if(kind STREQUAL "INTERFACE")
      target_link_libraries(${target} INTERFACE ${resolved})
    else()
      target_link_libraries(${target} ${scope} ${resolved})
    endif()
  endif()
endfunction()

function(fdaqc_add_module name)
  cmake_parse_arguments(M "INTERFACE" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target fdaqc_${name})
  set(src_dir ${PROJECT_SOURCE_DIR}/framework/src/${name})
  set(include_dir ${PROJECT_SOURCE_DIR}/framework/include)
  if(M_INTERFACE)
    if(M_SOURCES OR M_PRIVATE)
      message(FATAL_ERROR "module ${name}: an INTERFACE (header-only) module has no sources and "
                          "no PRIVATE dependencies")
    endif()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${include_dir}>
                                                   $<INSTALL_INTERFACE:include>)
    set(kind INTERFACE)
  else()
    list(TRANSFORM M_SOURCES PREPEND ${src_dir}/)
    add_library(${target} STATIC ${M_SOURCES})
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${include_dir}>
                                                $<INSTALL_INTERFACE:include>)
    # Position-independent, so the libraries also link into shared objects: the Python module
    # (python/) and consumers of the installed package that build shared libraries.
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    set(kind STATIC)
  endif()
  add_library(fdaqc::${name} ALIAS ${target})
  # Installed as fdaqc::<name> (cmake/fdaqcConfig.cmake.in).
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY FDAQC_EXPORTED_TARGETS ${target})
  _fdaqc_graph_line("unit ${name} module")
  _fdaqc_link(${name} ${target} PUBLIC ${kind} ${M_PUBLIC})
  _fdaqc_link(${name} ${target} PRIVATE ${kind} ${M_PRIVATE})
  foreach(src IN LISTS M_SOURCES)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${src})
    _fdaqc_graph_line("file ${name} private ${rel}")
  endforeach()
  file(GLOB private_headers RELATIVE ${PROJECT_SOURCE_DIR} ${src_dir}/*.h)
  foreach(rel IN LISTS private_headers)
    _fdaqc_graph_line("file ${name} private ${rel}")
  endforeach()
  file(GLOB public_headers RELATIVE ${PROJECT_SOURCE_DIR} ${include_dir}/fdaqc/${name}/*.h)
  foreach(rel IN LISTS public_headers)
    _fdaqc_graph_line("file ${name} public ${rel}")
  endforeach()
  set_property(GLOBAL APPEND PROPERTY FDAQC_MODULES ${name})
endfunction()

function(fdaqc_add_plugin_target target)
  cmake_parse_arguments(P "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(sources "")
  foreach(src IN LISTS P_SOURCES)
    if(NOT IS_ABSOLUTE ${src})
      set(src ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endif()
    list(APPEND sources ${src})
  endforeach()
  set(P_SOURCES ${sources})
  add_library(${target} STATIC ${P_SOURCES})
  # Plugin headers are included as "plugins/..."; installed under include/fdaqc/plugins/.
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:include/fdaqc>)
  string(REGEX REPLACE "^fdaqc_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON
                                             EXPORT_NAME ${export_name})
  set_property(GLOBAL APPEND PROPERTY FDAQC_EXPORTED_TARGETS ${target})
  _fdaqc_graph_line("unit ${target} plugin")
  _fdaqc_link(${target} ${target} PUBLIC STATIC ${P_PUBLIC})
  _fdaqc_link(${target} ${target} PRIVATE STATIC ${P_PRIVATE})
  foreach(src IN LISTS P_SOURCES)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${src})
    _fdaqc_graph_line("file ${target} private ${rel}")
    # A plugin's header (same stem) is included by register_builtin.cpp: public.
    string(REGEX REPLACE "\\.cpp$" ".h" header ${src})
    if(EXISTS ${header})
      file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${header})
      _fdaqc_graph_line("file ${target} public ${rel}")
    endif()
  endforeach()
endfunction()

# Sources of a plugin switched off for a missing optional library (not built, not checked).
function(fdaqc_plugin_switched_off)
  foreach(src IN LISTS ARGN)
    if(NOT IS_ABSOLUTE ${src})
      set(src ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endif()
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${src})
    _fdaqc_graph_line("off ${rel}")
  endforeach()
endfunction()

function(fdaqc_write_module_graph file)
  get_property(lines GLOBAL PROPERTY FDAQC_MODULE_GRAPH)
  string(CONCAT text "# Declared module graph of fdaqc (cmake/FdaqcModules.cmake); checked by\n"
                     "# scripts/check_modules.sh against the #include lines of the sources.\n"
                     "root ${PROJECT_SOURCE_DIR}\n")
  foreach(line IN LISTS lines)
    string(APPEND text "${line}\n")
  endforeach()
  file(WRITE ${file}.tmp "${text}")
  file(COPY_FILE ${file}.tmp ${file} ONLY_IF_DIFFERENT)
  file(REMOVE ${file}.tmp)
endfunction()
