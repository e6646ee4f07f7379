# The framework: one library per module (cmake/FdaqcModules.cmake), each with an explicit
# source list and only the dependencies it uses. It knows no plugin. Modules are declared from
# the bottom up, and a module can only name modules declared above it, so the graph has no
# cycle; `scripts/check_modules.sh` (ctest -R module_graph) checks every #include against it.
# Layers (docs/dependencies.md):
#   core -> curve, mesh, io, viz -> interfaces -> qc, analysis, config -> morph, registry
#   -> pipeline -> mpi, template
# `interfaces` and `registry` are header-only (INTERFACE) libraries.

fdaqc_add_module(core
  SOURCES atomic_file.cpp closed_curve.cpp file_names.cpp landmarks.cpp options.cpp record_io.cpp
          status.cpp text.cpp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

fdaqc_add_module(curve
  SOURCES dp.cpp dp_registration.cpp fft.cpp registration_result.cpp resample.cpp rigid.cpp
          srvf.cpp warp.cpp boundary_landmarks.cpp registration_inverse.cpp
  PUBLIC core Eigen3::Eigen
  PRIVATE PkgConfig::FFTW)

fdaqc_add_module(mesh
  SOURCES geometry.cpp openmesh_adapter.cpp primitives.cpp
  PUBLIC core Eigen3::Eigen OpenMeshCore)

fdaqc_add_module(io
  SOURCES csv.cpp dataset.cpp efd.cpp identifly.cpp image.cpp image_outline.cpp io_util.cpp
          landmark_csv.cpp outline_csv.cpp tps.cpp validation.cpp
  PUBLIC core Eigen3::Eigen
  PRIVATE fdaqc_opencv PkgConfig::PNG)

fdaqc_add_module(viz
  SOURCES color.cpp figure.cpp figure_categories.cpp figure_draw.cpp figure_items.cpp
          figure_layout.cpp figure_panel.cpp figure_svg.cpp ticks.cpp
  PUBLIC core Eigen3::Eigen
  PRIVATE PkgConfig::CAIRO)

fdaqc_add_module(interfaces INTERFACE
  PUBLIC core curve mesh Eigen3::Eigen)

fdaqc_add_module(qc
  SOURCES beltrami.cpp beltrami_updates.cpp lbs.cpp lbs_systems.cpp overlap_correction.cpp
          untangle.cpp feasibility.cpp
  PUBLIC core interfaces mesh Eigen3::Eigen)

fdaqc_add_module(analysis
  SOURCES beta_sweep.cpp communities.cpp kernel.cpp matrices.cpp mds.cpp permanova.cpp
          scores.cpp spectral.cpp
  PUBLIC interfaces Eigen3::Eigen
  PRIVATE core Threads::Threads)

fdaqc_add_module(config
  SOURCES run_config.cpp yaml_fields.cpp
  PUBLIC core io yaml-cpp)

fdaqc_add_module(morph
  SOURCES boundary_path.cpp morph.cpp
  PUBLIC core curve interfaces Eigen3::Eigen
  PRIVATE mesh qc)

fdaqc_add_module(registry INTERFACE
  PUBLIC config core interfaces yaml-cpp)

# Tasks and their run folders. cairo, libpng, FFTW and OpenCV only for the version strings of
# provenance.json (run_folder.cpp); the libraries themselves are used by viz, io and curve.
fdaqc_add_module(pipeline
  SOURCES ablation_columns.cpp ablation_config.cpp ablation_report.cpp ablation_run.cpp
          analyze.cpp cluster_stage.cpp figures.cpp fingerprint.cpp inspect.cpp map_pair.cpp map_task.cpp
          morph_pair.cpp morph_run.cpp pairwise.cpp progress.cpp resolve.cpp run_folder.cpp
          interrupt.cpp
  PUBLIC config core interfaces morph registry Eigen3::Eigen nlohmann_json::nlohmann_json
         yaml-cpp
  PRIVATE analysis curve io mesh qc viz Threads::Threads PkgConfig::CAIRO PkgConfig::FFTW
          PkgConfig::PNG fdaqc_opencv)
target_compile_definitions(fdaqc_pipeline PRIVATE FDAQC_VERSION="${PROJECT_VERSION}")
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE FDAQC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FDAQC_GIT_REVISION)
  set(FDAQC_GIT_REVISION "unknown")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/pipeline/run_folder.cpp PROPERTIES
  COMPILE_DEFINITIONS "FDAQC_GIT_REVISION=\"${FDAQC_GIT_REVISION}\"")

# The pairwise analysis across the ranks of an MPI job (docs/scaling.md). Without MPI
# (FDAQC_WITH_MPI=OFF or not found) the module keeps its interface and refuses to run as
# several ranks.
set(FDAQC_MPI_LINK "")
if(FDAQC_MPI_FOUND)
  set(FDAQC_MPI_LINK MPI::MPI_CXX)
endif()
fdaqc_add_module(mpi
  SOURCES engine.cpp
  PUBLIC config pipeline
  PRIVATE core io nlohmann_json::nlohmann_json Threads::Threads ${FDAQC_MPI_LINK})
if(FDAQC_MPI_FOUND)
  # The C API only: Open MPI's deprecated C++ bindings are not used (and warn under -Wextra).
  target_compile_definitions(fdaqc_mpi PRIVATE FDAQC_HAVE_MPI=1 OMPI_SKIP_MPICXX=1
                                               MPICH_SKIP_MPICXX=1)
endif()

# Template-based FDA-QC (docs/template.md): the elastic mean outline, one map per specimen from
# the template, the morphospace (PCA) and the `template` task.
fdaqc_add_module(template
  SOURCES karcher_mean.cpp morphospace.cpp template_maps.cpp template_run.cpp
  PUBLIC config core curve interfaces pipeline Eigen3::Eigen
  PRIVATE analysis io mesh morph viz nlohmann_json::nlohmann_json Threads::Threads)

# Everything at once, for plugins, the CLI, benchmarks and tests.
add_library(fdaqc_framework INTERFACE)
get_property(FDAQC_ALL_MODULES GLOBAL PROPERTY FDAQC_MODULES)
list(TRANSFORM FDAQC_ALL_MODULES PREPEND fdaqc_)
target_link_libraries(fdaqc_framework INTERFACE ${FDAQC_ALL_MODULES})
