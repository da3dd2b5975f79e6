#pragma once
// Private interface between the IPOPT adapter and the opt-in serialised dmumps_c
// (src/mumps_serialised/dmumps_c.cpp, CMake target awefarm::mumps_serialised; docs/solver.md
// "Threads").

#include <mutex>

namespace awefarm::solver::detail {

/// The process-wide mutex under which the serialised dmumps_c runs every MUMPS call.
std::mutex& mumps_mutex();

/// What MUMPS reports about one numerical factorisation (dmumps_c.h's INFOG and RINFOG).
struct FactorisationStats {
  double flops = 0;            ///< RINFOG(3): floating-point operations of the factorisation
  double estimated_flops = 0;  ///< RINFOG(1): the analysis's estimate, without delayed pivots
  long delayed_pivots = 0;     ///< INFOG(13): pivots delayed to a parent front
};

/// Counts one MUMPS call of the calling thread: job 2 = numerical factorisation (with `stats`),
/// 3 = solve, taking `seconds` (wall time, including the wait for the mutex).
void count_mumps_call(int job, double seconds, const FactorisationStats& stats = {});

}  // namespace awefarm::solver::detail
