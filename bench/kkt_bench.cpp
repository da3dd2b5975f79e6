// The KKT matrices of a solve, factorised outside IPOPT by both linear solvers (issue 30,
// docs/solver.md "A linear solver of our own behind MA27"): MUMPS with IPOPT's settings and the
// project's MA27 library (libawefarm_ma27.so, dense Bunch–Kaufman), per matrix the factorisation
// and solve time, the negative eigenvalues each reports (IPOPT's inertia test), the residual of a
// solve, MUMPS's operations and the dense operations n³/3.
//
//   kkt_bench [--ma27 LIB] [--dense-max N] [--pivtol X] [--reps R] [--block M B N] FILE...
//   FILE: dumps of table_bench --dump-kkt DIR (DIR/kkt_NNNNN_<stage>.bin).
//   --ma27: the MA27 library (default: the build's libawefarm_ma27.so); --dense-max: the largest
//   n it is run on (default 4000); --pivtol: MUMPS's CNTL(1) (IPOPT's mumps_pivtol, default 1e-6;
//   the fine stages use 1e-3); --reps: factorisations per matrix and solver (median time).
//   --block M B N: times the dense kernels of an interval-level block elimination (an interval
//   block of order M, B border columns, N intervals; docs/notes/kkt-factorisation.md).
// Run with OPENBLAS_NUM_THREADS=1 and state the machine load.
#include <dlfcn.h>
#include <dmumps_c.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "kkt_ma27/ma27.hpp"

extern "C" {
void dsytrf_(const char*, const int*, double*, const int*, int*, double*, const int*, int*,
             std::size_t);
void dsytrs_(const char*, const int*, const int*, const double*, const int*, const int*, double*,
             const int*, int*, std::size_t);
void dsytrs2_(const char*, const int*, const int*, double*, const int*, const int*, double*,
              const int*, double*, int*, std::size_t);
void dgemm_(const char*, const char*, const int*, const int*, const int*, const double*,
            const double*, const int*, const double*, const int*, const double*, double*,
            const int*, std::size_t, std::size_t);
}

namespace {

struct Kkt {
  std::string file;
  int n = 0;
  std::int64_t nz = 0;
  int negative = 0;    // MUMPS's negative pivots inside the solve
  double seconds = 0;  // its factorisation time inside the solve
  std::vector<int> irn, jcn;
  std::vector<double> a;
};

Kkt read_kkt(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[8];
  Kkt k;
  k.file = file;
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "AWKKT001", 8) != 0) throw std::runtime_error(file + ": no dump");
  in.read(reinterpret_cast<char*>(&k.n), sizeof k.n);
  in.read(reinterpret_cast<char*>(&k.nz), sizeof k.nz);
  in.read(reinterpret_cast<char*>(&k.negative), sizeof k.negative);
  in.read(reinterpret_cast<char*>(&k.seconds), sizeof k.seconds);
  k.irn.resize(k.nz);
  k.jcn.resize(k.nz);
  k.a.resize(k.nz);
  in.read(reinterpret_cast<char*>(k.irn.data()), static_cast<std::streamsize>(k.nz * sizeof(int)));
  in.read(reinterpret_cast<char*>(k.jcn.data()), static_cast<std::streamsize>(k.nz * sizeof(int)));
  in.read(reinterpret_cast<char*>(k.a.data()), static_cast<std::streamsize>(k.nz * sizeof(double)));
  if (!in) throw std::runtime_error(file + ": truncated");
  return k;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// max |K x − b| / max |b| for the symmetric K of the dump (one triangle stored).
double residual(const Kkt& k, const std::vector<double>& x, const std::vector<double>& b) {
  std::vector<double> r(b);
  for (std::int64_t e = 0; e < k.nz; ++e) {
    const int i = k.irn[e] - 1, j = k.jcn[e] - 1;
    r[i] -= k.a[e] * x[j];
    if (i != j) r[j] -= k.a[e] * x[i];
  }
  double rm = 0, bm = 0;
  for (int i = 0; i < k.n; ++i) {
    rm = std::max(rm, std::abs(r[i]));
    bm = std::max(bm, std::abs(b[i]));
  }
  return rm / std::max(bm, 1e-300);
}

struct Outcome {
  bool ok = false, singular = false;
  int negative = -1;
  double factor_s = 0, solve_s = 0, residual = 0, flops = 0;
};

/// MUMPS as IPOPT 3.11.9's MumpsSolverInterface sets it up (symmetric indefinite, AMD as the
/// homotopy's stages choose, scaling 77, permuting scaling 7, no iterative refinement).
Outcome run_mumps(Kkt& k, double pivtol, int reps, const std::vector<double>& b) {
  DMUMPS_STRUC_C id;
  std::memset(&id, 0, sizeof id);
  id.job = -1;
  id.par = 1;
  id.sym = 2;
  id.comm_fortran = -987654;
  dmumps_c(&id);
  id.icntl[0] = id.icntl[1] = id.icntl[2] = -1;
  id.icntl[3] = 0;
  id.icntl[5] = 7;   // mumps_permuting_scaling
  id.icntl[6] = 0;   // mumps_pivot_order 0 (AMD), the homotopy's
  id.icntl[7] = 77;  // mumps_scaling
  id.icntl[9] = 0;
  id.icntl[12] = 1;
  id.icntl[13] = 80;  // mumps_mem_percent of the fine stages
  id.cntl[0] = pivtol;
  id.n = k.n;
  id.nnz = k.nz;
  id.irn = k.irn.data();
  id.jcn = k.jcn.data();
  id.a = k.a.data();
  Outcome o;
  id.job = 1;
  dmumps_c(&id);
  if (id.infog[0] < 0) return o;
  std::vector<double> tf, ts;
  std::vector<double> x;
  for (int r = 0; r < reps; ++r) {
    id.job = 2;
    auto t0 = std::chrono::steady_clock::now();
    dmumps_c(&id);
    tf.push_back(seconds_since(t0));
    if (id.infog[0] < 0) return o;
    x = b;
    id.rhs = x.data();
    id.nrhs = 1;
    id.lrhs = k.n;
    id.job = 3;
    t0 = std::chrono::steady_clock::now();
    dmumps_c(&id);
    ts.push_back(seconds_since(t0));
  }
  o.ok = true;
  o.negative = id.infog[11];
  o.flops = id.rinfog[2];
  o.factor_s = median(tf);
  o.solve_s = median(ts);
  o.residual = residual(k, x, b);
  id.job = -2;
  dmumps_c(&id);
  return o;
}

/// The MA27 library the way IPOPT calls it (analysis, factorisation with the workspace it asks
/// for, solve).
Outcome run_ma27(void* lib, Kkt& k, int reps, const std::vector<double>& b) {
  using namespace awefarm::ma27;
  auto id = reinterpret_cast<Id>(dlsym(lib, "ma27id_"));
  auto ad = reinterpret_cast<Ad>(dlsym(lib, "ma27ad_"));
  auto bd = reinterpret_cast<Bd>(dlsym(lib, "ma27bd_"));
  auto cd = reinterpret_cast<Cd>(dlsym(lib, "ma27cd_"));
  Outcome o;
  if (!id || !ad || !bd || !cd) return o;
  int icntl[30], info[20], n = k.n, nz = static_cast<int>(k.nz), nsteps = 0, iflag = 0;
  double cntl[5], ops = 0;
  id(icntl, cntl);
  int liw = static_cast<int>(2 * (2 * k.nz + 3 * k.n + 1));
  std::vector<int> iw(liw), ikeep(3 * n), iw1(2 * n);
  ad(&n, &nz, k.irn.data(), k.jcn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps,
     &iflag, icntl, cntl, info, &ops);
  if (info[0] != 0) return o;
  int la = info[4];
  liw = info[5];
  iw.assign(liw, 0);
  std::vector<double> a(la), w(1), x;
  std::vector<double> tf, ts;
  int maxfrt = 1;
  for (int r = 0; r < reps; ++r) {
    std::copy(k.a.begin(), k.a.end(), a.begin());
    auto t0 = std::chrono::steady_clock::now();
    bd(&n, &nz, k.irn.data(), k.jcn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps,
       &maxfrt, iw1.data(), icntl, cntl, info);
    tf.push_back(seconds_since(t0));
    if (info[0] < 0) return o;
    o.negative = info[14];
    x = b;
    w.resize(std::max(1, maxfrt));
    t0 = std::chrono::steady_clock::now();
    cd(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, x.data(), iw1.data(), &nsteps, icntl,
       cntl);
    ts.push_back(seconds_since(t0));
  }
  o.ok = info[0] == 0 || info[0] == 3;  // 3: singular (IPOPT then adds δ_c)
  o.singular = info[0] == 3;
  o.flops = ops;
  o.factor_s = median(tf);
  o.solve_s = median(ts);
  o.residual = residual(k, x, b);
  return o;
}

/// The dense kernels of an interval-level block elimination, timed on this machine: per interval
/// a KKT-like block of order m (first half a positive definite Hessian part, second half zero
/// diagonal, coupled by a random Jacobian), its Bunch–Kaufman factorisation (dsytrf), the solve
/// for its b border columns (dsytrs) and the Schur complement update A_Bk·Y (dgemm); repeated
/// `reps` times, median. Prints ms and operations per interval and for `intervals` intervals.
void block_kernels(int m, int b, int intervals, int reps) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  const int h = m / 2;
  std::vector<double> a0(static_cast<std::size_t>(m) * m, 0.0),
      border(static_cast<std::size_t>(m) * b);
  for (int j = 0; j < h; ++j) a0[j + static_cast<std::size_t>(j) * m] = 1.0 + std::abs(g(rng));
  for (int j = 0; j < h; ++j)
    for (int i = h; i < m; ++i)
      if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.1)
        a0[i + static_cast<std::size_t>(j) * m] = g(rng);
  for (auto& x : border) x = g(rng);
  std::vector<double> tf, ts, ts2, tg;
  double max_diff = 0;  // dsytrs against dsytrs2
  for (int r = 0; r < reps; ++r) {
    auto a = a0;
    auto y = border;
    std::vector<int> ipiv(m);
    int lwork = 64 * m, info = 0;
    std::vector<double> work(lwork), c(static_cast<std::size_t>(b) * b);
    auto t0 = std::chrono::steady_clock::now();
    dsytrf_("L", &m, a.data(), &m, ipiv.data(), work.data(), &lwork, &info, 1);
    tf.push_back(seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    dsytrs_("L", &m, &b, a.data(), &m, ipiv.data(), y.data(), &m, &info, 1);
    ts.push_back(seconds_since(t0));
    // The same solve in LAPACK's BLAS-3 form (dsytrs2: the factor converted, then dtrsm).
    auto y2 = border;
    t0 = std::chrono::steady_clock::now();
    dsytrs2_("L", &m, &b, a.data(), &m, ipiv.data(), y2.data(), &m, work.data(), &info, 1);
    ts2.push_back(seconds_since(t0));
    for (std::size_t i = 0; i < y.size(); ++i)
      max_diff = std::max(max_diff, std::abs(y[i] - y2[i]) / (1.0 + std::abs(y[i])));
    const double one = 1, zero = 0;
    t0 = std::chrono::steady_clock::now();
    dgemm_("T", "N", &b, &b, &m, &one, border.data(), &m, y.data(), &m, &zero, c.data(), &b, 1, 1);
    tg.push_back(seconds_since(t0));
  }
  const double ops = std::pow(m, 3) / 3 + 2.0 * m * m * b + 2.0 * m * b * b;
  const double t = median(tf) + median(ts) + median(tg);
  const double t2 = median(tf) + median(ts2) + median(tg);
  fmt::print(
      "interval block m = {}, border b = {}: dsytrf {:.2f} ms, dsytrs ({} columns) {:.2f} ms "
      "(dsytrs2 {:.2f} ms, relative difference {:.1e}), dgemm {:.2f} ms; {:.3g} operations, "
      "{:.2f} Gflop/s ({:.2f} with dsytrs2); {} intervals: {:.1f} ms ({:.1f} with dsytrs2), "
      "{:.3g} operations\n",
      m, b, 1e3 * median(tf), b, 1e3 * median(ts), 1e3 * median(ts2), max_diff, 1e3 * median(tg),
      ops, 1e-9 * ops / t, 1e-9 * ops / t2, intervals, 1e3 * t * intervals, 1e3 * t2 * intervals,
      ops * intervals);
}

}  // namespace

int main(int argc, char** argv) {
  std::string ma27 = AWEFARM_MA27_LIBRARY;
  int dense_max = 4000, reps = 1;
  double pivtol = 1e-6;
  std::vector<std::string> files;
  std::vector<int> block;  // --block M B N
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--ma27" && i + 1 < argc)
      ma27 = argv[++i];
    else if (s == "--dense-max" && i + 1 < argc)
      dense_max = std::atoi(argv[++i]);
    else if (s == "--pivtol" && i + 1 < argc)
      pivtol = std::atof(argv[++i]);
    else if (s == "--reps" && i + 1 < argc)
      reps = std::max(1, std::atoi(argv[++i]));
    else if (s == "--block" && i + 3 < argc) {
      block = {std::atoi(argv[i + 1]), std::atoi(argv[i + 2]), std::atoi(argv[i + 3])};
      i += 3;
    } else
      files.push_back(s);
  }
  if (!block.empty()) block_kernels(block[0], block[1], block[2], reps);
  if (files.empty()) return 0;
  void* lib = dlopen(ma27.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (lib == nullptr) fmt::print(stderr, "kkt_bench: {}: {}\n", ma27, dlerror());
  fmt::print("{:<44} {:>6} {:>8} {:>6} | {:>6} {:>8} {:>7} {:>7} {:>8} | {:>6} {:>8} {:>7} {:>8}\n",
             "matrix", "n", "nz", "neg", "neg", "Mflop", "fac ms", "sol ms", "resid", "neg",
             "Mflop", "fac ms", "resid");
  fmt::print("{:<44} {:>6} {:>8} {:>6} | {:^40} | {:^33}\n", "", "", "", "(solve)",
             "MUMPS (IPOPT's settings)", "libawefarm_ma27 (dense)");
  int disagree = 0, compared = 0;
  for (const auto& f : files) {
    Kkt k = read_kkt(f);
    std::vector<double> b(k.n);
    for (int i = 0; i < k.n; ++i) b[i] = std::sin(i + 1.0);
    const Outcome m = run_mumps(k, pivtol, reps, b);
    Outcome d;
    if (lib != nullptr && k.n <= dense_max) d = run_ma27(lib, k, reps, b);
    std::string name = f.substr(f.find_last_of('/') + 1);
    fmt::print("{:<44} {:>6} {:>8} {:>6} | {:>6} {:>8.1f} {:>7.1f} {:>7.2f} {:>8.1e} | ", name, k.n,
               k.nz, k.negative, m.negative, 1e-6 * m.flops, 1e3 * m.factor_s, 1e3 * m.solve_s,
               m.residual);
    if (d.ok) {
      fmt::print("{:>6} {:>8.1f} {:>7.1f} {:>8.1e}{}\n", d.negative, 1e-6 * d.flops,
                 1e3 * d.factor_s, d.residual, d.singular ? " singular" : "");
      ++compared;
      if (d.negative != m.negative) ++disagree;
    } else {
      fmt::print("{:>6}\n", k.n > dense_max ? "n > dense-max" : "failed");
    }
    std::fflush(stdout);
  }
  fmt::print("inertia (negative eigenvalues): {} of {} matrices differ between the two solvers\n",
             disagree, compared);
  return 0;
}
