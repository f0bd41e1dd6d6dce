#include "engine/bordered_lu_solver.h"

// Full unrolling of the fixed-size kernels (GCC; others ignore it).
#pragma GCC optimize("unroll-loops")

#include <algorithm>
#include <cmath>
#include <memory>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/dense_lu_kernels.h"
#include "engine/dense_lu_solver.h"

namespace fesarm {

namespace {

constexpr int kMaxBlock = 4;
constexpr double kPivotRatio = 1e-8;  // |pivot| / max |entry| of a block below this: dense fallback

struct Block {
  int first = 0, size = 0;
  double lu[kMaxBlock * kMaxBlock];  // D_i factored (column-major, size x size)
  sunindextype pivots[kMaxBlock];
  std::vector<double> W;             // D_i^-1 A(i, border), size x m, column-major
  std::vector<double> B;             // A(border, i), m x size, column-major (contiguous for the solve)
};

struct Content {
  sunindextype n = 0;
  std::vector<int> border;           // indices of the border states, increasing
  std::vector<Block> blocks;
  std::vector<double> S;             // Schur complement, m x m, factored
  std::vector<sunindextype> S_pivots;
  std::vector<double> x_border;      // scratch, m
  std::vector<sunindextype> dense_pivots;  // the fallback's, n
  bool dense = false;                // the current factorisation is the dense fallback
  bool blocks_2_border_4 = false;    // the Jagodnik arm's shape: compile-time kernels
  long fallbacks = 0;
  sunindextype last_flag = 0;
  SUNMatrix factored = nullptr;      // the matrix of the last successful setup (checked by matches() then)
};

Content& content(SUNLinearSolver S) { return *static_cast<Content*>(S->content); }

// The blocks of a are uncoupled: a(r, j) = 0 for r, j in different blocks.
bool blocks_uncoupled(const Content& c, const double* a) {
  const sunindextype n = c.n;
  for (const Block& b : c.blocks)
    for (int j = b.first; j < b.first + b.size; ++j) {
      const double* col = a + j * n;
      for (const Block& other : c.blocks) {
        if (&other == &b) continue;
        for (int r = other.first; r < other.first + other.size; ++r)
          if (col[r] != 0.0) return false;
      }
    }
  return true;
}

// Block elimination; false if a block's pivot is small (the caller falls back).
// > 0 in *flag: the Schur complement is singular. K > 0: every block has K
// states, M > 0: the border has M states (compile-time loops); 0: run time.
template <int K, int M>
bool factor_blocks(Content& c, const double* a, sunindextype* flag) {
  const sunindextype n = c.n;
  const int m = M > 0 ? M : static_cast<int>(c.border.size());
  const int* border = c.border.data();
  *flag = 0;
  for (Block& b : c.blocks) {
    const int k = K > 0 ? K : b.size;
    double max_abs = 0.0;
    for (int j = 0; j < k; ++j)
      for (int r = 0; r < k; ++r) {
        const double v = a[(b.first + j) * n + b.first + r];
        b.lu[j * k + r] = v;
        max_abs = std::max(max_abs, std::fabs(v));
      }
    if (!(max_abs > 0.0) || dense_lu::factor<K>(b.lu, k, b.pivots) != 0) return false;
    for (int s = 0; s < k; ++s)
      if (!(std::fabs(b.lu[s * k + s]) >= kPivotRatio * max_abs)) return false;
    for (int t = 0; t < k; ++t)
      for (int row = 0; row < m; ++row) b.B[t * m + row] = a[(b.first + t) * n + border[row]];
    for (int col = 0; col < m; ++col) {  // W_i = D_i^-1 A(i, border)
      double* w = b.W.data() + col * k;
      const double* a_col = a + border[col] * n + b.first;
      for (int r = 0; r < k; ++r) w[r] = a_col[r];
      dense_lu::solve<K>(b.lu, k, b.pivots, w);
    }
  }
  // S = A(B, B) - sum_i A(B, i) W_i
  double* S = c.S.data();
  for (int col = 0; col < m; ++col)
    for (int row = 0; row < m; ++row) S[col * m + row] = a[border[col] * n + border[row]];
  for (const Block& b : c.blocks) {
    const int k = K > 0 ? K : b.size;
    for (int col = 0; col < m; ++col)
      for (int t = 0; t < k; ++t) {
        const double w = b.W[col * k + t];
        const double* b_col = b.B.data() + t * m;
        for (int row = 0; row < m; ++row) S[col * m + row] -= b_col[row] * w;
      }
  }
  *flag = dense_lu::factor<M>(S, m, c.S_pivots.data());
  return true;
}

template <int K, int M>
void solve_blocks(Content& c, double* v) {
  const int m = M > 0 ? M : static_cast<int>(c.border.size());
  const int* border = c.border.data();
  double* xb = c.x_border.data();
  for (int row = 0; row < m; ++row) xb[row] = v[border[row]];
  for (const Block& blk : c.blocks) {
    const int k = K > 0 ? K : blk.size;
    double* y = v + blk.first;
    dense_lu::solve<K>(blk.lu, k, blk.pivots, y);  // y_i = D_i^-1 b_i
    for (int t = 0; t < k; ++t) {
      const double* b_col = blk.B.data() + t * m;
      for (int row = 0; row < m; ++row) xb[row] -= b_col[row] * y[t];
    }
  }
  dense_lu::solve<M>(c.S.data(), m, c.S_pivots.data(), xb);
  for (int row = 0; row < m; ++row) v[border[row]] = xb[row];
  for (const Block& blk : c.blocks) {
    const int k = K > 0 ? K : blk.size;
    for (int col = 0; col < m; ++col) {
      const double* w = blk.W.data() + col * k;
      for (int t = 0; t < k; ++t) v[blk.first + t] -= w[t] * xb[col];
    }
  }
}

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
  double* a = SUNDenseMatrix_Data(A);
  sunindextype flag = 0;
  c.dense = !(blocks_uncoupled(c, a) &&
              (c.blocks_2_border_4 ? factor_blocks<2, 4>(c, a, &flag) : factor_blocks<0, 0>(c, a, &flag)));
  if (c.dense) {  // A itself is overwritten by its dense factors
    ++c.fallbacks;
    flag = dense_lu_factor(a, c.n, c.dense_pivots.data());
  }
  c.last_flag = flag;
  c.factored = flag == 0 ? A : nullptr;
  return flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;  // > 0: singular, recoverable
}

int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype /*tol*/) {
  if (!S || !A || !x || !b) return SUNLS_MEM_NULL;
  Content& c = content(S);
  // A dense matrix keeps its size and data: the one checked at setup needs
  // no new check (four library calls per solve otherwise).
  if ((A != c.factored && !matches(S, A)) || N_VGetLength(x) != c.n || N_VGetLength(b) != c.n)
    return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  double* v = N_VGetArrayPointer(x);
  const double* bv = N_VGetArrayPointer(b);
  if (!v || !bv) return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  if (v != bv) std::copy(bv, bv + c.n, v);  // x = b (N_VScale(1, b, x) copies, bit for bit)
  const double* a = SUNDenseMatrix_Data(A);
  if (c.dense) {
    dense_lu_solve(a, c.n, c.dense_pivots.data(), v);
  } else if (c.blocks_2_border_4) {
    solve_blocks<2, 4>(c, v);
  } else {
    solve_blocks<0, 0>(c, v);
  }
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver S) { return S ? content(S).last_flag : -1; }

int space(SUNLinearSolver S, long* real_words, long* integer_words) {
  const Content& c = content(S);
  *real_words = static_cast<long>(c.S.size() + c.x_border.size() + c.blocks.size() * kMaxBlock * kMaxBlock);
  for (const Block& b : c.blocks) *real_words += static_cast<long>(b.W.size());
  *integer_words = static_cast<long>(2 * c.n + c.S_pivots.size());
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<Content*>(S->content);  // owned by S since make_bordered_lu_solver
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_bordered_lu_solver(N_Vector y, SUNMatrix A, SUNContext ctx,
                                        const std::vector<std::pair<int, int>>& blocks) {
  if (!y || !A || SUNMatGetID(A) != SUNMATRIX_DENSE) return nullptr;
  const sunindextype n = SUNDenseMatrix_Rows(A);
  if (SUNDenseMatrix_Columns(A) != n || N_VGetLength(y) != n || blocks.empty()) return nullptr;
  auto c = std::make_unique<Content>();
  c->n = n;
  std::vector<int> block_of(static_cast<std::size_t>(n), -1);  // per state: its block, or -1 for the border
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const auto [first, size] = blocks[i];
    if (size < 1 || size > kMaxBlock || first < 0 || first + size > n) return nullptr;
    for (int j = first; j < first + size; ++j) {
      if (block_of[static_cast<std::size_t>(j)] != -1) return nullptr;  // overlapping blocks
      block_of[static_cast<std::size_t>(j)] = static_cast<int>(i);
    }
  }
  for (int j = 0; j < n; ++j)
    if (block_of[static_cast<std::size_t>(j)] < 0) c->border.push_back(j);
  const std::size_t m = c->border.size();
  if (m == 0) return nullptr;
  for (const auto& [first, size] : blocks) {
    Block b;
    b.first = first;
    b.size = size;
    b.W.assign(static_cast<std::size_t>(size) * m, 0.0);
    b.B.assign(static_cast<std::size_t>(size) * m, 0.0);
    c->blocks.push_back(std::move(b));
  }
  c->blocks_2_border_4 = m == 4 && std::all_of(blocks.begin(), blocks.end(), [](const auto& b) { return b.second == 2; });
  c->S.assign(m * m, 0.0);
  c->S_pivots.assign(m, 0);
  c->x_border.assign(m, 0.0);
  c->dense_pivots.assign(static_cast<std::size_t>(n), 0);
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

long bordered_lu_dense_fallbacks(SUNLinearSolver S) { return S && S->content ? content(S).fallbacks : -1; }

}  // namespace fesarm
