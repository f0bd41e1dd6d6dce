#include "arm_models/holzbaur2005/osim_function.h"

#include <stdexcept>

namespace fesarm {

OsimFunction OsimFunction::make_constant(double value) {
  OsimFunction f; f.kind = Kind::Constant; f.constant = value; return f;
}

OsimFunction OsimFunction::make_linear(double slope, double intercept) {
  OsimFunction f; f.kind = Kind::Linear; f.slope = slope; f.intercept = intercept; return f;
}

namespace {
void check_knots(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("spline: x and y have different lengths");
  if (x.size() < 2) throw std::invalid_argument("spline: needs at least 2 knots");
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1])) throw std::invalid_argument("spline: knots must be strictly increasing");
}
}  // namespace

// Forsythe, Malcolm & Moler (1977) SPLINE: the end conditions match the third
// derivative at each end to that of the cubic through the 4 end knots
// (n >= 4); n = 3 gives b0 = -d0 end rows with zero right-hand sides; n = 2 a line.
OsimFunction OsimFunction::make_fmm_spline(std::vector<double> xs, std::vector<double> ys) {
  check_knots(xs, ys);
  OsimFunction f; f.kind = Kind::Spline;
  const std::size_t n = xs.size();
  std::vector<double> b(n, 0.0), c(n, 0.0), d(n, 0.0);
  if (n == 2) {
    b[0] = b[1] = (ys[1] - ys[0]) / (xs[1] - xs[0]);
  } else {
    const std::size_t nm1 = n - 1;
    // Tridiagonal system for sigma (stored in c), diagonal b, off-diagonal d.
    d[0] = xs[1] - xs[0];
    c[1] = (ys[1] - ys[0]) / d[0];
    for (std::size_t i = 1; i < nm1; ++i) {
      d[i] = xs[i + 1] - xs[i];
      b[i] = 2.0 * (d[i - 1] + d[i]);
      c[i + 1] = (ys[i + 1] - ys[i]) / d[i];
      c[i] = c[i + 1] - c[i];
    }
    b[0] = -d[0];
    b[nm1] = -d[n - 2];
    c[0] = 0.0;
    c[nm1] = 0.0;
    if (n > 3) {
      c[0] = c[2] / (xs[3] - xs[1]) - c[1] / (xs[2] - xs[0]);
      c[nm1] = c[n - 2] / (xs[nm1] - xs[n - 3]) - c[n - 3] / (xs[n - 2] - xs[n - 4]);
      c[0] = c[0] * d[0] * d[0] / (xs[3] - xs[0]);
      c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (xs[nm1] - xs[n - 4]);
    }
    for (std::size_t i = 1; i < n; ++i) {  // forward elimination
      const double t = d[i - 1] / b[i - 1];
      b[i] -= t * d[i - 1];
      c[i] -= t * c[i - 1];
    }
    c[nm1] /= b[nm1];  // back substitution
    for (std::size_t j = 0; j < nm1; ++j) {
      const std::size_t i = n - 2 - j;
      c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }
    b[nm1] = (ys[nm1] - ys[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1]);
    for (std::size_t i = 0; i < nm1; ++i) {
      b[i] = (ys[i + 1] - ys[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
      d[i] = (c[i + 1] - c[i]) / d[i];
      c[i] = 3.0 * c[i];
    }
    c[nm1] = 3.0 * c[nm1];
    d[nm1] = d[n - 2];
  }
  f.x = std::move(xs); f.y = std::move(ys); f.b = std::move(b); f.c = std::move(c); f.d = std::move(d);
  return f;
}

// Natural cubic spline (zero second derivative at both ends).
OsimFunction OsimFunction::make_natural_spline(std::vector<double> xs, std::vector<double> ys) {
  check_knots(xs, ys);
  const std::size_t n = xs.size();
  if (n == 2) return make_fmm_spline(std::move(xs), std::move(ys));
  OsimFunction f; f.kind = Kind::Spline;
  std::vector<double> h(n - 1), m(n, 0.0);  // m = second derivatives
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = xs[i + 1] - xs[i];
  std::vector<double> diag(n, 1.0), rhs(n, 0.0), up(n, 0.0), lo(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    lo[i] = h[i - 1]; diag[i] = 2.0 * (h[i - 1] + h[i]); up[i] = h[i];
    rhs[i] = 6.0 * ((ys[i + 1] - ys[i]) / h[i] - (ys[i] - ys[i - 1]) / h[i - 1]);
  }
  for (std::size_t i = 1; i < n; ++i) {  // Thomas algorithm
    const double w = lo[i] / diag[i - 1];
    diag[i] -= w * up[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  m[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t j = n - 1; j-- > 0;) m[j] = (rhs[j] - up[j] * m[j + 1]) / diag[j];
  std::vector<double> b(n), c(n), d(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    b[i] = (ys[i + 1] - ys[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
    c[i] = 0.5 * m[i];
    d[i] = (m[i + 1] - m[i]) / (6.0 * h[i]);
  }
  b[n - 1] = b[n - 2] + 2.0 * c[n - 2] * h[n - 2] + 3.0 * d[n - 2] * h[n - 2] * h[n - 2];
  c[n - 1] = 0.0; d[n - 1] = 0.0;
  f.x = std::move(xs); f.y = std::move(ys); f.b = std::move(b); f.c = std::move(c); f.d = std::move(d);
  return f;
}

}  // namespace fesarm
