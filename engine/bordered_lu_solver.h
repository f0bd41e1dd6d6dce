#pragma once
// A direct linear solver for CVODE's Newton systems A = I - gamma J whose
// Jacobian is bordered block diagonal (issue 26): the states split into a
// few "border" states (the arm's q and u, the controller's states), whose
// columns and rows may be full, and small diagonal blocks (one per muscle)
// that couple to each other only through the border. For the Jagodnik arm:
// a muscle's states move only its own derivatives and, through its force,
// udot (engine/arm_system_jacobian.cpp), so A(block i, block k) = 0, i != k.
//
// Block elimination (the Schur complement on the border, e.g. Golub & Van
// Loan, Matrix Computations, 4th ed., sec. 3.2.12 / 4.5):
//   D_i = A(i, i) factored by LU with partial pivoting within the block,
//   W_i = D_i^-1 A(i, border),
//   S   = A(border, border) - sum_i A(border, i) W_i, factored by
//         engine/dense_lu_solver.h's LU with partial pivoting;
//   solve: y_i = D_i^-1 b_i, x_B = S^-1 (b_B - sum_i A(border, i) y_i),
//          x_i = y_i - W_i x_B.
// For 16 states (4 border, 6 blocks of 2) that is ~1/4 of the dense LU's
// operations per solve and ~1/6 per factorisation.
//
// Checked, not trusted: at every setup the solver checks that the blocks
// are exactly uncoupled and that each block's pivots are not small
// (|pivot| >= 1e-8 max |entry of the block|); otherwise that matrix is
// factored and solved by the dense LU (dense_lu_solver.h), so any matrix
// gets a pivoted factorisation. Rounding differs from the dense LU's (a
// different elimination order), not the solution beyond it.
#include <utility>
#include <vector>

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace fesarm {

// blocks: (first index, size) of each diagonal block, disjoint, sizes 1..4;
// every other index is a border state. Returns nullptr if A is not a square
// dense matrix of y's length or the blocks are not valid. Free with
// SUNLinSolFree.
SUNLinearSolver make_bordered_lu_solver(N_Vector y, SUNMatrix A, SUNContext ctx,
                                        const std::vector<std::pair<int, int>>& blocks);

// Setups since creation that fell back to the dense LU (for tests).
long bordered_lu_dense_fallbacks(SUNLinearSolver S);

}  // namespace fesarm
