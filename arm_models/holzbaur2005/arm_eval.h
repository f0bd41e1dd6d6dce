#pragma once
// Templated evaluation of the arm's kinematics and muscle paths (scalar T =
// double, Dual<double, 5> for first derivatives, Dual<Dual<double,5>,5> for
// second derivatives). Internal to the holzbaur2005 library.
#include <algorithm>
#include <array>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "arm_models/holzbaur2005/kinematics.h"
#include "arm_models/holzbaur2005/wrap_geometry.h"

namespace fesarm {
namespace holz {

using D1 = Dual<double, kHolzbaurDofs>;
using D2 = Dual<D1, kHolzbaurDofs>;

// Seed q as variables (Dual) or plain values.
inline void seed(const double* q, double* out) { for (int i = 0; i < kHolzbaurDofs; ++i) out[i] = q[i]; }
inline void seed(const double* q, D1* out) { for (int i = 0; i < kHolzbaurDofs; ++i) out[i] = D1::variable(q[i], i); }
inline void seed(const double* q, D2* out) {
  for (int i = 0; i < kHolzbaurDofs; ++i) {
    D2 x = D2::variable(D1::variable(q[i], i), i);
    out[i] = x;
  }
}

// X_FM of a CustomJoint, R = R(a1,t1) R(a2,t2) R(a3,t3), p = sum t_k a_k,
// in parts: the rotation axes whose value does not depend on q (a constant
// function of no coordinate) are multiplied in double, so that a joint whose
// rotation is constant (the moving path-point bodies) carries no derivative
// work in R (rotation_constant: R = R_const; else R in T).
template <class T>
struct JointXform {
  bool rotation_constant = true;
  M33<double> R_const = M33<double>::identity();
  M33<T> R = M33<T>::identity();
  V3<T> p;
};

template <class T>
JointXform<T> joint_transform_parts(const OsimJoint& j, const std::vector<T>& coord,
                                    const std::vector<OsimFunction>& fns) {
  JointXform<T> X;
  if (j.type != "CustomJoint") return X;
  bool first = true;
  for (int k = 0; k < 6; ++k) {
    const OsimTransformAxis& a = j.axes[k];
    const bool constant = a.function >= 0 && a.coordinate < 0;
    T t;
    double t_const = 0.0;
    if (a.function >= 0) {
      const OsimFunction& f = fns[static_cast<std::size_t>(a.function)];
      if (f.kind == OsimFunction::Kind::Constant && f.constant == 0.0) continue;  // no motion on this axis
      if (constant) t_const = f(0.0);
      else t = f(coord[static_cast<std::size_t>(a.coordinate)]);
    } else {
      t = coord[static_cast<std::size_t>(a.coordinate)];  // identity of the coordinate
    }
    if (k < 3) {
      if (constant) {
        if (X.rotation_constant) X.R_const = first ? axis_rotation(a.axis, t_const) : X.R_const * axis_rotation(a.axis, t_const);
        else X.R = X.R * axis_rotation(a.axis, t_const);
      } else if (X.rotation_constant) {
        X.R = first ? axis_rotation(a.axis, t) : X.R_const * axis_rotation(a.axis, t);
        X.rotation_constant = false;
      } else {
        X.R = X.R * axis_rotation(a.axis, t);
      }
      first = false;
    } else {
      if (constant) t = T(t_const);
      for (int i = 0; i < 3; ++i) X.p[i] = X.p[i] + t * a.axis[i];
    }
  }
  return X;
}

// full = false: only the bodies and coordinates the muscle paths and statics need.
// bodies (optional): evaluate only these (a sublist of body_order(full)
// closed under parents, in its order); the others' poses are left unset.
template <class T>
void eval_kinematics(const HolzbaurArm& arm, const T* q, Kinematics<T>& k, bool full = false,
                     const std::vector<int>* bodies = nullptr) {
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
  for (int b : bodies ? *bodies : arm.body_order(full)) {
    const OsimJoint& j = m.bodies[static_cast<std::size_t>(b)].joint;
    const Xform<T>& X_TP = k.X_TB[static_cast<std::size_t>(j.parent)];
    if (arm.constant_joint(b)) {
      k.X_TB[b] = compose(X_TP, arm.constant_X_PB(b));
      continue;
    }
    // X_TB = X_TP X_PF X_FM X_MB; the identity factors (most X_PF, every X_MB of the file) skipped
    const Xform<T> X_TF = is_identity(j.X_PF) ? X_TP : compose(X_TP, j.X_PF);
    const JointXform<T> J = joint_transform_parts(j, k.coord, m.functions);
    Xform<T> X_TM;
    if (J.rotation_constant) {
      X_TM.R = X_TF.R * J.R_const;
      X_TM.p = X_TF.R * J.p + X_TF.p;
    } else {
      X_TM.R = X_TF.R * J.R;
      X_TM.p = X_TF.R * J.p + X_TF.p;
    }
    const Xform<double>& X_MB = arm.X_MB()[static_cast<std::size_t>(b)];
    k.X_TB[b] = is_identity(X_MB) ? X_TM : compose(X_TM, X_MB);
  }
}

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

// The frames of every wrap object the arm's muscles use, once per posture
// for all muscles (k from eval_kinematics): their values here; in T (with
// derivatives) on first use by a wrap that is taken (wrap_frame_in_T).
template <class T>
void eval_wrap_frames(const HolzbaurArm& arm, Kinematics<T>& k) {
  const OsimModel& m = arm.osim();
  const std::size_t nwo = m.wrap_objects.size();
  k.X_TW_value.resize(nwo);
  k.X_WT_value.resize(nwo);
  k.X_TW.resize(nwo);
  k.X_WT.resize(nwo);
  k.have_T.assign(nwo, 0);
  k.wrap_done.assign(nwo, 0);
  for (int i = 0; i < arm.num_muscles(); ++i) {
    const OsimMuscle& mu = m.muscles[static_cast<std::size_t>(arm.muscle(i).osim_index)];
    for (const OsimPathWrap& pw : mu.wraps) {
      const std::size_t w = static_cast<std::size_t>(pw.wrap_object);
      if (k.wrap_done[w]) continue;
      k.wrap_done[w] = 1;
      const OsimWrapObject& wo = m.wrap_objects[w];
      // the values of compose(X_TB, X_BW) and its inverse in T (same operations)
      k.X_TW_value[w] = compose(value_of(k.X_TB[static_cast<std::size_t>(wo.body)]), wo.X_BW);
      k.X_WT_value[w] = k.X_TW_value[w].inverse();
    }
  }
}

// X_TW and X_WT of wrap object w in T, computed once per posture.
template <class T>
void wrap_frame_in_T(const HolzbaurArm& arm, const Kinematics<T>& k, std::size_t w) {
  if (k.have_T[w]) return;
  const OsimWrapObject& wo = arm.osim().wrap_objects[w];
  k.X_TW[w] = compose(k.X_TB[static_cast<std::size_t>(wo.body)], wo.X_BW);
  k.X_WT[w] = k.X_TW[w].inverse();
  k.have_T[w] = 1;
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
  std::vector<char>& active = k.active;  // scratch of k: no allocation once sized
  active.assign(static_cast<std::size_t>(np), 1);
  std::vector<PathNode<T>>& path = k.path;
  path.clear();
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
    if (nw > 32) throw std::invalid_argument("holzbaur2005: more than 32 path wraps on one muscle");
    std::array<int, 32> order;
    for (int i = 0; i < nw; ++i) order[static_cast<std::size_t>(i)] = i;
    std::array<WrapCode, 32> result;
    result.fill(WrapCode::NoWrap);
    if (k.X_WT_value.size() != m.wrap_objects.size())
      throw std::logic_error("holzbaur2005: muscle_length needs eval_wrap_frames first");
    // attempt 0: OpenSim's passes. attempt 1 (fesarm's rule, issue 22, docs/
    // holzbaur2005.md "Multi-pass loop"): if they end in a cycle -- the last
    // pass still changed the length by >= 0.5 mm -- in which, within the last
    // four passes, a wrap W wrapped a segment ending at a tangent point of an
    // unconstrained wrap V, and V found a tangent point of W inside itself,
    // the path is that of one pass (each PathWrap once, in order). In such a
    // cycle W is placed against a tangent point that V, disengaged by W's
    // point inside it, no longer has (stale), and that point came from a
    // tangent solve from a point just outside V, whose position moves like the
    // square root of the clearance: OpenSim's 8th pass is then steep (moment
    // arms of metres: DELT3 over delt3hum + TMAJ_LAT_PEC_CORBhh, PECM3 over
    // PEC3hum + PEC23hh); one pass has no stale point.
    for (int attempt = 0; attempt < 2; ++attempt) {
    const int max_iter = (nw < 2 || attempt == 1) ? 1 : 8;
    bool converged = max_iter == 1;
    if (attempt == 1) {
      path.erase(std::remove_if(path.begin(), path.end(), [](const PathNode<T>& n) { return n.wrap >= 0; }), path.end());
      for (int i = 0; i < nw; ++i) order[static_cast<std::size_t>(i)] = i;
      if (memory) taken.assign(static_cast<std::size_t>(nw), WrapBranch{});
    }
    double last_length = 1e300;
    // per PathWrap, in the last 4 passes: bit v of wrapped_from[w]: w wrapped a segment ending at v's tangent
    // point; bit w of encloses[v]: v (unconstrained) found w's tangent point inside it
    std::array<unsigned, 32> wrapped_from{}, encloses{};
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
        const std::size_t wf = static_cast<std::size_t>(pw.wrap_object);
        const Xform<double>& X_WT_value = k.X_WT_value[wf];
        const Xform<double>& X_TW_value = k.X_TW_value[wf];
        bool found = false;
        int best_at = -1;
        WrapHit<T> best;
        const WrapBranch* prev = memory ? &(*memory)[static_cast<std::size_t>(wi)] : nullptr;
        WrapBranch branch, best_branch;
        double min_change = 1e300;
        // The candidates on values; derivatives (T) only for the one taken.
        for (int p1 = start; p1 < end; ++p1) {
          const int p2 = p1 + 1;
          const PathNode<T>& a = path[static_cast<std::size_t>(p1)];
          const PathNode<T>& b = path[static_cast<std::size_t>(p2)];
          if (a.wrap >= 0 && b.wrap >= 0 && a.wrap == b.wrap) continue;
          branch = WrapBranch{};
          const V3<double> av = value_of(a.p_T), bv = value_of(b.p_T);
          const WrapHit<double> h =
              wrap_in_frame(wo, X_WT_value * av, X_WT_value * bv, prev, memory ? &branch : nullptr);
          result[oi] = h.code;
          const int owner = a.wrap >= 0 ? a.wrap : b.wrap;  // the wrap whose tangent point ends this segment
          if (owner >= 0 && kk >= max_iter - 4) {
            if (h.code == WrapCode::Wrapped || h.code == WrapCode::Mandatory) wrapped_from[static_cast<std::size_t>(wi)] |= 1u << owner;
            if (h.code == WrapCode::InsideRadius && wo.wrap_sign == 0) encloses[static_cast<std::size_t>(wi)] |= 1u << owner;
          }
          if (h.code == WrapCode::Mandatory) { best_at = p1; best_branch = branch; found = true; break; }
          if (h.code == WrapCode::Wrapped) {
            const double change = norm(X_TW_value * h.r1 - av) + h.arc_m + norm(bv - X_TW_value * h.r2) - norm(bv - av);
            if (change < min_change) { min_change = change; best_at = p1; best_branch = branch; found = true; }
          }
        }
        if (found) {
          const PathNode<T>& a = path[static_cast<std::size_t>(best_at)];
          const PathNode<T>& b = path[static_cast<std::size_t>(best_at + 1)];
          wrap_frame_in_T(arm, k, wf);
          const Xform<T>& X_TW = k.X_TW[wf];
          const Xform<T>& X_WT = k.X_WT[wf];
          best = wrap_in_frame(wo, X_WT * a.p_T, X_WT * b.p_T, prev, memory ? &best_branch : nullptr);
          best.r1 = X_TW * best.r1;
          best.r2 = X_TW * best.r2;
          PathNode<T> n1, n2;
          n1.p_T = best.r1; n1.wrap = wi;
          n2.p_T = best.r2; n2.wrap = wi; n2.second = true; n2.arc = best.arc_m;
          path.insert(path.begin() + best_at + 1, n1);
          path.insert(path.begin() + best_at + 2, n2);
          if (memory) taken[static_cast<std::size_t>(wi)] = best_branch;
        }
      }
      const double length = segment_length_value(path);
      if (std::fabs(length - last_length) < 0.0005) { converged = true; break; }
      last_length = length;
      if (kk == 0 && nw > 1 && result[0] == WrapCode::NoWrap && result[1] == WrapCode::InsideRadius) {
        order[0] = 1; order[1] = 0;
        for (std::size_t j = 0; j < path.size(); ++j)
          if (path[j].wrap == 0) { path.erase(path.begin() + static_cast<long>(j), path.begin() + static_cast<long>(j) + 2); break; }
      }
    }
    if (converged) break;
    bool stale = false;
    for (int v = 0; v < nw && !stale; ++v)
      for (int w = 0; w < nw && !stale; ++w)
        stale = (encloses[static_cast<std::size_t>(v)] >> w & 1u) && (wrapped_from[static_cast<std::size_t>(w)] >> v & 1u);
    if (!stale) break;
    }
  }
  unsigned in_path = 0;
  for (const auto& n : path) if (n.wrap >= 0) in_path |= (1u << n.wrap);
  if (engaged) *engaged = in_path;
  if (memory)
    for (int i = 0; i < nw; ++i)
      (*memory)[static_cast<std::size_t>(i)] = (in_path & (1u << i)) ? taken[static_cast<std::size_t>(i)] : WrapBranch{};
  const T L = segment_length(path);
  if (path_out) *path_out = path;
  return L;
}

}  // namespace holz
}  // namespace fesarm
