// The bordered block-diagonal solver (engine/bordered_lu_solver.h): its
// solutions against the dense LU's on bordered matrices (compile-time shape
// of the Jagodnik arm and a run-time shape with border states at both ends),
// and its dense fallback for coupled blocks and small block pivots.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/bordered_lu_solver.h"
#include "engine/dense_lu_solver.h"

using namespace fesarm;

namespace {

using Blocks = std::vector<std::pair<int, int>>;

// A = I - gamma J with J bordered block diagonal: full border rows and
// columns, blocks coupled only through the border.
std::vector<double> bordered_matrix(int n, const Blocks& blocks, std::mt19937& rng, double gamma) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<int> block_of(static_cast<std::size_t>(n), -1);
  for (std::size_t i = 0; i < blocks.size(); ++i)
    for (int j = blocks[i].first; j < blocks[i].first + blocks[i].second; ++j) block_of[static_cast<std::size_t>(j)] = int(i);
  std::vector<double> a(static_cast<std::size_t>(n * n), 0.0);
  for (int j = 0; j < n; ++j)
    for (int r = 0; r < n; ++r) {
      const int bj = block_of[static_cast<std::size_t>(j)], br = block_of[static_cast<std::size_t>(r)];
      if (bj >= 0 && br >= 0 && bj != br) continue;
      a[static_cast<std::size_t>(j * n + r)] = (r == j ? 1.0 : 0.0) - gamma * u(rng);
    }
  return a;
}

// Solves A x = b with the bordered solver and with the dense LU.
struct Solve {
  std::vector<double> bordered, dense;
  long fallbacks = 0;
  int setup_flag = 0;
};

Solve solve_both(const std::vector<double>& a, const std::vector<double>& b, const Blocks& blocks) {
  const long n = static_cast<long>(b.size());
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector vb = N_VNew_Serial(n, ctx), vx = N_VNew_Serial(n, ctx);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver S = make_bordered_lu_solver(vb, A, ctx, blocks);
  REQUIRE(S != nullptr);
  std::memcpy(SUNDenseMatrix_Data(A), a.data(), a.size() * sizeof(double));
  std::memcpy(N_VGetArrayPointer(vb), b.data(), b.size() * sizeof(double));
  Solve out;
  out.setup_flag = SUNLinSolSetup(S, A);
  REQUIRE(SUNLinSolSolve(S, A, vx, vb, 0.0) == SUNLS_SUCCESS);
  const double* x = N_VGetArrayPointer(vx);
  out.bordered.assign(x, x + n);
  out.fallbacks = bordered_lu_dense_fallbacks(S);
  SUNLinSolFree(S);
  SUNMatDestroy(A);
  N_VDestroy(vb);
  N_VDestroy(vx);
  SUNContext_Free(&ctx);
  std::vector<double> lu = a;
  std::vector<sunindextype> piv(static_cast<std::size_t>(n));
  REQUIRE(dense_lu_factor(lu.data(), n, piv.data()) == 0);
  out.dense = b;
  dense_lu_solve(lu.data(), n, piv.data(), out.dense.data());
  return out;
}

double max_rel_diff(const std::vector<double>& x, const std::vector<double>& y) {
  double scale = 0.0, d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    scale = std::max(scale, std::fabs(y[i]));
    d = std::max(d, std::fabs(x[i] - y[i]));
  }
  return d / scale;
}

std::vector<double> random_vector(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> b(static_cast<std::size_t>(n));
  for (double& v : b) v = u(rng);
  return b;
}

}  // namespace

TEST_CASE("bordered LU: the arm's shape (border 4, six 2-state blocks) solves as the dense LU", "[integrator][linear_solver]") {
  const Blocks blocks{{4, 2}, {6, 2}, {8, 2}, {10, 2}, {12, 2}, {14, 2}};
  std::mt19937 rng(7);
  for (double gamma : {1e-4, 1e-2, 0.3, 3.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const auto a = bordered_matrix(16, blocks, rng, gamma);
      const auto b = random_vector(16, rng);
      const Solve s = solve_both(a, b, blocks);
      CHECK(s.fallbacks == 0);
      CHECK(max_rel_diff(s.bordered, s.dense) < 1e-10);
    }
  }
}

TEST_CASE("bordered LU: run-time shape with border states at both ends and uneven blocks", "[integrator][linear_solver]") {
  const Blocks blocks{{2, 3}, {5, 1}, {6, 4}, {10, 2}};  // border: 0, 1, 12, 13, 14
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const auto a = bordered_matrix(15, blocks, rng, 0.5);
    const auto b = random_vector(15, rng);
    const Solve s = solve_both(a, b, blocks);
    CHECK(s.fallbacks == 0);
    CHECK(max_rel_diff(s.bordered, s.dense) < 1e-9);
  }
}

TEST_CASE("bordered LU: coupled blocks or a small block pivot fall back to the dense LU, bit for bit", "[integrator][linear_solver]") {
  const Blocks blocks{{4, 2}, {6, 2}, {8, 2}, {10, 2}, {12, 2}, {14, 2}};
  std::mt19937 rng(3);
  auto a = bordered_matrix(16, blocks, rng, 0.2);
  const auto b = random_vector(16, rng);
  auto coupled = a;
  coupled[static_cast<std::size_t>(7 * 16 + 12)] = 1e-3;  // block (6..7) column into block (12..13) row
  Solve s = solve_both(coupled, b, blocks);
  CHECK(s.fallbacks == 1);
  CHECK(std::memcmp(s.bordered.data(), s.dense.data(), 16 * sizeof(double)) == 0);
  auto small_pivot = a;  // block (8..9) singular to 1e-12: pivoting across blocks needed
  small_pivot[static_cast<std::size_t>(8 * 16 + 8)] = 1.0;
  small_pivot[static_cast<std::size_t>(8 * 16 + 9)] = 1.0;
  small_pivot[static_cast<std::size_t>(9 * 16 + 8)] = 1.0;
  small_pivot[static_cast<std::size_t>(9 * 16 + 9)] = 1.0 + 1e-12;
  s = solve_both(small_pivot, b, blocks);
  CHECK(s.fallbacks == 1);
  CHECK(std::memcmp(s.bordered.data(), s.dense.data(), 16 * sizeof(double)) == 0);
}

TEST_CASE("bordered LU: invalid block lists are refused", "[integrator][linear_solver]") {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(8, ctx);
  SUNMatrix A = SUNDenseMatrix(8, 8, ctx);
  CHECK(make_bordered_lu_solver(y, A, ctx, {{2, 5}}) == nullptr);          // block larger than 4
  CHECK(make_bordered_lu_solver(y, A, ctx, {{2, 2}, {3, 2}}) == nullptr);  // overlapping
  CHECK(make_bordered_lu_solver(y, A, ctx, {{7, 2}}) == nullptr);          // past the end
  CHECK(make_bordered_lu_solver(y, A, ctx, {{0, 4}, {4, 4}}) == nullptr);  // no border
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}
