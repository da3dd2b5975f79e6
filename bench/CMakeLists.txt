# Benchmarks: plain executables (std::chrono, median of repetitions).
add_executable(ad_bench ad_bench.cpp)
target_link_libraries(ad_bench PRIVATE awefarm_ad)
target_compile_options(ad_bench PRIVATE -Wall -Wextra -Wpedantic)

find_package(OpenMP REQUIRED)
add_executable(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE awefarm_model OpenMP::OpenMP_CXX)
target_compile_options(model_bench PRIVATE -Wall -Wextra -Wpedantic)

# IPOPT/MUMPS through the solver adapter on the test problems of tests/ocp (docs/solver.md).
add_executable(solver_bench solver_bench.cpp)
target_link_libraries(solver_bench PRIVATE awefarm_solver awefarm::mumps_serialised)
target_include_directories(solver_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(solver_bench PRIVATE -Wall -Wextra -Wpedantic)

# Cold solves of scenario files (issue 4 benchmark).
add_executable(orbit_bench orbit_bench.cpp)
target_link_libraries(orbit_bench PRIVATE awefarm::awefarm awefarm::mumps_serialised)  # MUMPS counts
target_compile_definitions(orbit_bench PRIVATE AWEFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(orbit_bench PRIVATE -Wall -Wextra -Wpedantic)

# Local development drivers (untracked, see .gitignore).
include(${CMAKE_CURRENT_SOURCE_DIR}/dev.cmake OPTIONAL)

# The awebox-HEAD dual-aircraft problem on its paper grid against awebox's optimum (issue 10).
add_executable(awebox_head_bench awebox_head_bench.cpp)
target_link_libraries(awebox_head_bench PRIVATE awefarm::awefarm)
target_compile_definitions(awebox_head_bench PRIVATE AWEFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(awebox_head_bench PRIVATE -Wall -Wextra -Wpedantic)

# Scheduling overhead of the run engine per run (docs/runs.md).
add_executable(runs_bench runs_bench.cpp)
target_link_libraries(runs_bench PRIVATE awefarm::awefarm)
target_compile_options(runs_bench PRIVATE -Wall -Wextra -Wpedantic)
if(AWEFARM_MPI)
  add_dependencies(runs_bench awefarm_mpi)
  target_compile_definitions(runs_bench PRIVATE AWEFARM_MPI_LAUNCHER="$<TARGET_FILE:awefarm_mpi>"
                                                AWEFARM_MPIEXEC="${AWEFARM_MPIEXEC}")
endif()

# Solver speed on the paper cases, AP2 and awebox-HEAD: iterations, MUMPS work per iteration,
# ms per iteration per stage (issue 12, docs/solver.md).
add_executable(table_bench table_bench.cpp)
target_link_libraries(table_bench PRIVATE awefarm::awefarm awefarm::mumps_serialised)
target_compile_definitions(table_bench PRIVATE AWEFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(table_bench PRIVATE -Wall -Wextra -Wpedantic)

# The KKT matrices dumped by table_bench --dump-kkt, factorised by MUMPS (IPOPT's settings) and
# by the project's MA27 library (issue 30, docs/solver.md "A linear solver of our own behind MA27").
add_executable(kkt_bench kkt_bench.cpp)
target_link_libraries(kkt_bench PRIVATE fmt::fmt dmumps_seq LAPACK::LAPACK ${CMAKE_DL_LIBS})
add_dependencies(kkt_bench awefarm_ma27)
target_include_directories(kkt_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(kkt_bench PRIVATE AWEFARM_MA27_LIBRARY="$<TARGET_FILE:awefarm_ma27>")
target_compile_options(kkt_bench PRIVATE -Wall -Wextra -Wpedantic)

# The homotopy from a generated family of initial guesses on coarse grids: the share that reaches
# a verified optimum, the failures per stage, the spread of the optima (issue 27, docs/solver.md).
add_executable(guess_robustness guess_robustness.cpp)
target_link_libraries(guess_robustness PRIVATE awefarm::awefarm)
target_compile_options(guess_robustness PRIVATE -Wall -Wextra -Wpedantic)
