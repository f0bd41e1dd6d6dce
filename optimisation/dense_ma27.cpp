// fesarm's dense symmetric-indefinite solver behind MA27's calling sequence
// (optimisation/dense_ma27.h for the contract and the method).
#include "optimisation/dense_ma27.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

extern "C" {
// LAPACK (reference Fortran; the trailing argument is the hidden length of UPLO)
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work, const int* lwork,
             int* info, std::size_t uplo_len);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv,
             double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace {

constexpr int kMaxOrder = 4000;         // dense storage: N*N reals in Ipopt's int-sized LA (times its init factor 5)
constexpr int kHeader = 4;              // IW(1..4): tag, N, NZ, 1 when factorised
constexpr int kTag = 0x46534d41;        // "FSMA": IW was written by fesarm_dense_ma27bd
constexpr int kWorkPerColumn = 64;      // dsytrf's blocked workspace, N * block size
constexpr int kEquilibrationPasses = 8;

// Where the pieces live in A (0-based offsets): the triplet values stay in
// A(1..NZ); then the factor (N*N, column-major, lower triangle), the
// diagonal scaling S (N), dsytrf's workspace.
struct RealLayout {
  long long factor, scale, work, total;
};

RealLayout real_layout(int n, int nz) {
  RealLayout l{};
  l.factor = nz;
  l.scale = l.factor + static_cast<long long>(n) * n;
  l.work = l.scale + n;
  l.total = l.work + static_cast<long long>(kWorkPerColumn) * n;
  return l;
}

int integers_needed(int n) { return kHeader + n; }

void clear_info(int* info) { std::fill(info, info + fesarm::kMa27InfoLength, 0); }

// Checks N, NZ, the storage they need and the indices; 0 or an INFO(1) code
// (1: some indices out of range, counted in INFO(2)).
int check_structure(int n, int nz, const int* irn, const int* icn, int* info) {
  if (n < 1 || n > kMaxOrder) return -1;
  if (nz < 0) return -2;
  if (real_layout(n, nz).total > std::numeric_limits<int>::max() / 8) return -2;
  int out_of_range = 0;
  for (int k = 0; k < nz; ++k)
    if (irn[k] < 1 || irn[k] > n || icn[k] < 1 || icn[k] > n) ++out_of_range;
  info[1] = out_of_range;
  return out_of_range > 0 ? 1 : 0;
}

// Ruiz's symmetric max-norm equilibration with powers of two: s_i is
// multiplied by 2^-round(log2(max_j |s_i a_ij s_j|) / 2) until every row's
// largest entry is within a factor sqrt(2) of 1 (or a fixed number of
// passes); then A := S A S, exact in floating point. The lower triangle of
// the column-major n x n matrix F holds A.
void equilibrate(int n, double* F, double* s, double* row_max) {
  std::fill(s, s + n, 1.0);
  for (int pass = 0; pass < kEquilibrationPasses; ++pass) {
    std::fill(row_max, row_max + n, 0.0);
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r) {
        const double v = std::abs(F[static_cast<std::ptrdiff_t>(c) * n + r]) * s[r] * s[c];
        row_max[r] = std::max(row_max[r], v);
        row_max[c] = std::max(row_max[c], v);
      }
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      if (!(row_max[i] > 0)) continue;  // a zero row keeps s_i = 1 (its pivot is zero: rank deficient)
      const int e = static_cast<int>(std::lround(std::log2(row_max[i]) / 2));
      if (e != 0) {
        s[i] = std::ldexp(s[i], -e);
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (int c = 0; c < n; ++c)
    for (int r = c; r < n; ++r) F[static_cast<std::ptrdiff_t>(c) * n + r] *= s[r] * s[c];
}

// The eigenvalues of D's blocks against the zero tolerance: the number of
// negative ones and of zero ones (|lambda| <= tol).
void count_inertia(int n, const double* F, const int* ipiv, double tol, int* negative, int* zero) {
  *negative = 0;
  *zero = 0;
  auto classify = [&](double lambda) {
    if (std::abs(lambda) <= tol) ++*zero;
    else if (lambda < 0) ++*negative;
  };
  for (int k = 0; k < n;) {
    const double a = F[static_cast<std::ptrdiff_t>(k) * n + k];
    if (ipiv[k] > 0 || k + 1 == n) {
      classify(a);
      k += 1;
      continue;
    }
    // 2x2 block [a b; b c] in rows k, k+1 (IPIV(k) = IPIV(k+1) < 0)
    const double b = F[static_cast<std::ptrdiff_t>(k) * n + k + 1];
    const double c = F[static_cast<std::ptrdiff_t>(k + 1) * n + k + 1];
    const double mean = 0.5 * (a + c);
    const double radius = std::hypot(0.5 * (a - c), b);
    const double big = mean >= 0 ? mean + radius : mean - radius;  // the eigenvalue of larger magnitude
    const double small = big != 0 ? (a * c - b * b) / big : 0.0;   // det / big, free of the cancellation in mean -/+ radius
    classify(big);
    classify(small);
    k += 2;
  }
}

}  // namespace

extern "C" {

void fesarm_dense_ma27id(int* ICNTL, double* CNTL) {
  std::fill(ICNTL, ICNTL + fesarm::kMa27IcntlLength, 0);
  std::fill(CNTL, CNTL + fesarm::kMa27CntlLength, 0.0);
  ICNTL[0] = 6;  // MA27's unit numbers for messages, kept for callers that set them; never used here
  ICNTL[1] = 6;
  CNTL[0] = 0.1;  // MA27's sparsity-pivoting threshold u; no effect here
  CNTL[2] = 0.0;  // zero-pivot tolerance relative to max|S A S|; <= 0: N * machine epsilon
}

void fesarm_dense_ma27ad(int* N, int* NZ, const int* IRN, const int* ICN, int* /*IW*/, int* /*LIW*/, int* IKEEP,
                         int* /*IW1*/, int* NSTEPS, int* /*IFLAG*/, int* /*ICNTL*/, double* /*CNTL*/, int* INFO,
                         double* OPS) {
  clear_info(INFO);
  const int n = *N, nz = *NZ;
  INFO[0] = check_structure(n, nz, IRN, ICN, INFO);
  if (INFO[0] < 0) return;
  for (int i = 0; i < 3 * n; ++i) IKEEP[i] = i < n ? i + 1 : 0;  // pivot order: dense, no reordering
  *NSTEPS = 1;
  INFO[4] = static_cast<int>(real_layout(n, nz).total);  // NRLNEC
  INFO[5] = integers_needed(n);                           // NIRNEC
  INFO[6] = INFO[4];
  INFO[7] = INFO[5];
  *OPS = static_cast<double>(n) * n * n / 3.0;
}

void fesarm_dense_ma27bd(int* N, int* NZ, const int* IRN, const int* ICN, double* A, int* LA, int* IW, int* LIW,
                         int* /*IKEEP*/, int* /*NSTEPS*/, int* MAXFRT, int* /*IW1*/, int* /*ICNTL*/, double* CNTL,
                         int* INFO) {
  clear_info(INFO);
  const int n = *N, nz = *NZ;
  const int status = check_structure(n, nz, IRN, ICN, INFO);
  if (status < 0) {
    INFO[0] = status;
    return;
  }
  const int out_of_range = INFO[1];
  const RealLayout l = real_layout(n, nz);
  if (*LIW < integers_needed(n)) {
    INFO[0] = -3;
    INFO[1] = integers_needed(n);
    return;
  }
  if (*LA < l.total) {
    INFO[0] = -4;
    INFO[1] = static_cast<int>(l.total);
    return;
  }
  IW[0] = kTag;
  IW[1] = n;
  IW[2] = nz;
  IW[3] = 0;
  *MAXFRT = n;
  double* F = A + l.factor;
  double* s = A + l.scale;
  double* work = A + l.work;
  int* ipiv = IW + kHeader;

  // assemble the lower triangle (column-major), either triangle given, duplicates summed
  std::fill(F, F + static_cast<std::ptrdiff_t>(n) * n, 0.0);
  for (int k = 0; k < nz; ++k) {
    const int i = IRN[k], j = ICN[k];
    if (i < 1 || i > n || j < 1 || j > n) continue;  // ignored, counted in INFO(2)
    if (!std::isfinite(A[k])) {
      INFO[0] = -5;
      INFO[1] = k + 1;
      return;
    }
    const int r = std::max(i, j) - 1, c = std::min(i, j) - 1;
    F[static_cast<std::ptrdiff_t>(c) * n + r] += A[k];
  }
  auto max_abs_entry = [&] {
    double m = 0;
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r) m = std::max(m, std::abs(F[static_cast<std::ptrdiff_t>(c) * n + r]));
    return m;
  };
  if (!std::isfinite(max_abs_entry())) {  // a sum of finite entries overflowed
    INFO[0] = -5;
    return;
  }
  equilibrate(n, F, s, work);
  const double max_abs = max_abs_entry();

  const int lwork = kWorkPerColumn * n;
  int lapack_info = 0;
  dsytrf_("L", &n, F, &n, ipiv, work, &lwork, &lapack_info, 1);
  // lapack_info > 0: an exactly zero 1x1 pivot, found below as a zero eigenvalue of D
  const double rel_tol = CNTL[2] > 0 ? CNTL[2] : n * std::numeric_limits<double>::epsilon();
  int negative = 0, zero = 0;
  count_inertia(n, F, ipiv, rel_tol * max_abs, &negative, &zero);
  IW[3] = 1;
  INFO[14] = negative;        // INFO(15): negative eigenvalues
  INFO[8] = n * n;            // INFO(9): reals holding the factor
  INFO[9] = integers_needed(n);  // INFO(10): integers holding it
  if (zero > 0) {
    INFO[0] = 3;
    INFO[1] = n - zero;  // INFO(2): the rank
  } else if (out_of_range > 0) {
    INFO[0] = 1;
    INFO[1] = out_of_range;
  }
}

void fesarm_dense_ma27cd(int* N, double* A, int* /*LA*/, int* IW, int* /*LIW*/, double* /*W*/, int* /*MAXFRT*/,
                         double* RHS, int* /*IW1*/, int* /*NSTEPS*/, int* /*ICNTL*/, double* /*CNTL*/) {
  const int n = *N;
  // MA27C has no error return: a call without a factorisation of this N leaves RHS as NaN, never a wrong number
  if (IW[0] != kTag || IW[1] != n || IW[3] != 1) {
    std::fill(RHS, RHS + n, std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const RealLayout l = real_layout(n, IW[2]);
  const double* F = A + l.factor;
  const double* s = A + l.scale;
  for (int i = 0; i < n; ++i) RHS[i] *= s[i];
  const int one = 1;
  int lapack_info = 0;
  dsytrs_("L", &n, &one, F, &n, IW + kHeader, RHS, &n, &lapack_info, 1);
  for (int i = 0; i < n; ++i) RHS[i] *= s[i];
}

}  // extern "C"
