# Finds every dependency; all come from Debian 12 packages (scripts/install-deps.sh).
# Each imported target below is what the rest of the build links to.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)

# SuiteSparse 5.12 ships no CMake config for CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(fdaqc_cholmod INTERFACE)
target_include_directories(fdaqc_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(fdaqc_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})

# OpenCV: the split -dev packages (imgproc, imgcodecs) ship no OpenCVConfig.cmake.
find_path(OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(component core imgproc imgcodecs)
  find_library(OPENCV_${component}_LIBRARY opencv_${component} REQUIRED)
  list(APPEND OPENCV_LIBRARIES ${OPENCV_${component}_LIBRARY})
endforeach()
add_library(fdaqc_opencv INTERFACE)
target_include_directories(fdaqc_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(fdaqc_opencv INTERFACE ${OPENCV_LIBRARIES})

# CGAL is optional: the cgal mesher switches itself off without it.
find_package(CGAL QUIET)

if(FDAQC_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
endif()
