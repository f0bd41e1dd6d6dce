#pragma once
// Forward-mode automatic differentiation: a value and its N partial
// derivatives. Nesting (Dual<Dual<double, N>, N>) gives exact second
// derivatives. Used to differentiate the kinematics and muscle paths
// exactly: moment arms r = -dL/dq (first derivatives) and dR/dq (second).
// Branches (wrap engagement, conditional points) are taken on the value.
#include <array>
#include <cmath>
#include <type_traits>

namespace fesarm {

template <class T, int N>
struct Dual {
  T v{};
  std::array<T, N> d{};

  Dual() = default;
  Dual(double x) : v(x) { d.fill(T(0.0)); }  // NOLINT(implicit): constants
  template <class U = T, std::enable_if_t<!std::is_same<U, double>::value, int> = 0>
  Dual(const T& x) : v(x) { d.fill(T(0.0)); }  // NOLINT
  // A variable: value x, unit derivative in direction i.
  static Dual variable(const T& x, int i) {
    Dual r(x);
    r.d[static_cast<std::size_t>(i)] = T(1.0);
    return r;
  }
  Dual& operator+=(const Dual& b) { v += b.v; for (int i = 0; i < N; ++i) d[i] += b.d[i]; return *this; }
  Dual& operator-=(const Dual& b) { v -= b.v; for (int i = 0; i < N; ++i) d[i] -= b.d[i]; return *this; }
  Dual& operator*=(const Dual& b) { *this = *this * b; return *this; }
  Dual& operator/=(const Dual& b) { *this = *this / b; return *this; }
  Dual& operator*=(double s) { v *= s; for (auto& x : d) x *= s; return *this; }

  friend Dual operator+(Dual a, const Dual& b) { return a += b; }
  friend Dual operator-(Dual a, const Dual& b) { return a -= b; }
  friend Dual operator-(const Dual& a) { Dual r; r.v = -a.v; for (int i = 0; i < N; ++i) r.d[i] = -a.d[i]; return r; }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r; r.v = a.v * b.v;
    for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
    return r;
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    Dual r; r.v = a.v / b.v;
    const T inv = T(1.0) / b.v;
    for (int i = 0; i < N; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) * inv;
    return r;
  }
  friend Dual operator+(Dual a, double b) { a.v += b; return a; }
  friend Dual operator+(double b, Dual a) { a.v += b; return a; }
  friend Dual operator-(Dual a, double b) { a.v -= b; return a; }
  friend Dual operator-(double b, const Dual& a) { return Dual(b) - a; }
  friend Dual operator*(Dual a, double s) { a *= s; return a; }
  friend Dual operator*(double s, Dual a) { a *= s; return a; }
  friend Dual operator/(Dual a, double s) { a *= 1.0 / s; return a; }
  friend Dual operator/(double s, const Dual& a) { return Dual(s) / a; }
};

inline double value_of(double x) { return x; }
template <class T, int N>
double value_of(const Dual<T, N>& x) { return value_of(x.v); }

// Set the plain value of x (the innermost v), keep every derivative: the
// value of a root found in double, its derivatives from Newton steps in T.
inline void set_value(double& x, double v) { x = v; }
template <class T, int N>
void set_value(Dual<T, N>& x, double v) { set_value(x.v, v); }

// f(a) with f'(a.v) = df: chain rule.
template <class T, int N>
Dual<T, N> chain(const Dual<T, N>& a, const T& f, const T& df) {
  Dual<T, N> r; r.v = f;
  for (int i = 0; i < N; ++i) r.d[i] = df * a.d[i];
  return r;
}

template <class T, int N> Dual<T, N> sqrt(const Dual<T, N>& a) {
  using std::sqrt; const T s = sqrt(a.v); return chain(a, s, T(0.5) / s);
}
template <class T, int N> Dual<T, N> sin(const Dual<T, N>& a) {
  using std::sin; using std::cos; return chain(a, T(sin(a.v)), T(cos(a.v)));
}
template <class T, int N> Dual<T, N> cos(const Dual<T, N>& a) {
  using std::sin; using std::cos; return chain(a, T(cos(a.v)), T(-sin(a.v)));
}
template <class T, int N> Dual<T, N> acos(const Dual<T, N>& a) {
  using std::acos; using std::sqrt;
  return chain(a, T(acos(a.v)), T(-1.0) / sqrt(T(1.0) - a.v * a.v));
}
template <class T, int N> Dual<T, N> asin(const Dual<T, N>& a) {
  using std::asin; using std::sqrt;
  return chain(a, T(asin(a.v)), T(1.0) / sqrt(T(1.0) - a.v * a.v));
}
template <class T, int N> Dual<T, N> sinh(const Dual<T, N>& a) {
  using std::sinh; using std::cosh; return chain(a, T(sinh(a.v)), T(cosh(a.v)));
}
template <class T, int N> Dual<T, N> cosh(const Dual<T, N>& a) {
  using std::sinh; using std::cosh; return chain(a, T(cosh(a.v)), T(sinh(a.v)));
}
template <class T, int N> Dual<T, N> asinh(const Dual<T, N>& a) {
  using std::asinh; using std::sqrt;
  return chain(a, T(asinh(a.v)), T(1.0) / sqrt(T(1.0) + a.v * a.v));
}
template <class T, int N> Dual<T, N> atan2(const Dual<T, N>& y, const Dual<T, N>& x) {
  using std::atan2;
  Dual<T, N> r; r.v = atan2(y.v, x.v);
  const T den = T(1.0) / (x.v * x.v + y.v * y.v);
  for (int i = 0; i < N; ++i) r.d[i] = (x.v * y.d[i] - y.v * x.d[i]) * den;
  return r;
}

}  // namespace fesarm
