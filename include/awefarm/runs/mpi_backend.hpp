#pragma once
/// @file mpi_backend.hpp
/// The MPI backend of the run engine (docs/runs.md "Backends"), driver side.
///
/// `mpirun -n N awefarm study STUDY.toml --mpi` (also table and pareto): every rank's awefarm
/// replaces itself (execv, same process, so mpirun's environment stays) by the MPI launcher
/// `awefarm-mpi`, which sits next to the awefarm binary and is the only program that links MPI
/// (IPOPT's sequential MUMPS carries MPI stub symbols that clash with Open MPI). Rank 0 of
/// awefarm-mpi starts the original awefarm command again as a plain child process, with a
/// socket to rank 0 named by the environment variable AWEFARM_MPI_FD; in that child `--mpi`
/// gives the engine a RunLauncher that sends every run to rank 0, which relays it to a free
/// worker rank (1 .. N-1, one run each); the worker starts the same `awefarm solve ...` argv
/// the local backend would, as its own child, and reports its wait status back.
///
/// The protocol on the socket is one JSON object per line:
///   rank 0 → driver  {"op":"hello","slots":N-1}  once, first
///   driver → rank 0  {"op":"start","id":H,"argv":[...],"log":"PATH"}
///   driver → rank 0  {"op":"signal","id":H,"sig":S}
///   rank 0 → driver  {"op":"ended","id":H,"status":W}   (W: a waitpid status)
/// The same objects travel between rank 0 and the workers as MPI messages (apps/awefarm_mpi).

#include <memory>
#include <string>
#include <vector>

#include "awefarm/runs/engine.hpp"

namespace awefarm::runs {

/// Name of the environment variable that carries the driver's socket to rank 0.
inline constexpr const char* kMpiFdVariable = "AWEFARM_MPI_FD";

/// The launcher for `--mpi`. Inside awefarm-mpi's driver process (AWEFARM_MPI_FD set): the
/// relay to rank 0 (waits for its hello). Otherwise this process becomes awefarm-mpi by execv
/// with `argv` (the whole command line, argv[0] first) and does not return.
/// @throws InputError when awefarm was built without the MPI backend (no awefarm-mpi beside
/// it), or the socket named by AWEFARM_MPI_FD does not answer.
std::shared_ptr<RunLauncher> mpi_launcher(const std::vector<std::string>& argv);

/// The relay launcher on an already connected socket `fd` (taken over; tests and benchmarks).
std::shared_ptr<RunLauncher> relay_launcher(int fd);

}  // namespace awefarm::runs
