#pragma once
// Private interface between the IPOPT adapter and the opt-in serialised dmumps_c
// (src/mumps_serialised/dmumps_c.cpp, CMake target awefarm::mumps_serialised; docs/solver.md
// "Threads").

#include <mutex>

namespace awefarm::solver::detail {

/// The process-wide mutex under which the serialised dmumps_c runs every MUMPS call.
std::mutex& mumps_mutex();

/// Counts one MUMPS call of the calling thread: job 2 = numerical factorisation, 3 = solve,
/// taking `seconds` (wall time, including the wait for the mutex).
void count_mumps_call(int job, double seconds);

}  // namespace awefarm::solver::detail
