# Finds every dependency; all come from Debian 12 packages (scripts/install-deps.sh).
# Each imported target below is what the rest of the build links to; which module or plugin
# uses which is in docs/dependencies.md. fdaqc_header_owner() names the headers each target
# provides, for the module check (scripts/check_modules.sh).
find_package(Threads REQUIRED)
fdaqc_header_owner("^(thread|future)$" Threads::Threads)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
fdaqc_header_owner("^Eigen/" Eigen3::Eigen)
find_package(yaml-cpp REQUIRED)
fdaqc_header_owner("^yaml-cpp/" yaml-cpp)
find_package(OpenMesh REQUIRED)
fdaqc_header_owner("^OpenMesh/" OpenMeshCore)
find_package(CLI11 REQUIRED)
fdaqc_header_owner("^CLI/" CLI11::CLI11)
find_package(nlohmann_json REQUIRED)
fdaqc_header_owner("^nlohmann/" nlohmann_json::nlohmann_json)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
fdaqc_header_owner("^cairo" PkgConfig::CAIRO)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
fdaqc_header_owner("^png\\.h$" PkgConfig::PNG)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
fdaqc_header_owner("^fftw3\\.h$" PkgConfig::FFTW)

# MPI is optional: `mpirun -n P fdaqc analyze` spreads the pairs over the ranks of a job
# (framework module mpi, docs/scaling.md). FDAQC_WITH_MPI (default ON) uses it when found;
# without it fdaqc runs in one process and refuses to be started as several ranks.
option(FDAQC_WITH_MPI "Run the pairwise analysis across MPI ranks (Open MPI), when found" ON)
set(FDAQC_MPI_FOUND OFF)
if(FDAQC_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(FDAQC_MPI_FOUND ON)
    fdaqc_header_owner("^mpi\\.h$" MPI::MPI_CXX)
    message(STATUS "MPI found (MPI ${MPI_CXX_VERSION}): mpirun -n P fdaqc analyze")
  else()
    message(STATUS "MPI not found (Debian packages libopenmpi-dev, openmpi-bin): fdaqc runs "
                   "in one process only")
  endif()
else()
  message(STATUS "FDAQC_WITH_MPI=OFF: fdaqc runs in one process only")
endif()

# Ceres is optional: only the ceres_continuous registrar uses it, and that plugin switches
# itself off without it (plugins/CMakeLists.txt; `fdaqc plugins` then does not list it).
find_package(Ceres QUIET)
if(Ceres_FOUND)
  fdaqc_header_owner("^ceres/" Ceres::ceres)
else()
  message(STATUS "Ceres not found (Debian package libceres-dev): the ceres_continuous "
                 "registrar is not built")
endif()

# CGAL is required: both meshers (distmesh and cgal_delaunay, the default is distmesh) need its
# constrained Delaunay triangulation, so a build without it could not mesh at all.
find_package(CGAL QUIET)
if(NOT CGAL_FOUND)
  message(FATAL_ERROR "CGAL not found. Both meshers (distmesh, cgal_delaunay) need its "
                      "constrained Delaunay triangulation. Install the Debian package "
                      "libcgal-dev (scripts/install-deps.sh installs every dependency).")
endif()
fdaqc_header_owner("^CGAL/" CGAL::CGAL)

# SuiteSparse 5.12 ships no CMake config for CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(fdaqc_cholmod INTERFACE)
target_include_directories(fdaqc_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(fdaqc_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
fdaqc_header_owner("^cholmod" fdaqc_cholmod)

# OpenCV: the split -dev packages (imgproc, imgcodecs) ship no OpenCVConfig.cmake.
find_path(OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(component core imgproc imgcodecs)
  find_library(OPENCV_${component}_LIBRARY opencv_${component} REQUIRED)
  list(APPEND OPENCV_LIBRARIES ${OPENCV_${component}_LIBRARY})
endforeach()
add_library(fdaqc_opencv INTERFACE)
target_include_directories(fdaqc_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(fdaqc_opencv INTERFACE ${OPENCV_LIBRARIES})
fdaqc_header_owner("^opencv2/" fdaqc_opencv)

if(FDAQC_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  fdaqc_header_owner("^catch2/" Catch2::Catch2)
endif()
