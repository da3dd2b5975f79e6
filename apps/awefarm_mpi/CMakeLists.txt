# awefarm-mpi: the MPI backend's launcher (docs/runs.md "Backends"). It links MPI and nothing of
# the solver: no awefarm library, no IPOPT, no MUMPS.
add_executable(awefarm_mpi main.cpp)
set_target_properties(awefarm_mpi PROPERTIES OUTPUT_NAME awefarm-mpi
                                             RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(awefarm_mpi PRIVATE MPI::MPI_CXX nlohmann_json::nlohmann_json)
# awefarm/runs/spawn.hpp only (header-only, no awefarm library): the one way a run is started.
target_include_directories(awefarm_mpi PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(awefarm_mpi PRIVATE -Wall -Wextra -Wpedantic)
