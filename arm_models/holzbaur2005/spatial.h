#pragma once
// Small fixed-size 3-D algebra templated on the scalar (double or Dual), for
// the differentiated kinematics. Monogram notation (Drake): p_AB = position
// of B's origin from A's origin, expressed in A; R_AB = orientation of frame
// B in A; X_AB = (R_AB, p_AB), so p_AQ = X_AB * p_BQ.
#include <array>
#include <cmath>
#include <type_traits>

#include "arm_models/holzbaur2005/dual.h"

namespace fesarm {
namespace holz {
using fesarm::value_of;

template <class T>
struct V3 {
  std::array<T, 3> c{};
  V3() : c{T(0.0), T(0.0), T(0.0)} {}
  V3(T x, T y, T z) : c{x, y, z} {}
  template <class U>
  static V3 from(const V3<U>& v) { return V3(T(v[0]), T(v[1]), T(v[2])); }
  T& operator[](int i) { return c[static_cast<std::size_t>(i)]; }
  const T& operator[](int i) const { return c[static_cast<std::size_t>(i)]; }
  friend V3 operator+(const V3& a, const V3& b) { return V3(a[0] + b[0], a[1] + b[1], a[2] + b[2]); }
  friend V3 operator-(const V3& a, const V3& b) { return V3(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }
  friend V3 operator-(const V3& a) { return V3(-a[0], -a[1], -a[2]); }
  friend V3 operator*(const T& s, const V3& a) { return V3(s * a[0], s * a[1], s * a[2]); }
  friend V3 operator*(const V3& a, const T& s) { return V3(s * a[0], s * a[1], s * a[2]); }
};

template <class T> T dot(const V3<T>& a, const V3<T>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
template <class T> V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return V3<T>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}
template <class T> T norm(const V3<T>& a) { using std::sqrt; return sqrt(dot(a, a)); }
template <class T> V3<T> normalized(const V3<T>& a) { return (T(1.0) / norm(a)) * a; }
template <class T> V3<T> scaled(const V3<T>& a, const V3<double>& s) {  // elementwise a .* s
  return V3<T>(a[0] * s[0], a[1] * s[1], a[2] * s[2]);
}
template <class T> V3<double> value_of(const V3<T>& a) {
  return V3<double>(value_of(a[0]), value_of(a[1]), value_of(a[2]));
}

// Row-major 3x3 matrix.
template <class T>
struct M33 {
  std::array<T, 9> m{};
  M33() { m.fill(T(0.0)); }
  static M33 identity() { M33 r; r(0, 0) = r(1, 1) = r(2, 2) = T(1.0); return r; }
  template <class U>
  static M33 from(const M33<U>& a) { M33 r; for (int i = 0; i < 9; ++i) r.m[i] = T(a.m[i]); return r; }
  T& operator()(int i, int j) { return m[static_cast<std::size_t>(3 * i + j)]; }
  const T& operator()(int i, int j) const { return m[static_cast<std::size_t>(3 * i + j)]; }
  friend V3<T> operator*(const M33& a, const V3<T>& v) {
    return V3<T>(a(0, 0) * v[0] + a(0, 1) * v[1] + a(0, 2) * v[2],
                 a(1, 0) * v[0] + a(1, 1) * v[1] + a(1, 2) * v[2],
                 a(2, 0) * v[0] + a(2, 1) * v[1] + a(2, 2) * v[2]);
  }
  friend M33 operator*(const M33& a, const M33& b) {
    M33 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
    return r;
  }
  M33 transpose() const { M33 r; for (int i = 0; i < 3; ++i) for (int j = 0; j < 3; ++j) r(i, j) = (*this)(j, i); return r; }
};

// Product of a matrix in T and a constant (double) one, either way round, in
// the same operation order as M33 * M33 (so the values are those of promoting
// the constant to T).
template <class A, class B, std::enable_if_t<!std::is_same<A, B>::value, int> = 0>
M33<std::conditional_t<std::is_same<A, double>::value, B, A>> operator*(const M33<A>& a, const M33<B>& b) {
  M33<std::conditional_t<std::is_same<A, double>::value, B, A>> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return r;
}

// Rotation by angle theta about the unit axis a (Rodrigues).
template <class T>
M33<T> axis_rotation(const V3<double>& a, const T& theta) {
  using std::cos; using std::sin;
  const T c = cos(theta), s = sin(theta), k = T(1.0) - c;
  M33<T> r;
  r(0, 0) = c + k * (a[0] * a[0]); r(0, 1) = k * (a[0] * a[1]) - s * a[2]; r(0, 2) = k * (a[0] * a[2]) + s * a[1];
  r(1, 0) = k * (a[1] * a[0]) + s * a[2]; r(1, 1) = c + k * (a[1] * a[1]); r(1, 2) = k * (a[1] * a[2]) - s * a[0];
  r(2, 0) = k * (a[2] * a[0]) - s * a[1]; r(2, 1) = k * (a[2] * a[1]) + s * a[0]; r(2, 2) = c + k * (a[2] * a[2]);
  return r;
}

// Body-fixed X-Y-Z rotation sequence (OpenSim orientation, xyz_body_rotation).
inline M33<double> body_fixed_xyz(const V3<double>& angles) {
  return axis_rotation(V3<double>(1, 0, 0), angles[0]) * axis_rotation(V3<double>(0, 1, 0), angles[1]) *
         axis_rotation(V3<double>(0, 0, 1), angles[2]);
}

template <class T>
struct Xform {
  M33<T> R = M33<T>::identity();
  V3<T> p;
  template <class U>
  static Xform from(const Xform<U>& x) { Xform r; r.R = M33<T>::from(x.R); r.p = V3<T>::from(x.p); return r; }
  V3<T> operator*(const V3<T>& q) const { return R * q + p; }  // p_AQ = X_AB * p_BQ
  friend Xform operator*(const Xform& a, const Xform& b) { Xform r; r.R = a.R * b.R; r.p = a.R * b.p + a.p; return r; }
  Xform inverse() const { Xform r; r.R = R.transpose(); r.p = -(r.R * p); return r; }
};

inline bool is_identity(const Xform<double>& x) {
  for (int i = 0; i < 3; ++i) {
    if (x.p[i] != 0.0) return false;
    for (int j = 0; j < 3; ++j)
      if (x.R(i, j) != (i == j ? 1.0 : 0.0)) return false;
  }
  return true;
}

// X_AB * X_BC with X_BC constant (avoids promoting constants to T).
template <class T>
Xform<T> compose(const Xform<T>& a, const Xform<double>& b) {
  Xform<T> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.R(i, j) = a.R(i, 0) * b.R(0, j) + a.R(i, 1) * b.R(1, j) + a.R(i, 2) * b.R(2, j);
    r.p[i] = a.R(i, 0) * b.p[0] + a.R(i, 1) * b.p[1] + a.R(i, 2) * b.p[2] + a.p[i];
  }
  return r;
}
template <class T>
V3<T> apply(const Xform<T>& a, const V3<double>& q) {
  V3<T> r;
  for (int i = 0; i < 3; ++i) r[i] = a.R(i, 0) * q[0] + a.R(i, 1) * q[1] + a.R(i, 2) * q[2] + a.p[i];
  return r;
}

}  // namespace holz
}  // namespace fesarm
