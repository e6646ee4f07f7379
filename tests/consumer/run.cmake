# ctest install_consumer: installs this build into a fresh prefix inside the build tree, then
# builds tests/consumer against it twice — with find_package(fdaqc) and with pkg-config — and
# runs both, and the installed `fdaqc --help`.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... [-DLAUNCHER=ccache] -P run.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " line "${ARGN}")
    message(FATAL_ERROR "install_consumer: failed (${rc}): ${line}")
  endif()
endfunction()

set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
foreach(component Development Runtime)
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --component ${component})
endforeach()
run(${prefix}/bin/fdaqc --help)

set(source "${SOURCE_DIR}/data/kew_leaves/manifest.csv#Acer_Palmatum_27")
set(target "${SOURCE_DIR}/data/kew_leaves/manifest.csv#Acer_Palmatum_118")
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()

# 1. find_package(fdaqc) with only the install prefix known.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK}/cmake-build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} ${launcher})
run(${CMAKE_COMMAND} --build ${WORK}/cmake-build)
run(${WORK}/cmake-build/fdaqc_consumer ${source} ${target})

# 2. pkg-config: `c++ main.cpp $(pkg-config --cflags --libs fdaqc)`.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs fdaqc OUTPUT_VARIABLE flags
                RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install_consumer: pkg-config --cflags --libs fdaqc failed")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")
find_program(CXX NAMES c++ g++ REQUIRED)
run(${LAUNCHER} ${CXX} -O2 ${SOURCE_DIR}/tests/consumer/main.cpp -o ${WORK}/pkgconfig_consumer
    ${flags})
run(${WORK}/pkgconfig_consumer ${source} ${target})
message(STATUS "install_consumer: both consumers built against ${prefix} and passed")
