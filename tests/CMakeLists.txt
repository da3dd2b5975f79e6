include(GoogleTest)
# Every tests/<layer>/*_test.cpp becomes its own executable linked to awefarm_<layer>.
file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Files with full orbit solves that take tens of seconds get the ctest label `slow`. CI
# (scripts/test.sh) still runs everything; locally `ctest -LE slow` skips them, `ctest -L slow`
# runs only them. Add a file here when one of its tests takes more than ~20 s.
# Measured (ctest -j2, 2 shared cores): cli_table 169 s, paper_cases 129 s, orbit 104 + 69 s,
# cli_pareto 100 s, cli_powercurve_sweep 131 s (82 + 49, load 3-4), dynamics 85 s (an IDAS run of the dual kite), cli_solve 22 s,
# tracking_fallback 19 s (six small AP2 solves; under load).
set(_slow_tests
    apps/cli_envelope_test.cpp
    apps/cli_mpi_study_test.cpp
    apps/cli_nkites_test.cpp
    apps/cli_pareto_test.cpp
    apps/cli_powercurve_test.cpp
    apps/cli_powercurve_sweep_test.cpp
    apps/cli_report_page_test.cpp
    apps/cli_solve_test.cpp
    apps/cli_table_test.cpp
    model/dynamics_test.cpp
    study/orbit_test.cpp
    study/paper_cases_test.cpp
    study/tracking_fallback_test.cpp)
# The unit tier (every test executable but the CLI end-to-end tests of apps/ and the slow ones)
# is listed in <build>/unit_test_targets.txt, one target a line: the sanitizer stage
# (scripts/sanitize.sh) builds and runs exactly these.
set(_unit_targets)
foreach(_t IN LISTS _tests)
  file(RELATIVE_PATH _rel ${CMAKE_CURRENT_SOURCE_DIR} ${_t})
  if(_rel IN_LIST _slow_tests)
    awefarm_add_test(${_t} LABELS slow)
  else()
    awefarm_add_test(${_t})
    if(NOT _rel MATCHES "^apps/")
      get_filename_component(_stem ${_t} NAME_WE)
      get_filename_component(_dir ${_rel} DIRECTORY)
      list(APPEND _unit_targets ${_dir}_${_stem})
    endif()
  endif()
endforeach()

# Tests that use a layer beside their own link it explicitly (a layer links only what its own
# sources include): the AD checks of the physics templates, the IDAS re-integration of a
# solved orbit, and the io tests that draw.
target_link_libraries(physics_derivatives_test PRIVATE awefarm_ad)
target_link_libraries(study_orbit_test PRIVATE awefarm_sim)
# The two-kite "multi" unit against "dual" compares the NLPs study::solve_orbit builds
# (src/study/orbit_build.hpp, internal to the study layer).
target_include_directories(study_multi_two_kites_test PRIVATE ${PROJECT_SOURCE_DIR}/src/study)
# io tests that draw: a figure written atomically, the orbit figure of a synthetic solution.
target_link_libraries(io_atomic_file_test PRIVATE awefarm_plot)
target_link_libraries(io_orbit_scenario_test PRIVATE awefarm_plot)

# The MUMPS serialisation test once more, with the opt-in awefarm::mumps_serialised
# (docs/solver.md "Threads"); the plain build above checks the default path.
awefarm_add_test(${CMAKE_CURRENT_SOURCE_DIR}/solver/mumps_serialisation_test.cpp LAYER solver
                 NAME solver_mumps_serialisation_optin_test)
target_link_libraries(solver_mumps_serialisation_optin_test PRIVATE awefarm::mumps_serialised)
target_compile_definitions(solver_mumps_serialisation_optin_test PRIVATE
                           AWEFARM_EXPECT_MUMPS_SERIALISED=1)
list(APPEND _unit_targets solver_mumps_serialisation_optin_test)
# The HSL path of the adapter through the project's own MA27 library (src/kkt_ma27).
add_dependencies(solver_hsl_ma27_test awefarm_ma27)
target_include_directories(solver_hsl_ma27_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(solver_hsl_ma27_test PRIVATE
                           AWEFARM_MA27_LIBRARY="$<TARGET_FILE:awefarm_ma27>")
list(JOIN _unit_targets "\n" _unit_lines)
file(WRITE ${CMAKE_BINARY_DIR}/unit_test_targets.txt "${_unit_lines}\n")

# The report's rendering test drives headless Chromium (scripts/setup.sh installs it) and reads
# PNGs with libpng.
find_program(AWEFARM_CHROMIUM NAMES chromium chromium-browser)
find_package(PNG REQUIRED)
# The results page's test (tests/apps/cli_report_page_test.cpp) loads every kind of page in it.
foreach(_t plot_report_render_test apps_cli_report_page_test)
  if(TARGET ${_t})
    target_link_libraries(${_t} PRIVATE PNG::PNG)
    target_compile_definitions(${_t} PRIVATE
                               AWEFARM_CHROMIUM="$<$<BOOL:${AWEFARM_CHROMIUM}>:${AWEFARM_CHROMIUM}>")
  endif()
endforeach()

# The MPI backend (docs/runs.md "Backends"): its tests run awefarm-mpi under mpirun; without the
# feature they skip.
if(AWEFARM_MPI)
  foreach(_t runs_mpi_backend_test apps_cli_mpi_test apps_cli_mpi_study_test)
    if(TARGET ${_t})
      add_dependencies(${_t} awefarm_mpi)
      target_compile_definitions(${_t} PRIVATE AWEFARM_MPI_LAUNCHER="$<TARGET_FILE:awefarm_mpi>"
                                               AWEFARM_MPIEXEC="${AWEFARM_MPIEXEC}")
    endif()
  endforeach()
endif()

# The docs point at things that exist (tests/docs/check_docs.py): every `file:function` of
# docs/equations.md names a file and a definition in it; every Markdown link and #anchor of
# README.md, CONTRIBUTING.md and docs/ resolves; every docs file named anywhere exists; every
# reason the report gives for a Table I number names a bullet of docs/paper.md.
if(Python3_Interpreter_FOUND OR EXISTS "${Python3_EXECUTABLE}")
  set(_check_docs ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py)
  add_test(NAME docs_equations_index
           COMMAND ${Python3_EXECUTABLE} ${_check_docs} equations ${PROJECT_SOURCE_DIR})
  add_test(NAME docs_links COMMAND ${Python3_EXECUTABLE} ${_check_docs} links ${PROJECT_SOURCE_DIR})
endif()

# The installed package: `cmake --install` into a staging prefix, then a project outside the tree
# (tests/consumer/) found with find_package(awefarm), built and run against it.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/install_consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS packaging)
