#pragma once
// The LU kernels of engine/dense_lu_solver.h as templates, for solvers that
// factor small blocks of a size known at compile time
// (engine/bordered_lu_solver.cpp). N > 0: the loops have fixed trip counts
// and unroll; N = 0: the size is n_run_time. The operations and their order
// are the same for both, so the results are bit for bit the same.
#include <cmath>
#include <utility>

#include <sundials/sundials_types.h>

namespace fesarm::dense_lu {

template <sunindextype N>
inline sunindextype factor(double* a, sunindextype n_run_time, sunindextype* pivots) {
  const sunindextype n = N > 0 ? N : n_run_time;
  for (sunindextype k = 0; k < n; ++k) {
    double* col_k = a + k * n;
    sunindextype pivot_row = k;  // first row of largest |a_ik|, i >= k
    for (sunindextype i = k + 1; i < n; ++i)
      if (std::fabs(col_k[i]) > std::fabs(col_k[pivot_row])) pivot_row = i;
    pivots[k] = pivot_row;
    if (col_k[pivot_row] == 0.0) return k + 1;
    if (pivot_row != k)
      for (sunindextype j = 0; j < n; ++j) std::swap(a[j * n + pivot_row], a[j * n + k]);
    const double reciprocal = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < n; ++i) col_k[i] *= reciprocal;  // multipliers l_ik
    for (sunindextype j = k + 1; j < n; ++j) {
      double* __restrict col_j = a + j * n;
      const double* __restrict l = col_k;
      const double a_kj = col_j[k];
      if (a_kj != 0.0)
        for (sunindextype i = k + 1; i < n; ++i) col_j[i] -= a_kj * l[i];
    }
  }
  return 0;
}

template <sunindextype N>
inline void solve(const double* __restrict a, sunindextype n_run_time, const sunindextype* pivots,
           double* __restrict b) {
  const sunindextype n = N > 0 ? N : n_run_time;
  for (sunindextype k = 0; k < n; ++k)
    if (pivots[k] != k) std::swap(b[k], b[pivots[k]]);
  for (sunindextype k = 0; k + 1 < n; ++k) {  // L y = P b
    const double* col_k = a + k * n;
    const double b_k = b[k];
    for (sunindextype i = k + 1; i < n; ++i) b[i] -= col_k[i] * b_k;
  }
  for (sunindextype k = n - 1; k > 0; --k) {  // U x = y
    const double* col_k = a + k * n;
    b[k] /= col_k[k];
    const double b_k = b[k];
    for (sunindextype i = 0; i < k; ++i) b[i] -= col_k[i] * b_k;
  }
  if (n > 0) b[0] /= a[0];
}

}  // namespace fesarm::dense_lu
