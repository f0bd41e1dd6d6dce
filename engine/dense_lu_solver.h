#pragma once
// fesarm's dense direct linear solver for CVODE and IDA (the Newton systems
// M = I - gamma J, or dF/dy + cj dF/dy').
//
// It does what SUNDIALS' SUNLinSol_Dense does, operation for operation, so
// the results are bit for bit the same (tests/test_dense_lu_solver.cpp
// checks the factors, the solutions and whole integrations): LU with partial
// pivoting by columns (the first row of largest |a_ik| is the pivot, rows are
// swapped across the whole matrix, the multipliers are scaled by the
// reciprocal of the pivot), then the row permutation, forward substitution
// with the unit lower factor and back substitution with the upper one.
//
// Why it exists: speed. SUNDIALS' kernels reach the matrix through an array
// of column pointers; these loops run over the contiguous column-major
// storage of the same SUNDIALS dense matrix, with the columns and the
// right-hand side declared not to alias, and take 9-10 % less CPU per
// Jagodnik cost evaluation (bench/RESULTS.md).
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace fesarm {

// A SUNLinearSolver for SUNDIALS dense matrices. Returns nullptr if A is not
// a square dense matrix whose size is y's length (as SUNLinSol_Dense does).
// Free it with SUNLinSolFree.
SUNLinearSolver make_dense_lu_solver(N_Vector y, SUNMatrix A, SUNContext ctx);

// The two kernels, on an n x n column-major array a (a[j*n + i] = a_ij).
// dense_lu_factor overwrites a with L (unit diagonal, below) and U, writes
// the row swapped with row k at step k into pivots[k], and returns 0, or
// k + 1 if the k-th pivot is exactly zero (it stops there).
sunindextype dense_lu_factor(double* a, sunindextype n, sunindextype* pivots);
// Solves A x = b in place in b with the factors of dense_lu_factor.
void dense_lu_solve(const double* a, sunindextype n, const sunindextype* pivots, double* b);

}  // namespace fesarm
