#include "engine/dense_lu_solver.h"
#include "engine/dense_lu_kernels.h"

// Full unrolling of the fixed-size kernels (GCC; others ignore it).
#pragma GCC optimize("unroll-loops")

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace fesarm {

// Compile-time sizes: 16 = the Jagodnik 2010 arm (2 + 2 mechanical states,
// 6 muscles x 2), the system every cost evaluation solves.
sunindextype dense_lu_factor(double* a, sunindextype n, sunindextype* pivots) {
  return n == 16 ? dense_lu::factor<16>(a, n, pivots) : dense_lu::factor<0>(a, n, pivots);
}

void dense_lu_solve(const double* a, sunindextype n, const sunindextype* pivots, double* b) {
  if (n == 16)
    dense_lu::solve<16>(a, n, pivots, b);
  else
    dense_lu::solve<0>(a, n, pivots, b);
}

namespace {

struct Content {
  sunindextype n = 0;
  std::vector<sunindextype> pivots;
  sunindextype last_flag = 0;
};

Content& content(SUNLinearSolver S) { return *static_cast<Content*>(S->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int initialize(SUNLinearSolver S) {
  content(S).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

bool matches(SUNLinearSolver S, SUNMatrix A) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE && SUNDenseMatrix_Rows(A) == content(S).n &&
         SUNDenseMatrix_Columns(A) == content(S).n && SUNDenseMatrix_Data(A) != nullptr;
}

int setup(SUNLinearSolver S, SUNMatrix A) {
  if (!S || !A) return SUNLS_MEM_NULL;
  Content& c = content(S);
  if (!matches(S, A)) return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  c.last_flag = dense_lu_factor(SUNDenseMatrix_Data(A), c.n, c.pivots.data());
  return c.last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;  // > 0: singular, recoverable
}

int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype /*tol*/) {
  if (!S || !A || !x || !b) return SUNLS_MEM_NULL;
  Content& c = content(S);
  if (!matches(S, A) || N_VGetLength(x) != c.n || N_VGetArrayPointer(x) == nullptr)
    return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  N_VScale(1.0, b, x);  // x = b
  dense_lu_solve(SUNDenseMatrix_Data(A), c.n, c.pivots.data(), N_VGetArrayPointer(x));
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver S) { return S ? content(S).last_flag : -1; }

int space(SUNLinearSolver S, long* real_words, long* integer_words) {
  *real_words = 0;
  *integer_words = 2 + static_cast<long>(content(S).n);
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<Content*>(S->content);  // owned by S since make_dense_lu_solver
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_dense_lu_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  if (!y || !A || SUNMatGetID(A) != SUNMATRIX_DENSE) return nullptr;
  const sunindextype n = SUNDenseMatrix_Rows(A);
  if (SUNDenseMatrix_Columns(A) != n || N_VGetLength(y) != n) return nullptr;
  auto c = std::make_unique<Content>();
  c->n = n;
  c->pivots.assign(static_cast<std::size_t>(n), 0);
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->space = space;
  S->ops->free = free_solver;
  S->content = c.release();
  return S;
}

}  // namespace fesarm
