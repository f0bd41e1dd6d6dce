// fesarm's dense LU linear solver (engine/dense_lu_solver.h) against
// SUNDIALS' SUNLinSol_Dense: the same factors, pivots, flags and solutions
// bit for bit, and therefore the same CVODE and IDA integrations.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "arm_models/jagodnik2010_arm.h"
#include "engine/dense_lu_solver.h"
#include "engine/pd_controller.h"
#include "engine/simulate.h"
#include "engine/trajectory.h"
#include "studies/jagodnik2010/controller_structure.h"

using namespace fesarm;

namespace {

bool same_bits(const double* a, const double* b, long n) {
  return std::memcmp(a, b, static_cast<std::size_t>(n) * sizeof(double)) == 0;
}

// One dense system solved by both solvers through the SUNLinearSolver API.
struct Pair {
  SUNContext ctx = nullptr;
  long n;
  N_Vector b, x_ours, x_sundials;
  SUNMatrix A_ours, A_sundials;
  SUNLinearSolver ours, sundials;
  explicit Pair(long n_) : n(n_) {
    SUNContext_Create(nullptr, &ctx);
    b = N_VNew_Serial(n, ctx);
    x_ours = N_VNew_Serial(n, ctx);
    x_sundials = N_VNew_Serial(n, ctx);
    A_ours = SUNDenseMatrix(n, n, ctx);
    A_sundials = SUNDenseMatrix(n, n, ctx);
    ours = make_dense_lu_solver(b, A_ours, ctx);
    sundials = SUNLinSol_Dense(b, A_sundials, ctx);
  }
  ~Pair() {
    SUNLinSolFree(ours);
    SUNLinSolFree(sundials);
    SUNMatDestroy(A_ours);
    SUNMatDestroy(A_sundials);
    N_VDestroy(b);
    N_VDestroy(x_ours);
    N_VDestroy(x_sundials);
    SUNContext_Free(&ctx);
  }
  void set_matrix(const std::vector<double>& a_colmajor) {
    std::memcpy(SUNDenseMatrix_Data(A_ours), a_colmajor.data(), a_colmajor.size() * sizeof(double));
    std::memcpy(SUNDenseMatrix_Data(A_sundials), a_colmajor.data(), a_colmajor.size() * sizeof(double));
  }
};

}  // namespace

TEST_CASE("dense LU: factors and solutions bit-identical to SUNLinSol_Dense", "[integrator][linear_solver]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (long n : {1L, 2L, 3L, 7L, 16L, 17L, 40L}) {
    Pair p(n);
    REQUIRE(p.ours != nullptr);
    REQUIRE(SUNLinSolGetType(p.ours) == SUNLINEARSOLVER_DIRECT);
    REQUIRE(SUNLinSolInitialize(p.ours) == SUNLS_SUCCESS);
    REQUIRE(SUNLinSolInitialize(p.sundials) == SUNLS_SUCCESS);
    for (int trial = 0; trial < 50; ++trial) {
      INFO("n = " << n << ", trial " << trial);
      // Newton-like matrices I - gamma J with a random J, every other trial
      // badly scaled by rows so that partial pivoting swaps rows.
      std::vector<double> a(static_cast<std::size_t>(n * n));
      const double gamma = trial % 2 ? 1e3 : 0.05;
      for (long j = 0; j < n; ++j)
        for (long i = 0; i < n; ++i)
          a[static_cast<std::size_t>(j * n + i)] = (i == j ? 1.0 : 0.0) - gamma * U(rng) * (trial % 2 ? (i + 1.0) : 1.0);
      p.set_matrix(a);
      REQUIRE(SUNLinSolSetup(p.ours, p.A_ours) == SUNLinSolSetup(p.sundials, p.A_sundials));
      CHECK(SUNLinSolLastFlag(p.ours) == SUNLinSolLastFlag(p.sundials));
      CHECK(same_bits(SUNDenseMatrix_Data(p.A_ours), SUNDenseMatrix_Data(p.A_sundials), n * n));
      for (long i = 0; i < n; ++i) N_VGetArrayPointer(p.b)[i] = U(rng);
      REQUIRE(SUNLinSolSolve(p.ours, p.A_ours, p.x_ours, p.b, 0.0) == SUNLS_SUCCESS);
      REQUIRE(SUNLinSolSolve(p.sundials, p.A_sundials, p.x_sundials, p.b, 0.0) == SUNLS_SUCCESS);
      CHECK(same_bits(N_VGetArrayPointer(p.x_ours), N_VGetArrayPointer(p.x_sundials), n));
      // And it is a solution: residual |A x - b| small (from the unfactored a).
      double worst = 0.0;
      for (long i = 0; i < n; ++i) {
        double r = -N_VGetArrayPointer(p.b)[i];
        for (long j = 0; j < n; ++j) r += a[static_cast<std::size_t>(j * n + i)] * N_VGetArrayPointer(p.x_ours)[j];
        worst = std::max(worst, std::abs(r));
      }
      CHECK(worst < 1e-8 * gamma * static_cast<double>(n));
    }
  }
}

TEST_CASE("dense LU: a singular matrix fails like SUNLinSol_Dense", "[integrator][linear_solver]") {
  Pair p(5);
  std::vector<double> a(25, 0.0);
  for (long j = 0; j < 5; ++j)
    for (long i = 0; i < 5; ++i) a[static_cast<std::size_t>(j * 5 + i)] = j == 2 ? 0.0 : 1.0 + i * j + (i == j);
  p.set_matrix(a);
  const int ours = SUNLinSolSetup(p.ours, p.A_ours);
  CHECK(ours == SUNLS_LUFACT_FAIL);  // recoverable: the integrator retries
  CHECK(ours == SUNLinSolSetup(p.sundials, p.A_sundials));
  CHECK(SUNLinSolLastFlag(p.ours) == SUNLinSolLastFlag(p.sundials));  // the failing column + 1
  CHECK(same_bits(SUNDenseMatrix_Data(p.A_ours), SUNDenseMatrix_Data(p.A_sundials), 25));
}

TEST_CASE("dense LU: refuses matrices it cannot factor", "[integrator][linear_solver]") {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(3, ctx);
  SUNMatrix rectangular = SUNDenseMatrix(3, 2, ctx);
  SUNMatrix wrong_size = SUNDenseMatrix(4, 4, ctx);
  CHECK(make_dense_lu_solver(y, rectangular, ctx) == nullptr);
  CHECK(make_dense_lu_solver(y, wrong_size, ctx) == nullptr);
  SUNMatDestroy(rectangular);
  SUNMatDestroy(wrong_size);
  N_VDestroy(y);
  SUNContext_Free(&ctx);

  IntegratorSettings s;
  s.linear_solver = "klu";
  CHECK_THROWS_WITH(validate(s), Catch::Contains("'klu'") && Catch::Contains("dense_lu"));
}

TEST_CASE("dense LU: Jagodnik movements integrate bit-identically with either solver",
          "[integrator][linear_solver][arm]") {
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  auto model = build_model(make_jagodnik2010_arm(Jagodnik2010ArmOptions{}, registry));
  // The 2-parameter controller at the study's first CMA-ES optimum, on a
  // (20, 20) -> (80, 80) degree reach.
  const Eigen::MatrixXd G = gain_matrix(GainStructure::shared2, Eigen::Vector2d(0.956, 0.136));
  const double deg = 3.14159265358979323846 / 180.0;
  PDController pd(G, Eigen::Vector2d(80 * deg, 80 * deg));
  InitialCondition ic;
  ic.q_rad = Eigen::Vector2d(20 * deg, 20 * deg);
  for (const char* method : {"cvode", "ida"}) {
    INFO(method);
    std::vector<Trajectory> runs;
    std::vector<IntegratorStats> stats;
    for (const char* solver : {"dense_lu", "sundials_dense"}) {
      SimulationSettings s;
      s.duration_s = 2.0;
      s.output_interval_s = 0.01;
      s.integrator.method = method;
      s.integrator.linear_solver = solver;
      TrajectoryRecorder rec(*model);
      stats.push_back(simulate(*model, pd, ic, s, &rec).integrator);
      runs.push_back(rec.trajectory());
    }
    REQUIRE(stats[0].steps > 100);  // a real movement, many Newton solves
    CHECK(stats[0].steps == stats[1].steps);
    CHECK(stats[0].rhs_evaluations == stats[1].rhs_evaluations);
    CHECK(stats[0].jacobian_evaluations == stats[1].jacobian_evaluations);
    CHECK(stats[0].nonlinear_convergence_failures == stats[1].nonlinear_convergence_failures);
    REQUIRE(runs[0].rows.size() == runs[1].rows.size());
    long differing = 0;
    for (std::size_t r = 0; r < runs[0].rows.size(); ++r)
      if (runs[0].rows[r].size() != runs[1].rows[r].size() ||
          !same_bits(runs[0].rows[r].data(), runs[1].rows[r].data(),
                     static_cast<long>(runs[0].rows[r].size())))
        ++differing;
    CHECK(differing == 0);
    // The movement reaches the target (so the solves mattered).
    const int phi1 = runs[0].column("shoulder_angle");
    REQUIRE(phi1 >= 0);
    CHECK(runs[0].rows.back()[static_cast<std::size_t>(phi1)] > 60 * deg);
  }
}
