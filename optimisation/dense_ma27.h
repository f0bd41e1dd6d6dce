#pragma once
// fesarm's own dense symmetric-indefinite solver behind the calling sequence
// of HSL's MA27 (the four Fortran routines MA27I/A/B/C, double precision,
// arguments by pointer, 1-based triplet indices), so that Ipopt 3.11's MA27
// interface (`linear_solver ma27`) drives it: Debian's Ipopt is built with
// the linear-solver loader, and `LSL_setMA27` hands it these four functions
// (optimisation/ipopt_problem.cpp). No HSL code is used or loaded.
//
// The method (docs/liao_stability.md, "Dense linear solver"):
//   MA27A (analysis): checks N, NZ and the indices; returns the storage the
//     factorisation needs (INFO(5) reals, INFO(6) integers), NSTEPS = 1.
//   MA27B (factorisation): assembles the dense N x N matrix from the triplets
//     (either triangle, duplicates summed, out-of-range entries ignored),
//     scales it symmetrically, A_s = S A S with S diagonal powers of two
//     (Ruiz's max-norm equilibration, exact in floating point), factorises
//     P A_s P^T = L D L^T by Bunch-Kaufman pivoting (LAPACK dsytrf, 1x1 and
//     2x2 blocks in D), and counts the inertia from D: INFO(15) = number of
//     negative eigenvalues (Sylvester: A and D have the same inertia);
//     an eigenvalue of a block of D with |lambda| <= tol is a zero one, with
//     tol = CNTL(3) * max|A_s| (CNTL(3) <= 0: N * machine epsilon); any zero
//     one makes INFO(1) = 3 (rank deficient) and INFO(2) = the rank.
//     Everything the solve needs lives in the caller's A and IW arrays (the
//     triplet values A(1..NZ) are kept as given): no state of its own, so
//     concurrent factorisations of different arrays are independent.
//   MA27C (solve): x = S (L D L^T)^-1 S b in place (LAPACK dsytrs).
// Differences from MA27: CNTL(1) (MA27's threshold for sparsity pivoting)
// is read but has no effect (Bunch-Kaufman's pivot rule is fixed); error
// messages are never printed (ICNTL(1), ICNTL(2) unused); IKEEP is filled
// with the identity order; the matrix is stored dense, so N is limited to
// what fits a 32-bit LA (N <= 4000; INFO(1) = -1 beyond).
//
// INFO(1) values: 0 success; 1 (MA27A/B) some index out of range, the entry
// ignored, INFO(2) = their count (MA27's warning); 3 (MA27B) rank deficient;
// -1 N out of range; -2 NZ < 0 (or the storage beyond a 32-bit LA); -3 LIW
// too small, -4 LA too small (INFO(2) = the length needed); -5 (MA27B) a
// non-finite matrix entry. MA27C without a factorisation of that N (IW not
// written by MA27B) returns NaN in RHS.

extern "C" {

void fesarm_dense_ma27id(int* ICNTL, double* CNTL);

void fesarm_dense_ma27ad(int* N, int* NZ, const int* IRN, const int* ICN, int* IW, int* LIW, int* IKEEP, int* IW1,
                         int* NSTEPS, int* IFLAG, int* ICNTL, double* CNTL, int* INFO, double* OPS);

void fesarm_dense_ma27bd(int* N, int* NZ, const int* IRN, const int* ICN, double* A, int* LA, int* IW, int* LIW,
                         int* IKEEP, int* NSTEPS, int* MAXFRT, int* IW1, int* ICNTL, double* CNTL, int* INFO);

void fesarm_dense_ma27cd(int* N, double* A, int* LA, int* IW, int* LIW, double* W, int* MAXFRT, double* RHS,
                         int* IW1, int* NSTEPS, int* ICNTL, double* CNTL);

}  // extern "C"

namespace fesarm {

// Lengths of the ICNTL / CNTL / INFO arrays of the MA27 calling sequence.
inline constexpr int kMa27IcntlLength = 30;
inline constexpr int kMa27CntlLength = 5;
inline constexpr int kMa27InfoLength = 20;

}  // namespace fesarm
