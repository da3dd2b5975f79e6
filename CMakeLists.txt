cmake_minimum_required(VERSION 3.22)
project(awefarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the GoogleTest suite" ON)
option(BUILD_BENCHMARKS "Build the benchmarks in bench/" ON)
option(AWEFARM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AWEFARM_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; implies coverage instrumentation)" OFF)

# Sanitizers and fuzzing instrument the whole library (a separate build directory:
# scripts/sanitize.sh). -fsanitize=fuzzer-no-link adds libFuzzer's coverage hooks to every object;
# only the fuzz targets link libFuzzer's main.
if(AWEFARM_SANITIZE OR AWEFARM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AWEFARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AWEFARM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(AwefarmHelpers)
include(GNUInstallDirs)

# --- dependencies: Debian packages only (scripts/setup.sh installs them) ---
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)

set(AWEFARM_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# --- Python package `awefarm` (python/, docs/python.md): on when pybind11 is found ---
# Debian's python3-dev/-numpy/-pytest belong to /usr/bin/python3, which is used even when
# another python3 (e.g. pyenv) comes first on PATH; -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(_awefarm_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(_awefarm_python_default ON)
endif()
option(AWEFARM_PYTHON "Build the Python package awefarm (pybind11)" ${_awefarm_python_default})
if(AWEFARM_PYTHON AND NOT _awefarm_python_default)
  message(FATAL_ERROR "AWEFARM_PYTHON needs pybind11 and Python 3 with its development files and "
                      "numpy (Debian: pybind11-dev python3-dev python3-numpy)")
endif()
message(STATUS "awefarm Python package: ${AWEFARM_PYTHON} (${Python3_EXECUTABLE})")
if(AWEFARM_PYTHON)
  # The layers' static libraries are linked into the extension module (a shared object).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# --- the library: one static library per layer, data flows one way ---
# core -> ad -> physics -> model -> {ocp, sim} -> solver -> study -> io -> {plot, runs} ->
# drivers. physics (plain templates
# on double or ad::Var) and ad are independent; model uses both. sim (IDAS simulation of the
# model's DAE) is a sibling of ocp: of the layers above, only study uses it (the IDAS
# verification of an optimum). A layer links only what its sources include.
awefarm_add_layer(core PUBLIC_LIBS Eigen3::Eigen fmt::fmt Threads::Threads)
awefarm_add_layer(ad DEPS core)
awefarm_add_layer(physics DEPS core)
awefarm_add_layer(model DEPS ad physics)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS idas sunlinsoldense sunmatrixdense nvecserial)
awefarm_add_layer(sim DEPS model PRIVATE_LIBS SUNDIALS::idas SUNDIALS::sunlinsoldense
                  SUNDIALS::sunmatrixdense SUNDIALS::nvecserial)
awefarm_add_layer(ocp DEPS model)
awefarm_add_layer(solver DEPS ocp PRIVATE_LIBS PkgConfig::IPOPT)
awefarm_add_layer(study DEPS solver sim)  # sim: the IDAS verification of an optimum
# Above study, four layers (docs/runs.md, CONTRIBUTING.md "Layers"): io reads and writes files
# (scenarios, aircraft files, JSON/CSV results; no rendering, no processes); plot draws the
# figures and the report (the only PLplot link); runs starts and watches child processes (the run
# engine and its backends); drivers are the workflows (table, pareto, powercurve, study, and
# solve-one-orbit-to-a-folder) that the CLI and the Python package call.
awefarm_add_layer(io DEPS study sim model physics core PUBLIC_LIBS nlohmann_json::nlohmann_json
                  PRIVATE_LIBS PkgConfig::TOMLPLUSPLUS)
awefarm_add_layer(plot DEPS io study model core PRIVATE_LIBS PkgConfig::PLPLOT)
awefarm_add_layer(runs DEPS io core PUBLIC_LIBS nlohmann_json::nlohmann_json)
awefarm_add_layer(drivers DEPS runs plot io study model core)

# --- the results page of `awefarm report` (docs/figures.md, "The results page") ---
# Its own script and style (src/plot/report.js, report.css) are compiled into the library; the
# drawing library plotly.js (npm package plotly.js-dist-min, pinned in package.json and
# package-lock.json, installed by scripts/setup.sh with npm ci into node_modules/) is read when a
# page is written and inlined into it, from the path found here or, installed, from
# share/awefarm/ beside the binary.
set(_page_assets ${CMAKE_CURRENT_SOURCE_DIR}/src/plot/report.js
                 ${CMAKE_CURRENT_SOURCE_DIR}/src/plot/report.css)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_page_assets})
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/src/plot/report.js AWEFARM_REPORT_JS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/src/plot/report.css AWEFARM_REPORT_CSS)
configure_file(cmake/report_assets.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.hpp
               @ONLY)
target_include_directories(awefarm_plot PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_file(AWEFARM_PLOTLY_JS plotly.min.js
          PATHS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/plotly.js-dist-min NO_DEFAULT_PATH)
if(AWEFARM_PLOTLY_JS)
  target_compile_definitions(awefarm_plot PRIVATE AWEFARM_PLOTLY_JS="${AWEFARM_PLOTLY_JS}")
  install(FILES ${AWEFARM_PLOTLY_JS} DESTINATION ${CMAKE_INSTALL_DATADIR}/awefarm)
else()
  message(WARNING "plotly.min.js not found: run scripts/setup.sh (npm ci) and re-run cmake; "
                  "awefarm report needs it")
endif()

# Opt-in for executables that run IPOPT solves on several threads: awefarm::mumps_serialised
# defines MUMPS's C entry point dmumps_c for the whole process and forwards every call to the real
# MUMPS under one mutex, so concurrent solves only wait for each other's linear algebra (and the
# adapter counts factorisations and solves). Without it, solver::solve() serialises whole IPOPT
# runs. Linked by the CLI, the benchmarks and the tests that exercise it (docs/solver.md "Threads").
add_library(awefarm_mumps_serialised OBJECT src/mumps_serialised/dmumps_c.cpp)
target_link_libraries(awefarm_mumps_serialised PUBLIC awefarm_solver)
target_include_directories(awefarm_mumps_serialised PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(awefarm_mumps_serialised PRIVATE -Wall -Wextra -Wpedantic)
add_library(awefarm::mumps_serialised ALIAS awefarm_mumps_serialised)

# A linear solver of the project behind HSL's MA27 interface (docs/solver.md, "A linear solver of
# our own behind MA27"): a shared library that IPOPT's HSL loader opens by path
# (solver.hsl_library); nothing links it.
find_package(LAPACK REQUIRED)
add_library(awefarm_ma27 SHARED src/kkt_ma27/ma27.cpp)
target_link_libraries(awefarm_ma27 PRIVATE LAPACK::LAPACK)
target_include_directories(awefarm_ma27 PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(awefarm_ma27 PRIVATE -Wall -Wextra -Wpedantic)

# Point evaluations of the transcription run in parallel (OpenMP, part of GCC).
target_link_libraries(awefarm_ocp PUBLIC OpenMP::OpenMP_CXX)

add_library(awefarm INTERFACE)
target_link_libraries(awefarm INTERFACE awefarm_drivers)
add_library(awefarm::awefarm ALIAS awefarm)

# --- the installed package: `cmake --install build --prefix P` gives find_package(awefarm) with
# the target awefarm::awefarm (every layer; its headers under P/include/awefarm, the static
# libraries under P/lib). tests/consumer/ is a project that uses it (ctest: install_consumer).
get_property(_awefarm_layers GLOBAL PROPERTY AWEFARM_LAYERS)
install(TARGETS ${_awefarm_layers} awefarm EXPORT awefarmTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/awefarm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(AWEFARM_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/awefarm)
install(EXPORT awefarmTargets NAMESPACE awefarm:: DESTINATION ${AWEFARM_CMAKE_INSTALL_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/awefarmConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/awefarmConfig.cmake
                              INSTALL_DESTINATION ${AWEFARM_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/awefarmConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/awefarmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/awefarmConfigVersion.cmake
        DESTINATION ${AWEFARM_CMAKE_INSTALL_DIR})

add_subdirectory(apps/awefarm)

# --- the run engine's MPI backend (docs/runs.md "Backends"): optional, on when Open MPI is found
# (Debian libopenmpi-dev). Only the launcher awefarm-mpi links MPI; the awefarm binary never does
# (IPOPT's sequential MUMPS exports MPI stub symbols that clash with Open MPI's).
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, no C++ bindings library
find_package(MPI COMPONENTS CXX)
# Off in the sanitizer/fuzz build (Open MPI's own allocations are no finding of ours).
set(_awefarm_mpi_default ${MPI_CXX_FOUND})
if(AWEFARM_SANITIZE OR AWEFARM_FUZZ)
  set(_awefarm_mpi_default OFF)
endif()
option(AWEFARM_MPI "Build awefarm-mpi, the MPI backend of table/pareto/study --mpi"
       ${_awefarm_mpi_default})
if(AWEFARM_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "AWEFARM_MPI needs MPI (Debian: libopenmpi-dev openmpi-bin)")
endif()
find_program(AWEFARM_MPIEXEC NAMES mpirun mpiexec)
message(STATUS "awefarm MPI backend (awefarm-mpi): ${AWEFARM_MPI} (${AWEFARM_MPIEXEC})")
if(AWEFARM_MPI)
  add_subdirectory(apps/awefarm_mpi)
endif()

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AWEFARM_PYTHON)
  add_subdirectory(python)  # the module, its install rules and (with BUILD_TESTING) pytest
endif()
if(BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(AWEFARM_FUZZ)
  add_subdirectory(fuzz)
endif()
