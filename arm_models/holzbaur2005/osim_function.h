#pragma once
// The OpenSim functions used by the .osim file (format 10902), evaluated for
// any scalar type (double or Dual):
//   Constant                 y = c
//   LinearFunction           y = a x + b          (<coefficients> a b)
//   NaturalCubicSpline       SIMM spline of OpenSim 1.x/2.x: cubic spline
//                            with Forsythe-Malcolm-Moler end conditions
//                            (Forsythe, Malcolm & Moler 1977, "Computer
//                            Methods for Mathematical Computations", sec. 4.4,
//                            routine SPLINE), linear extrapolation outside the
//                            knots; 2 knots = a line.
//   natCubicSpline           natural cubic spline (muscle curves of the
//                            <defaults> block), linear extrapolation.
#include <string>
#include <vector>

#include "arm_models/holzbaur2005/dual.h"

namespace fesarm {

struct OsimFunction {
  enum class Kind { Constant, Linear, Spline };
  Kind kind = Kind::Constant;
  double constant = 0.0;
  double slope = 0.0, intercept = 0.0;
  // Spline: y(x) = y_i + b_i dx + c_i dx^2 + d_i dx^3 on [x_i, x_{i+1}).
  std::vector<double> x, y, b, c, d;

  static OsimFunction make_constant(double value);
  static OsimFunction make_linear(double slope, double intercept);
  // Throws std::invalid_argument (fewer than 2 knots, non-increasing x).
  static OsimFunction make_fmm_spline(std::vector<double> x, std::vector<double> y);
  static OsimFunction make_natural_spline(std::vector<double> x, std::vector<double> y);

  template <class T>
  T operator()(const T& xq) const {
    switch (kind) {
      case Kind::Constant: return T(constant);
      case Kind::Linear: return slope * xq + intercept;
      case Kind::Spline: break;
    }
    const double xv = value_of(xq);
    const std::size_t n = x.size();
    if (xv <= x[0]) return y[0] + b[0] * (xq - x[0]);                 // linear extrapolation
    if (xv >= x[n - 1]) return y[n - 1] + b[n - 1] * (xq - x[n - 1]);
    std::size_t lo = 0, hi = n - 1;  // bisection: x[lo] <= xv < x[hi]
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (xv >= x[mid]) lo = mid; else hi = mid;
    }
    const T dx = xq - x[lo];
    return y[lo] + dx * (b[lo] + dx * (c[lo] + dx * d[lo]));
  }
};

}  // namespace fesarm
