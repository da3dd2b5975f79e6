// libawefarm_ma27.so: HSL's MA27 interface (ma27id_, ma27ad_, ma27bd_, ma27cd_) as IPOPT 3.11.9
// calls it through its linear-solver loader, implemented with LAPACK's dense Bunch–Kaufman
// factorisation (dsytrf/dsytrs). A linear solver of the project inside Debian's IPOPT, loaded
// by path: solver.linear_solver = "ma27" with solver.hsl_library = <this library>
// (docs/solver.md, "HSL linear solvers" and "A linear solver of our own behind MA27").
//
// The whole matrix is factorised dense, so this is for small systems (the tests' problems and
// the dense kernel of a block elimination); n > kMaxDimension is refused.
//
// The MA27 contract as IPOPT uses it (IpMa27TSolverInterface.cpp):
//  * ma27ad_ (analysis): INFO(1) = 0, INFO(5) / INFO(6) = the real / integer workspace the
//    factorisation needs (IPOPT allocates at least that), NSTEPS, OPS.
//  * ma27bd_ (factorisation): A(1..NZ) holds the entries (IRN, ICN) of one triangle, duplicates
//    summed; INFO(1) = 0, or −4 / −3 with INFO(2) the needed LA / LIW (IPOPT enlarges and calls
//    again), or 3 for a singular matrix (INFO(2) = the rank; IPOPT then regularises with δ_c);
//    INFO(15) = the number of negative eigenvalues (IPOPT's inertia test); MAXFRT = the size of
//    ma27cd_'s W.
//  * ma27cd_ (solve): RHS overwritten with the solution.
// The factor lives in the caller's arrays (as in MA27): the dense lower triangle after the NZ
// entries in A, the pivots and the sizes in IW. No global state: calls on different arrays may
// run concurrently.

#include "kkt_ma27/ma27.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

extern "C" {
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info, std::size_t uplo_len);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace {

constexpr int kMaxDimension = 8000;  // n² doubles in A: 512 MB at the limit
constexpr int kHeader = 4;           // IW(1..4): magic, n, nz, rank
constexpr int kMagic = 0x61776527;

long long real_space(int n, int nz) { return static_cast<long long>(nz) + 1LL * n * n; }
long long integer_space(int n) { return kHeader + static_cast<long long>(n); }

/// Eigenvalue signs of the block-diagonal D of dsytrf (1×1 and 2×2 blocks; ipiv < 0 marks a 2×2
/// block over two rows): by Sylvester's law of inertia the signs of A's eigenvalues. A pivot is a
/// zero eigenvalue when its magnitude is at most max(cntl3, n·ε·r), r the largest |a_ij| in the
/// original rows it came from (dsytrf's interchanges followed): a scale of its own rows, not the
/// whole matrix's, because a KKT matrix near an optimum mixes entries of 1e10 (active bounds) with
/// legitimate pivots of 1e-8.
void inertia(int n, const double* f, const int* ipiv, const std::vector<double>& row_max,
             double cntl3, int& negative, int& zeros) {
  negative = zeros = 0;
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  const double eps_n = std::numeric_limits<double>::epsilon() * n;
  for (int k = 0; k < n;) {
    const double a = f[k + static_cast<std::size_t>(k) * n];
    if (ipiv[k] > 0) {
      std::swap(perm[k], perm[ipiv[k] - 1]);
      const double zero = std::max(cntl3, eps_n * row_max[perm[k]]);
      if (!(std::abs(a) > zero))
        ++zeros;
      else if (a < 0)
        ++negative;
      k += 1;
    } else {
      std::swap(perm[k + 1], perm[-ipiv[k] - 1]);
      const double zero = std::max(cntl3, eps_n * std::max(row_max[perm[k]], row_max[perm[k + 1]]));
      const double b = f[k + 1 + static_cast<std::size_t>(k) * n];
      const double c = f[k + 1 + static_cast<std::size_t>(k + 1) * n];
      // Eigenvalues of [a b; b c]: mean ± radius.
      const double mean = 0.5 * (a + c), radius = std::hypot(0.5 * (a - c), b);
      for (const double l : {mean - radius, mean + radius}) {
        if (!(std::abs(l) > zero))
          ++zeros;
        else if (l < 0)
          ++negative;
      }
      k += 2;
    }
  }
}

}  // namespace

extern "C" {

void ma27id_(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  icntl[0] = 6;  // message units (unused: nothing is printed)
  icntl[1] = 6;
  cntl[0] = 0.1;  // pivot tolerance (Bunch–Kaufman uses its own, (1 + √17)/8)
  cntl[1] = 1.0;
  cntl[2] = 0.0;  // a pivot of magnitude <= cntl[2] is zero (also below n·ε·its rows' scale)
}

void ma27ad_(int* n, int* nz, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/,
             int* /*ikeep*/, int* /*iw1*/, int* nsteps, int* /*iflag*/, int* /*icntl*/,
             double* /*cntl*/, int* info, double* ops) {
  std::fill(info, info + 20, 0);
  if (*n < 1 || *n > kMaxDimension || *nz < 0) {
    info[0] = -1;  // MA27's "N out of range"
    info[1] = *n;
    return;
  }
  for (int k = 0; k < *nz; ++k)
    if (irn[k] < 1 || irn[k] > *n || icn[k] < 1 || icn[k] > *n) {
      info[0] = 1;  // index out of range (IPOPT treats it as an error)
      info[1] = k + 1;
      return;
    }
  info[4] = static_cast<int>(real_space(*n, *nz));  // NRLNEC
  info[5] = static_cast<int>(integer_space(*n));    // NIRNEC
  *nsteps = 1;
  *ops = std::pow(static_cast<double>(*n), 3) / 3.0;
}

void ma27bd_(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
             int* /*ikeep*/, int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/,
             double* cntl, int* info) {
  std::fill(info, info + 20, 0);
  const int N = *n, NZ = *nz;
  if (*la < real_space(N, NZ)) {
    info[0] = -4;
    info[1] = static_cast<int>(real_space(N, NZ));
    return;
  }
  if (*liw < integer_space(N)) {
    info[0] = -3;
    info[1] = static_cast<int>(integer_space(N));
    return;
  }
  double* f = a + NZ;  // column-major, lower triangle used
  std::fill(f, f + static_cast<std::size_t>(N) * N, 0.0);
  for (int k = 0; k < NZ; ++k) {
    int i = irn[k] - 1, j = icn[k] - 1;
    if (i < j) std::swap(i, j);
    f[i + static_cast<std::size_t>(j) * N] += a[k];
  }
  std::vector<double> row_max(N, 0.0);  // largest |a_ij| of each row (both triangles)
  for (int j = 0; j < N; ++j)
    for (int i = j; i < N; ++i) {
      const double v = std::abs(f[i + static_cast<std::size_t>(j) * N]);
      row_max[i] = std::max(row_max[i], v);
      row_max[j] = std::max(row_max[j], v);
    }
  int* ipiv = iw + kHeader;
  int lwork = -1, lapack_info = 0;
  double query = 0;
  dsytrf_("L", &N, f, &N, ipiv, &query, &lwork, &lapack_info, 1);
  lwork = std::max(1, static_cast<int>(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dsytrf_("L", &N, f, &N, ipiv, work.data(), &lwork, &lapack_info, 1);
  if (lapack_info < 0) {
    info[0] = -1;
    return;
  }
  // Zero pivots (a rank-deficient Jacobian: IPOPT then perturbs the constraint block by δ_c).
  int negative = 0, zeros = 0;
  inertia(N, f, ipiv, row_max, cntl[2], negative, zeros);
  iw[0] = kMagic;
  iw[1] = N;
  iw[2] = NZ;
  iw[3] = N - zeros;
  info[14] = negative;
  info[8] = static_cast<int>(std::min<long long>(real_space(N, NZ), 2147483647LL));
  info[9] = static_cast<int>(integer_space(N));
  *maxfrt = 1;
  if (zeros > 0) {
    info[0] = 3;  // singular: MA27's warning "rank deficient", INFO(2) = rank
    info[1] = N - zeros;
  }
}

void ma27cd_(int* n, double* a, int* /*la*/, int* iw, int* /*liw*/, double* /*w*/, int* /*maxfrt*/,
             double* rhs, int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, double* /*cntl*/) {
  if (iw[0] != kMagic || iw[1] != *n) return;  // no factor of this matrix: nothing to do
  const int N = *n, one = 1;
  int lapack_info = 0;
  dsytrs_("L", &N, &one, a + iw[2], &N, iw + kHeader, rhs, &N, &lapack_info, 1);
}

}  // extern "C"

// The definitions have the interface's types (src/kkt_ma27/ma27.hpp).
static_assert(std::is_same_v<decltype(&ma27id_), awefarm::ma27::Id>);
static_assert(std::is_same_v<decltype(&ma27ad_), awefarm::ma27::Ad>);
static_assert(std::is_same_v<decltype(&ma27bd_), awefarm::ma27::Bd>);
static_assert(std::is_same_v<decltype(&ma27cd_), awefarm::ma27::Cd>);
