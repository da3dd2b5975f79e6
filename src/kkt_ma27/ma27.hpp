#pragma once
// HSL's MA27 Fortran interface as IPOPT 3.11.9 calls it (its HSLLoader.h typedefs): the routines
// libawefarm_ma27.so defines (src/kkt_ma27/ma27.cpp) and the types its callers look them up as.

namespace awefarm::ma27 {

using Id = void (*)(int* icntl, double* cntl);
using Ad = void (*)(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep,
                    int* iw1, int* nsteps, int* iflag, int* icntl, double* cntl, int* info,
                    double* ops);
using Bd = void (*)(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw,
                    int* liw, int* ikeep, int* nsteps, int* maxfrt, int* iw1, int* icntl,
                    double* cntl, int* info);
using Cd = void (*)(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt,
                    double* rhs, int* iw1, int* nsteps, int* icntl, double* cntl);

/// The four routines of a shared library `handle` (dlopen), null where one is missing.
struct Routines {
  Id id = nullptr;
  Ad ad = nullptr;
  Bd bd = nullptr;
  Cd cd = nullptr;
  bool complete() const { return id && ad && bd && cd; }
};

}  // namespace awefarm::ma27
