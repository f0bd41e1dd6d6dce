#pragma once
// Templated evaluation of the arm's kinematics and muscle paths (scalar T =
// double, Dual<double, 5> for first derivatives, Dual<Dual<double,5>,5> for
// second derivatives). Internal to the holzbaur2005 library.
#include <type_traits>
#include <vector>

#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "arm_models/holzbaur2005/wrap_geometry.h"

namespace fesarm {
namespace holz {

using D1 = Dual<double, kHolzbaurDofs>;
using D2 = Dual<D1, kHolzbaurDofs>;

template <class T>
struct Kinematics {
  std::vector<T> coord;            // every file coordinate
  std::vector<Xform<T>> X_TB;      // pose of every evaluated body in the thorax (= ground)
};

// Seed q as variables (Dual) or plain values.
inline void seed(const double* q, double* out) { for (int i = 0; i < kHolzbaurDofs; ++i) out[i] = q[i]; }
inline void seed(const double* q, D1* out) { for (int i = 0; i < kHolzbaurDofs; ++i) out[i] = D1::variable(q[i], i); }
inline void seed(const double* q, D2* out) {
  for (int i = 0; i < kHolzbaurDofs; ++i) {
    D2 x = D2::variable(D1::variable(q[i], i), i);
    out[i] = x;
  }
}

// X_FM of a CustomJoint: R = R(a1,t1) R(a2,t2) R(a3,t3), p = sum t_k a_k.
template <class T>
Xform<T> joint_transform(const OsimJoint& j, const std::vector<T>& coord, const std::vector<OsimFunction>& fns) {
  Xform<T> X;
  if (j.type != "CustomJoint") return X;
  bool first = true;
  for (int k = 0; k < 6; ++k) {
    const OsimTransformAxis& a = j.axes[k];
    T t;
    if (a.function >= 0) {
      const OsimFunction& f = fns[static_cast<std::size_t>(a.function)];
      if (f.kind == OsimFunction::Kind::Constant && f.constant == 0.0) continue;  // no motion on this axis
      t = a.coordinate >= 0 ? f(coord[static_cast<std::size_t>(a.coordinate)]) : f(T(0.0));
    } else {
      t = coord[static_cast<std::size_t>(a.coordinate)];  // identity of the coordinate
    }
    if (k < 3) {
      if (first) { X.R = axis_rotation(a.axis, t); first = false; }
      else X.R = X.R * axis_rotation(a.axis, t);
    } else {
      for (int i = 0; i < 3; ++i) X.p[i] = X.p[i] + t * a.axis[i];
    }
  }
  return X;
}

// full = false: only the bodies and coordinates the muscle paths and statics need.
template <class T>
void eval_kinematics(const HolzbaurArm& arm, const T* q, Kinematics<T>& k, bool full = false) {
  const auto& coords = arm.coords();
  const OsimModel& m = arm.osim();
  k.coord.resize(coords.size());
  for (int ci : arm.coord_order(full)) {
    const HolzbaurArm::Coord& c = coords[static_cast<std::size_t>(ci)];
    if (c.free >= 0) k.coord[ci] = q[c.free];
    else if (c.fn) k.coord[ci] = (*c.fn)(k.coord[static_cast<std::size_t>(c.indep)]);
    else k.coord[ci] = T(c.fixed);
  }
  k.X_TB.resize(m.bodies.size());
  k.X_TB[0] = Xform<T>();
  for (int b : arm.body_order(full)) {
    const OsimJoint& j = m.bodies[static_cast<std::size_t>(b)].joint;
    if (arm.constant_joint(b)) {
      k.X_TB[b] = compose(k.X_TB[static_cast<std::size_t>(j.parent)], arm.constant_X_PB(b));
      continue;
    }
    const Xform<T> X_TF = compose(k.X_TB[static_cast<std::size_t>(j.parent)], j.X_PF);
    k.X_TB[b] = compose(X_TF * joint_transform(j, k.coord, m.functions), arm.X_MB()[static_cast<std::size_t>(b)]);
  }
}

// One point of the current path: a (fixed/conditional/moving) path point, or a
// wrap tangent point (wrap = index of the PathWrap, second = r2).
template <class T>
struct PathNode {
  V3<T> p_T;          // in the thorax frame
  int wrap = -1;
  bool second = false;
  T arc = T(0.0);     // r2 nodes: surface length from r1
  int point = -1;     // index into the muscle's points (path points only)
};

template <class T>
T segment_length(const std::vector<PathNode<T>>& path) {
  T L = T(0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const PathNode<T>& a = path[i - 1];
    const PathNode<T>& b = path[i];
    if (a.wrap >= 0 && a.wrap == b.wrap) L = L + b.arc;
    else L = L + norm(b.p_T - a.p_T);
  }
  return L;
}

template <class T>
double segment_length_value(const std::vector<PathNode<T>>& path) {
  double L = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const PathNode<T>& a = path[i - 1];
    const PathNode<T>& b = path[i];
    if (a.wrap >= 0 && a.wrap == b.wrap) L += fesarm::value_of(b.arc);
    else L += norm(value_of(b.p_T) - value_of(a.p_T));
  }
  return L;
}

template <class T>
WrapHit<T> wrap_in_frame(const OsimWrapObject& wo, const V3<T>& p1, const V3<T>& p2, const WrapBranch* prev = nullptr,
                         WrapBranch* chosen = nullptr) {
  switch (wo.type) {
    case OsimWrapObject::Type::Sphere:
      return wrap_sphere(p1, p2, wo.radius_m, wo.wrap_axis, wo.wrap_sign);
    case OsimWrapObject::Type::Ellipsoid:
      return wrap_ellipsoid_plane(p1, p2, wo.dimensions_m, wo.wrap_axis, wo.wrap_sign, prev, chosen);
    case OsimWrapObject::Type::Cylinder:
      return wrap_cylinder(p1, p2, wo.radius_m, wo.length_m, wo.wrap_axis, wo.wrap_sign, prev, chosen);
    case OsimWrapObject::Type::Torus:
      return wrap_torus(p1, p2, wo.outer_radius_m, wo.inner_radius_m, wo.wrap_axis, wo.wrap_sign);
  }
  return WrapHit<T>{};
}

inline Xform<double> value_of(const Xform<double>& x) { return x; }
template <class T>
Xform<double> value_of(const Xform<T>& x) {
  Xform<double> r;
  for (int i = 0; i < 9; ++i) r.R.m[static_cast<std::size_t>(i)] = fesarm::value_of(x.R.m[static_cast<std::size_t>(i)]);
  r.p = value_of(x.p);
  return r;
}

// Wrap of the segment a-b (thorax frame). The decision (wrap or not) is made
// on values first, so that segments that do not wrap cost no derivative work.
template <class T>
WrapHit<T> wrap_segment(const OsimWrapObject& wo, const Xform<T>& X_TW, const Xform<T>& X_WT,
                        const Xform<double>& X_WT_value, const V3<T>& a_T, const V3<T>& b_T,
                        const WrapBranch* prev = nullptr, WrapBranch* chosen = nullptr) {
  WrapHit<T> h;
  if (!std::is_same<T, double>::value) {
    const WrapHit<double> hv = wrap_in_frame(wo, X_WT_value * value_of(a_T), X_WT_value * value_of(b_T), prev);
    if (hv.code != WrapCode::Wrapped && hv.code != WrapCode::Mandatory) { h.code = hv.code; return h; }
  }
  h = wrap_in_frame(wo, X_WT * a_T, X_WT * b_T, prev, chosen);
  if (h.code == WrapCode::Wrapped || h.code == WrapCode::Mandatory) {
    h.r1 = X_TW * h.r1;
    h.r2 = X_TW * h.r2;
  }
  return h;
}

// Muscle-tendon length with OpenSim's GeometryPath semantics
// (computePath/applyWrapObjects): active points (conditional points by their
// coordinate's range), then each PathWrap in order over the segments of its
// point range: the first mandatory wrap, else the wrap that lengthens the
// segment least; up to 8 passes (1 with a single wrap) until the length
// changes by < 0.5 mm; the order of the first two wraps is swapped once if the
// first does not wrap and a point lies inside the second. engaged: bit i set
// if PathWrap i is in the final path. memory (optional, one entry per
// PathWrap): OpenSim's previous-wrap memory (wrap_memory.h): read as the
// branches of the last evaluation, overwritten with this one's.
template <class T>
T muscle_length(const HolzbaurArm& arm, int muscle, const Kinematics<T>& k, unsigned* engaged = nullptr,
                std::vector<PathNode<T>>* path_out = nullptr,
                std::vector<WrapBranch>* memory = nullptr) {
  const OsimModel& m = arm.osim();
  const OsimMuscle& mu = m.muscles[static_cast<std::size_t>(arm.muscle(muscle).osim_index)];
  const int np = static_cast<int>(mu.points.size());
  std::vector<char> active(static_cast<std::size_t>(np), 1);
  std::vector<PathNode<T>> path;
  path.reserve(static_cast<std::size_t>(np) + 2 * mu.wraps.size());
  for (int i = 0; i < np; ++i) {
    const OsimPathPoint& pp = mu.points[static_cast<std::size_t>(i)];
    if (pp.condition_coordinate >= 0) {
      const double v = value_of(k.coord[static_cast<std::size_t>(pp.condition_coordinate)]);
      active[i] = (v >= pp.range_min && v <= pp.range_max) ? 1 : 0;
      if (!active[i]) continue;
    }
    PathNode<T> n;
    n.p_T = apply(k.X_TB[static_cast<std::size_t>(pp.body)], pp.location_m);
    n.point = i;
    path.push_back(n);
  }
  const int nw = static_cast<int>(mu.wraps.size());
  std::vector<WrapBranch> taken;
  if (memory) {
    memory->resize(static_cast<std::size_t>(nw));
    taken.assign(static_cast<std::size_t>(nw), WrapBranch{});
  }
  if (nw > 0) {
    std::vector<int> order(static_cast<std::size_t>(nw));
    for (int i = 0; i < nw; ++i) order[i] = i;
    std::vector<WrapCode> result(static_cast<std::size_t>(nw), WrapCode::NoWrap);
    std::vector<Xform<T>> X_TWs(static_cast<std::size_t>(nw)), X_WTs(static_cast<std::size_t>(nw));
    std::vector<Xform<double>> X_WTv(static_cast<std::size_t>(nw));
    for (int i = 0; i < nw; ++i) {
      const OsimWrapObject& wo = m.wrap_objects[static_cast<std::size_t>(mu.wraps[static_cast<std::size_t>(i)].wrap_object)];
      X_TWs[i] = compose(k.X_TB[static_cast<std::size_t>(wo.body)], wo.X_BW);
      X_WTs[i] = X_TWs[i].inverse();
      X_WTv[i] = value_of(X_WTs[i]);
    }
    const int max_iter = nw < 2 ? 1 : 8;
    double last_length = 1e300;
    for (int kk = 0; kk < max_iter; ++kk) {
      for (int oi = 0; oi < nw; ++oi) {
        const int wi = order[static_cast<std::size_t>(oi)];
        result[oi] = WrapCode::NoWrap;
        // Remove this wrap's points from the current path.
        for (std::size_t j = 0; j < path.size(); ++j)
          if (path[j].wrap == wi) { path.erase(path.begin() + static_cast<long>(j), path.begin() + static_cast<long>(j) + 2); break; }
        const OsimPathWrap& pw = mu.wraps[static_cast<std::size_t>(wi)];
        const OsimWrapObject& wo = m.wrap_objects[static_cast<std::size_t>(pw.wrap_object)];
        if (!wo.active) continue;
        const int ws = pw.range_start < 1 ? 0 : pw.range_start - 1;
        const int we = pw.range_end < 1 ? np - 1 : pw.range_end - 1;
        int jf = ws;
        while (jf <= we && !active[jf]) ++jf;
        int jr = we;
        while (jr >= ws && !active[jr]) --jr;
        if (jf > we || jr < ws) break;
        int start = -1, end = -1;
        for (std::size_t j = 0; j < path.size(); ++j) {
          if (path[j].point == jf) start = static_cast<int>(j);
          if (path[j].point == jr) end = static_cast<int>(j);
        }
        if (start < 0 || end < 0) break;
        const Xform<T>& X_TW = X_TWs[static_cast<std::size_t>(wi)];
        const Xform<T>& X_WT = X_WTs[static_cast<std::size_t>(wi)];
        const Xform<double>& X_WT_value = X_WTv[static_cast<std::size_t>(wi)];
        bool found = false;
        int best_at = -1;
        WrapHit<T> best;
        const WrapBranch* prev = memory ? &(*memory)[static_cast<std::size_t>(wi)] : nullptr;
        WrapBranch branch, best_branch;
        double min_change = 1e300;
        for (int p1 = start; p1 < end; ++p1) {
          const int p2 = p1 + 1;
          const PathNode<T>& a = path[static_cast<std::size_t>(p1)];
          const PathNode<T>& b = path[static_cast<std::size_t>(p2)];
          if (a.wrap >= 0 && b.wrap >= 0 && a.wrap == b.wrap) continue;
          branch = WrapBranch{};
          WrapHit<T> h = wrap_segment(wo, X_TW, X_WT, X_WT_value, a.p_T, b.p_T, prev, memory ? &branch : nullptr);
          result[oi] = h.code;
          if (h.code == WrapCode::Mandatory) { best = h; best_at = p1; best_branch = branch; found = true; break; }
          if (h.code == WrapCode::Wrapped) {
            const V3<double> av = value_of(a.p_T), bv = value_of(b.p_T);
            const double change = norm(value_of(h.r1) - av) + value_of(h.arc_m) + norm(bv - value_of(h.r2)) - norm(bv - av);
            if (change < min_change) { min_change = change; best = h; best_at = p1; best_branch = branch; found = true; }
          }
        }
        if (found) {
          PathNode<T> n1, n2;
          n1.p_T = best.r1; n1.wrap = wi;
          n2.p_T = best.r2; n2.wrap = wi; n2.second = true; n2.arc = best.arc_m;
          path.insert(path.begin() + best_at + 1, n1);
          path.insert(path.begin() + best_at + 2, n2);
          if (memory) taken[static_cast<std::size_t>(wi)] = best_branch;
        }
      }
      const double length = segment_length_value(path);
      if (std::fabs(length - last_length) < 0.0005) break;
      last_length = length;
      if (kk == 0 && nw > 1 && result[0] == WrapCode::NoWrap && result[1] == WrapCode::InsideRadius) {
        order[0] = 1; order[1] = 0;
        for (std::size_t j = 0; j < path.size(); ++j)
          if (path[j].wrap == 0) { path.erase(path.begin() + static_cast<long>(j), path.begin() + static_cast<long>(j) + 2); break; }
      }
    }
  }
  unsigned in_path = 0;
  for (const auto& n : path) if (n.wrap >= 0) in_path |= (1u << n.wrap);
  if (engaged) *engaged = in_path;
  if (memory)
    for (int i = 0; i < nw; ++i)
      (*memory)[static_cast<std::size_t>(i)] = (in_path & (1u << i)) ? taken[static_cast<std::size_t>(i)] : WrapBranch{};
  const T L = segment_length(path);
  if (path_out) *path_out = std::move(path);
  return L;
}

}  // namespace holz
}  // namespace fesarm
