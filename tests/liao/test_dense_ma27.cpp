// fesarm's dense solver behind MA27's calling sequence (optimisation/dense_ma27.*),
// driven the way Ipopt's MA27 interface drives it (MA27I, MA27A, workspace of
// the recommended sizes, MA27B, MA27C per right-hand side), checked against
// an Eigen reference: solutions of random symmetric indefinite systems,
// the inertia, duplicates and both triangles, a singular matrix, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "optimisation/dense_ma27.h"

using namespace fesarm;

namespace {

struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;  // 1-based
  std::vector<double> val;
  void add(int i, int j, double v) {
    irn.push_back(i + 1);
    icn.push_back(j + 1);
    val.push_back(v);
  }
};

// The triplets of a symmetric matrix: every entry of the lower triangle
// once, in a random triangle, some split into two duplicates that sum to it.
Triplets triplets_of(const Eigen::MatrixXd& M, std::mt19937& rng) {
  Triplets t;
  t.n = static_cast<int>(M.rows());
  std::bernoulli_distribution coin(0.5);
  std::uniform_real_distribution<double> part(-1.0, 2.0);
  for (int c = 0; c < t.n; ++c)
    for (int r = c; r < t.n; ++r) {
      if (M(r, c) == 0) continue;
      const bool upper = coin(rng);
      const int i = upper ? c : r, j = upper ? r : c;
      if (coin(rng)) {
        const double p = part(rng) * M(r, c);
        t.add(i, j, p);
        t.add(j, i, M(r, c) - p);  // the duplicate in the other triangle
      } else {
        t.add(i, j, M(r, c));
      }
    }
  return t;
}

// Every nonzero entry of the lower triangle once (exact: no duplicates split).
Triplets lower_triangle_of(const Eigen::MatrixXd& A) {
  Triplets t;
  t.n = static_cast<int>(A.rows());
  for (int c = 0; c < t.n; ++c)
    for (int r = c; r < t.n; ++r)
      if (A(r, c) != 0) t.add(r, c, A(r, c));
  return t;
}

struct Factorised {
  int info1 = 0, info2 = 0, negative = 0;
  int n = 0, nsteps = 0, maxfrt = 0;
  std::vector<double> a;
  std::vector<int> iw;
  int icntl[kMa27IcntlLength];
  double cntl[kMa27CntlLength];
};

// MA27I + MA27A + MA27B as Ipopt's interface calls them
Factorised factorise(Triplets t) {
  Factorised f;
  f.n = t.n;
  fesarm_dense_ma27id(f.icntl, f.cntl);
  int nz = static_cast<int>(t.val.size());
  std::vector<int> ikeep(3 * t.n), iw1(2 * t.n);
  int liw = 2 * (2 * nz + 3 * t.n + 1), iflag = 0, info[kMa27InfoLength];
  std::vector<int> iw_analysis(liw);
  double ops = 0;
  fesarm_dense_ma27ad(&t.n, &nz, t.irn.data(), t.icn.data(), iw_analysis.data(), &liw, ikeep.data(), iw1.data(),
                      &f.nsteps, &iflag, f.icntl, f.cntl, info, &ops);
  REQUIRE(info[0] == 0);
  REQUIRE(info[4] >= nz);
  f.iw.assign(info[5], 0);
  f.a.assign(info[4], 0.0);
  std::copy(t.val.begin(), t.val.end(), f.a.begin());
  int la = static_cast<int>(f.a.size());
  liw = static_cast<int>(f.iw.size());
  fesarm_dense_ma27bd(&t.n, &nz, t.irn.data(), t.icn.data(), f.a.data(), &la, f.iw.data(), &liw, ikeep.data(),
                      &f.nsteps, &f.maxfrt, iw1.data(), f.icntl, f.cntl, info);
  f.info1 = info[0];
  f.info2 = info[1];
  f.negative = info[14];
  return f;
}

Eigen::VectorXd solve(Factorised& f, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  std::vector<double> w(std::max(1, f.maxfrt));
  std::vector<int> iw1(std::max(1, f.nsteps));
  int la = static_cast<int>(f.a.size()), liw = static_cast<int>(f.iw.size());
  fesarm_dense_ma27cd(&f.n, f.a.data(), &la, f.iw.data(), &liw, w.data(), &f.maxfrt, x.data(), iw1.data(),
                      &f.nsteps, f.icntl, f.cntl);
  return x;
}

// A random symmetric matrix with a chosen number of negative eigenvalues,
// eigenvalue magnitudes spread over `decades` decades.
Eigen::MatrixXd random_indefinite(int n, int negative, double decades, std::mt19937& rng) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = g(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = (i < negative ? -1.0 : 1.0) * std::pow(10.0, decades * (u(rng) - 0.5));
  Eigen::MatrixXd M = Q * d.asDiagonal() * Q.transpose();
  return 0.5 * (M + M.transpose());
}

}  // namespace

TEST_CASE("liao_dense_ma27_solves_random_symmetric_indefinite_systems_with_their_inertia", "[liao][ipopt][dense_ma27]") {
  std::mt19937 rng(20261225);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 30;
    const int negative = static_cast<int>(rng() % static_cast<unsigned>(n + 1));
    const Eigen::MatrixXd M = random_indefinite(n, negative, 6.0, rng);
    Factorised f = factorise(triplets_of(M, rng));
    INFO("trial " << trial << " n " << n);
    REQUIRE(f.info1 == 0);
    CHECK(f.negative == negative);
    Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    const Eigen::VectorXd x = solve(f, b);
    const Eigen::VectorXd x_ref = M.fullPivLu().solve(b);
    // backward-stable: the residual relative to |M| |x| (condition number here up to 1e6)
    const double residual = (M * x - b).norm() / (M.norm() * x.norm() + b.norm());
    CHECK(residual < 1e-13);
    CHECK((x - x_ref).norm() <= 1e-7 * x_ref.norm());
  }
}

TEST_CASE("liao_dense_ma27_equilibrates_badly_scaled_kkt_matrices", "[liao][ipopt][dense_ma27]") {
  // Ipopt's augmented system near a solution: [W + Sigma, J^T; J, -delta I]
  // with barrier terms Sigma from 1e-8 to 1e8; inertia (n, m, 0) for W + Sigma
  // positive definite on the null space of J.
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  const int nx = 17, m = 7, n = nx + m;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < nx; ++i) K(i, i) = std::pow(10.0, -8.0 + 16.0 * i / (nx - 1));
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < nx; ++c) K(nx + r, c) = K(c, nx + r) = g(rng);
  Factorised f = factorise(triplets_of(K, rng));
  REQUIRE(f.info1 == 0);
  CHECK(f.negative == m);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  const Eigen::VectorXd x = solve(f, b);
  const Eigen::VectorXd x_ref = K.fullPivLu().solve(b);
  CHECK((x - x_ref).norm() <= 1e-8 * x_ref.norm());
}

TEST_CASE("liao_dense_ma27_sums_duplicates_and_ignores_out_of_range_entries_with_a_warning", "[liao][ipopt][dense_ma27]") {
  // [[4, 1], [1, -3]] given as 4 = 1 + 3 on the diagonal, the off-diagonal once per triangle
  Triplets t;
  t.n = 2;
  t.add(0, 0, 1.0);
  t.add(0, 0, 3.0);
  t.add(0, 1, 0.25);
  t.add(1, 0, 0.75);
  t.add(1, 1, -3.0);
  Factorised f = factorise(t);
  REQUIRE(f.info1 == 0);
  CHECK(f.negative == 1);
  const Eigen::VectorXd x = solve(f, Eigen::Vector2d(5.0, -2.0));  // exact solution (1, 1)
  CHECK(x(0) == Approx(1.0).epsilon(1e-14));
  CHECK(x(1) == Approx(1.0).epsilon(1e-14));
  // an index beyond N: MA27's warning INFO(1) = 1, INFO(2) = how many, the entry ignored
  Triplets bad = t;
  bad.irn.push_back(3);
  bad.icn.push_back(1);
  bad.val.push_back(100.0);
  int n = 2, nz = static_cast<int>(bad.val.size()), liw = 20, iflag = 0, nsteps = 0, info[kMa27InfoLength];
  int icntl[kMa27IcntlLength], ikeep[6], iw1[4], iw[20];
  double cntl[kMa27CntlLength], ops;
  fesarm_dense_ma27id(icntl, cntl);
  fesarm_dense_ma27ad(&n, &nz, bad.irn.data(), bad.icn.data(), iw, &liw, ikeep, iw1, &nsteps, &iflag, icntl, cntl,
                      info, &ops);
  CHECK(info[0] == 1);
  CHECK(info[1] == 1);
}

TEST_CASE("liao_dense_ma27_reports_a_singular_matrix_with_its_rank", "[liao][ipopt][dense_ma27]") {
  // T diag(2, -1, 4, 0) T^T with the last row of T = row 1 + row 2: rank 3,
  // inertia (2, 1, 1); and a rank-2 matrix of repeated rows, inertia (1, 1, 2)
  Eigen::Matrix4d M;
  M << 2, 0, 0, 2,
       0, -1, 0, -1,
       0, 0, 4, 0,
       2, -1, 0, 1;
  Eigen::Matrix4d R;
  R << 1, 2, 1, 2,
       2, -3, 2, -3,
       1, 2, 1, 2,
       2, -3, 2, -3;
  for (int k = 0; k < 2; ++k) {
    Factorised f = factorise(lower_triangle_of(k == 0 ? M : R));
    INFO("matrix " << k);
    CHECK(f.info1 == 3);
    CHECK(f.info2 == (k == 0 ? 3 : 2));  // INFO(2): the rank
    CHECK(f.negative == 1);
  }
  // all zero: rank 0
  Triplets z;
  z.n = 3;
  z.add(0, 0, 0.0);
  z.add(2, 1, 0.0);
  Factorised fz = factorise(z);
  CHECK(fz.info1 == 3);
  CHECK(fz.info2 == 0);
  CHECK(fz.negative == 0);
  // nearly singular but not within N eps of the largest entry: regular
  Eigen::Matrix4d N = M;
  N(3, 3) += 1e-9;
  Factorised fn = factorise(lower_triangle_of(N));
  CHECK(fn.info1 == 0);
  CHECK(fn.negative == 1);
}

TEST_CASE("liao_dense_ma27_refuses_bad_sizes_workspace_and_non_finite_entries", "[liao][ipopt][dense_ma27]") {
  int icntl[kMa27IcntlLength], info[kMa27InfoLength], ikeep[3], iw1[2], iw[8], nsteps = 0, iflag = 0, liw = 8;
  double cntl[kMa27CntlLength], ops = 0;
  fesarm_dense_ma27id(icntl, cntl);
  int irn[1] = {1}, icn[1] = {1};
  int n = 0, nz = 1;
  fesarm_dense_ma27ad(&n, &nz, irn, icn, iw, &liw, ikeep, iw1, &nsteps, &iflag, icntl, cntl, info, &ops);
  CHECK(info[0] == -1);
  n = 1;
  nz = -1;
  fesarm_dense_ma27ad(&n, &nz, irn, icn, iw, &liw, ikeep, iw1, &nsteps, &iflag, icntl, cntl, info, &ops);
  CHECK(info[0] == -2);
  nz = 1;
  fesarm_dense_ma27ad(&n, &nz, irn, icn, iw, &liw, ikeep, iw1, &nsteps, &iflag, icntl, cntl, info, &ops);
  REQUIRE(info[0] == 0);
  const int la_needed = info[4], liw_needed = info[5];
  std::vector<double> a(la_needed, 0.0);
  int maxfrt = 0;
  // too small: -3 (LIW) / -4 (LA) with the length needed
  int la = la_needed, liw_small = liw_needed - 1;
  fesarm_dense_ma27bd(&n, &nz, irn, icn, a.data(), &la, iw, &liw_small, ikeep, &nsteps, &maxfrt, iw1, icntl, cntl,
                      info);
  CHECK(info[0] == -3);
  CHECK(info[1] == liw_needed);
  int la_small = la_needed - 1;
  liw = liw_needed;
  fesarm_dense_ma27bd(&n, &nz, irn, icn, a.data(), &la_small, iw, &liw, ikeep, &nsteps, &maxfrt, iw1, icntl, cntl,
                      info);
  CHECK(info[0] == -4);
  CHECK(info[1] == la_needed);
  // a NaN entry: -5, never a factor
  a[0] = std::nan("");
  fesarm_dense_ma27bd(&n, &nz, irn, icn, a.data(), &la, iw, &liw, ikeep, &nsteps, &maxfrt, iw1, icntl, cntl, info);
  CHECK(info[0] == -5);
  // finite duplicates whose sum overflows: -5 as well
  {
    int irn2[2] = {1, 1}, icn2[2] = {1, 1}, nz2 = 2;
    std::vector<double> a2(la_needed + 1, 0.0);
    a2[0] = a2[1] = 1e308;
    int la2 = static_cast<int>(a2.size());
    fesarm_dense_ma27bd(&n, &nz2, irn2, icn2, a2.data(), &la2, iw, &liw, ikeep, &nsteps, &maxfrt, iw1, icntl, cntl,
                        info);
    CHECK(info[0] == -5);
  }
  // a solve without a factorisation: NaN, not a number that looks right
  double rhs[1] = {1.0}, w[1];
  fesarm_dense_ma27cd(&n, a.data(), &la, iw, &liw, w, &maxfrt, rhs, iw1, &nsteps, icntl, cntl);
  CHECK(std::isnan(rhs[0]));
}
