// Opt-in serialised MUMPS entry point (CMake target awefarm::mumps_serialised; docs/solver.md
// "Threads"). Not part of any layer library: only an executable that links this object gets it.
//
// Debian's sequential MUMPS 5.5 keeps Fortran module state (e.g. DMUMPS_LOAD's load_flops) in
// globals, so two concurrent dmumps_c calls crash ("Attempt to DEALLOCATE unallocated
// 'load_flops'", measured with two threads). IPOPT calls MUMPS only through the C entry point
// dmumps_c. An executable that links this object defines dmumps_c itself and exports it
// (libipopt.so references it), so libipopt binds to this definition, which forwards to the real one
// (the next definition, in libdmumps_seq) under a process-wide mutex and counts factorisations and
// solves per thread, with each factorisation's operations and delayed pivots (INFOG, RINFOG). Only
// the linear-algebra calls are serialised; NLP callbacks of concurrent solves still run in
// parallel. Without this object, solver::solve() serialises whole IPOPT runs instead and reports no
// MUMPS counts (solver::mumps_calls_serialised() says which is in effect).

#include <dlfcn.h>
#include <dmumps_c.h>

#include <chrono>
#include <mutex>

#include "awefarm/core/error.hpp"
#include "solver/mumps_hooks.hpp"

/// Benchmarks only (bench/kkt_bench's dumps through table_bench --dump-kkt): called after every
/// successful numerical factorisation, under the mutex, with the KKT matrix IPOPT handed to MUMPS
/// (1-based triplets of one triangle, duplicates to be summed), MUMPS's count of negative
/// pivots (INFOG(12): the number of negative eigenvalues) and the factorisation's seconds.
using KktObserver = void (*)(int n, long nz, const int* irn, const int* jcn, const double* a,
                             int negative_pivots, double seconds);
namespace {
KktObserver kkt_observer = nullptr;
}
extern "C" void awefarm_observe_factorisations(KktObserver observer) { kkt_observer = observer; }

extern "C" void dmumps_c(DMUMPS_STRUC_C* id) {
  using DmumpsC = void (*)(DMUMPS_STRUC_C*);
  static const DmumpsC real = reinterpret_cast<DmumpsC>(dlsym(RTLD_NEXT, "dmumps_c"));
  AWEFARM_DEMAND(real != nullptr);
  // job 2 = numerical factorisation, 3 = solve (IPOPT calls the phases separately).
  const int job = id->job;
  const auto t0 = std::chrono::steady_clock::now();
  awefarm::solver::detail::FactorisationStats stats;
  {
    std::lock_guard<std::mutex> lock(awefarm::solver::detail::mumps_mutex());
    real(id);
    // RINFOG(3), RINFOG(1), INFOG(13) (MUMPS's 1-based names); INFOG(1) < 0: the factorisation
    // failed (IPOPT enlarges the workspace and calls again), nothing to count.
    if (job == 2 && id->infog[0] >= 0) {
      stats = {id->rinfog[2], id->rinfog[0], static_cast<long>(id->infog[12])};
      if (kkt_observer != nullptr)
        kkt_observer(id->n, id->nnz > 0 ? static_cast<long>(id->nnz) : static_cast<long>(id->nz),
                     id->irn, id->jcn, id->a, id->infog[11],
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  awefarm::solver::detail::count_mumps_call(
      job, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), stats);
}

/// The address of the dmumps_c above; the adapter declares it weak, so its presence tells that
/// this object is linked (solver::mumps_calls_serialised()).
extern "C" void* awefarm_serialised_dmumps_c() { return reinterpret_cast<void*>(&dmumps_c); }
