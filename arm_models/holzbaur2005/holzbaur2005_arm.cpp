#include "arm_models/holzbaur2005/holzbaur2005_arm.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>

#include "arm_models/holzbaur2005/arm_eval.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"
#include "muscles/muscle_registry.h"

#ifndef FESARM_HOLZBAUR2005_DATA_DIR
#error "FESARM_HOLZBAUR2005_DATA_DIR must be defined by CMake"
#endif

namespace fesarm {

using holz::V3;
using holz::Xform;

const std::vector<std::string>& liao_fes_muscles() {
  static const std::vector<std::string> names = {"BIClong", "BICshort", "BRA",   "DELT1", "DELT2", "DELT3",
                                                 "INFSP",   "LAT1",     "LAT2",  "LAT3",  "PECM1", "PECM3",
                                                 "PT",      "SUPSP",    "TRIlat", "TRImed"};
  return names;
}

std::string holzbaur2005_default_osim_path() {
  return std::string(FESARM_HOLZBAUR2005_DATA_DIR) + "/holzbaur2005_upper_limb.osim";
}

int HolzbaurArm::muscle_index(const std::string& name) const {
  for (std::size_t i = 0; i < muscles_.size(); ++i) if (muscles_[i].name == name) return static_cast<int>(i);
  return -1;
}

HolzbaurData make_holzbaur_data(const HolzbaurArm& arm) {
  HolzbaurData d;
  d.q = Eigen::VectorXd::Zero(kHolzbaurDofs);
  d.length_m = Eigen::VectorXd::Zero(arm.num_muscles());
  d.moment_arm_m = Eigen::MatrixXd::Zero(arm.num_muscles(), kHolzbaurDofs);
  d.wraps_engaged.assign(static_cast<std::size_t>(arm.num_muscles()), 0u);
  return d;
}

void reset_wrap_memory(HolzbaurData& data) { data.wrap_memory.clear(); }

std::shared_ptr<const HolzbaurArm> HolzbaurArm::load(const HolzbaurArmOptions& options) {
  if (!(options.body_mass_kg > 0.0 && options.body_mass_kg < 500.0))
    throw std::invalid_argument("holzbaur2005: body_mass_kg must be in (0, 500)");
  if (!(options.body_height_m > 0.5 && options.body_height_m < 2.5))
    throw std::invalid_argument("holzbaur2005: body_height_m must be in (0.5, 2.5)");
  if (!(options.fes_force_scale > 0.0 && options.fes_force_scale <= 2.0))
    throw std::invalid_argument("holzbaur2005: fes_force_scale must be in (0, 2]");
  std::shared_ptr<HolzbaurArm> a(new HolzbaurArm());
  a->options_ = options;
  a->osim_ = read_osim_model(options.osim_path);
  const OsimModel& m = a->osim_;
  if (const std::string w = ignored_content_warning(m); !w.empty()) a->warnings_.push_back(w);

  // Coordinates: free, coupled or fixed at the default value.
  a->free_names_ = {"elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup"};
  a->coords_.resize(m.coordinates.size());
  for (std::size_t i = 0; i < m.coordinates.size(); ++i) {
    const OsimCoordinate& c = m.coordinates[i];
    Coord& k = a->coords_[i];
    k.fixed = c.default_value;
    if (c.coupler_function >= 0) {
      k.fn = &m.functions[static_cast<std::size_t>(c.coupler_function)];
      k.indep = c.coupler_independent;
    }
  }
  for (int f = 0; f < kHolzbaurDofs; ++f) {
    const int ci = m.coordinate_index(a->free_names_[f]);
    if (ci < 0) throw OsimError("'" + m.source_path + "': no coordinate '" + a->free_names_[f] + "'");
    if (a->coords_[ci].fn) throw OsimError("'" + m.source_path + "': free coordinate '" + a->free_names_[f] + "' is coupled");
    a->coords_[ci].free = f;
    a->range_min_[f] = m.coordinates[ci].range_min;
    a->range_max_[f] = m.coordinates[ci].range_max;
  }
  {  // evaluation order: independents first
    std::vector<int> state(m.coordinates.size(), 0);
    std::function<void(int)> visit = [&](int i) {
      if (state[i] == 2) return;
      if (state[i] == 1) throw OsimError("'" + m.source_path + "': coupling cycle at coordinate '" + m.coordinates[i].name + "'");
      state[i] = 1;
      if (a->coords_[i].fn) visit(a->coords_[i].indep);
      state[i] = 2;
      a->coord_order_.push_back(i);
    };
    for (std::size_t i = 0; i < m.coordinates.size(); ++i) visit(static_cast<int>(i));
  }
  // Free-coordinate dependence of each coordinate and body.
  std::vector<unsigned> cdep(m.coordinates.size(), 0u);
  for (int ci : a->coord_order_) {
    const Coord& k = a->coords_[ci];
    cdep[ci] = k.free >= 0 ? (1u << k.free) : (k.fn ? cdep[k.indep] : 0u);
  }
  a->body_dep_.assign(m.bodies.size(), 0u);
  a->X_MB_.assign(m.bodies.size(), Xform<double>());
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const OsimJoint& j = m.bodies[b].joint;
    unsigned dep = a->body_dep_[static_cast<std::size_t>(j.parent)];
    if (j.type == "CustomJoint")
      for (const auto& ax : j.axes) if (ax.coordinate >= 0) dep |= cdep[static_cast<std::size_t>(ax.coordinate)];
    a->body_dep_[b] = dep;
    a->X_MB_[b] = j.X_BM.inverse();
  }

  // Muscles.
  std::vector<std::string> names = options.muscles;
  if (names.empty()) for (const auto& mu : m.muscles) names.push_back(mu.name);
  const auto& fes = liao_fes_muscles();
  for (const std::string& n : names) {
    const int oi = m.muscle_index(n);
    if (oi < 0) throw std::invalid_argument("holzbaur2005: no muscle '" + n + "' in '" + m.source_path + "'");
    const OsimMuscle& mu = m.muscles[static_cast<std::size_t>(oi)];
    HolzbaurMuscle hm;
    hm.name = n;
    hm.osim_index = oi;
    hm.file_max_isometric_force_N = mu.max_isometric_force_N;
    const bool is_fes = std::find(fes.begin(), fes.end(), n) != fes.end();
    hm.max_isometric_force_N = mu.max_isometric_force_N * (is_fes ? options.fes_force_scale : 1.0);
    hm.optimal_fibre_length_m = mu.optimal_fibre_length_m;
    hm.tendon_slack_length_m = mu.tendon_slack_length_m;
    hm.pennation_angle_rad = mu.pennation_angle_rad;
    a->muscles_.push_back(hm);
  }

  // Bodies to evaluate: those carrying muscle points, wrap objects, segments, endpoint, and ancestors.
  auto need_body = [&](const std::string& n) {
    const int b = m.body_index(n);
    if (b < 0) throw OsimError("'" + m.source_path + "': the arm needs a body '" + n + "'");
    return b;
  };
  const int humerus = need_body("humerus"), ulna = need_body("ulna"), radius = need_body("radius");
  const int capitate = need_body("capitate"), lunate = need_body("lunate");
  const int mcp2 = need_body("2proxph"), mcp3 = need_body("3proxph"), mcp5 = need_body("5proxph");
  std::vector<char> needed(m.bodies.size(), 0);
  std::function<void(int)> mark = [&](int b) {
    if (b <= 0 || needed[b]) return;
    needed[b] = 1;
    mark(m.bodies[static_cast<std::size_t>(b)].joint.parent);
  };
  for (int b : {humerus, ulna, radius, capitate, lunate, mcp2, mcp3, mcp5}) mark(b);
  for (const auto& hm : a->muscles_) {
    const OsimMuscle& mu = m.muscles[static_cast<std::size_t>(hm.osim_index)];
    for (const auto& p : mu.points) mark(p.body);
    for (const auto& w : mu.wraps) mark(m.wrap_objects[static_cast<std::size_t>(w.wrap_object)].body);
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b) if (needed[b]) a->body_order_.push_back(static_cast<int>(b));
  // Constant joints (no dependence on q): X_PB precomputed below.
  a->constant_joint_.assign(m.bodies.size(), 0);
  a->X_PB_const_.assign(m.bodies.size(), Xform<double>());
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const OsimJoint& j = m.bodies[b].joint;
    bool constant = true;
    if (j.type == "CustomJoint")
      for (const auto& ax : j.axes) if (ax.coordinate >= 0 && cdep[static_cast<std::size_t>(ax.coordinate)] != 0) constant = false;
    a->constant_joint_[b] = constant ? 1 : 0;
  }
  {  // constant transforms from the full evaluation (constant flags still off)
    std::vector<char> flags = a->constant_joint_;
    a->constant_joint_.assign(m.bodies.size(), 0);
    holz::Kinematics<double> kc;
    const double qz[kHolzbaurDofs] = {0, 0, 0, 0, 0};
    holz::eval_kinematics(*a, qz, kc, true);
    for (int b : a->body_order_)
      a->X_PB_const_[b] = kc.X_TB[static_cast<std::size_t>(m.bodies[b].joint.parent)].inverse() * kc.X_TB[b];
    a->constant_joint_ = flags;
  }
  // Hot lists: bodies of muscle points and wraps, segments, endpoint (ulna),
  // hand (capitate), with ancestors; coordinates of their moving joints and of
  // conditional points, with their independents.
  {
    std::vector<char> hot(m.bodies.size(), 0);
    std::function<void(int)> mark_hot = [&](int b) {
      if (b <= 0 || hot[b]) return;
      hot[b] = 1;
      mark_hot(m.bodies[static_cast<std::size_t>(b)].joint.parent);
    };
    for (int b : {humerus, ulna, radius, capitate}) mark_hot(b);
    std::vector<char> hot_c(m.coordinates.size(), 0);
    std::function<void(int)> mark_c = [&](int c) {
      if (c < 0 || hot_c[c]) return;
      hot_c[c] = 1;
      if (a->coords_[c].fn) mark_c(a->coords_[c].indep);
    };
    for (const auto& hm : a->muscles_) {
      const OsimMuscle& mu = m.muscles[static_cast<std::size_t>(hm.osim_index)];
      for (const auto& p : mu.points) { mark_hot(p.body); mark_c(p.condition_coordinate); }
      for (const auto& w : mu.wraps) mark_hot(m.wrap_objects[static_cast<std::size_t>(w.wrap_object)].body);
    }
    for (int b : a->body_order_) {
      if (!hot[b]) continue;
      a->hot_body_order_.push_back(b);
      if (a->constant_joint_[b]) continue;
      for (const auto& ax : m.bodies[b].joint.axes) mark_c(ax.coordinate);
    }
    for (int c : a->coord_order_) if (hot_c[c]) a->hot_coord_order_.push_back(c);
  }

  // Reference pose (q = 0) geometry.
  holz::Kinematics<double> k0;
  const double q0[kHolzbaurDofs] = {0, 0, 0, 0, 0};
  holz::eval_kinematics(*a, q0, k0, true);
  auto origin = [&](int b) { return k0.X_TB[static_cast<std::size_t>(b)].p; };
  auto in_body = [&](int b, const V3<double>& p_T) { return k0.X_TB[static_cast<std::size_t>(b)].inverse() * p_T; };

  // Pronation/supination axis in the ulna frame: the angular-velocity
  // direction of the radius relative to the ulna per unit pro_sup.
  {
    holz::Kinematics<holz::D1> kd;
    holz::D1 qd[kHolzbaurDofs];
    holz::seed(q0, qd);
    holz::eval_kinematics(*a, qd, kd, true);
    const auto& XU = kd.X_TB[static_cast<std::size_t>(ulna)];
    const auto& XR = kd.X_TB[static_cast<std::size_t>(radius)];
    // R_UR = R_TU^T R_TR; omega = vee(dR_UR/dq4 R_UR^T) at q = 0.
    holz::M33<double> dR, R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        holz::D1 s(0.0);
        for (int l = 0; l < 3; ++l) s = s + XU.R(l, i) * XR.R(l, j);
        R(i, j) = s.v;
        dR(i, j) = s.d[4];
      }
    const holz::M33<double> W = dR * R.transpose();
    V3<double> axis(W(2, 1), W(0, 2), W(1, 0));
    if (!(holz::norm(axis) > 0.5)) throw OsimError("'" + m.source_path + "': pro_sup does not rotate the radius about the ulna");
    axis = holz::normalized(axis);
    const V3<double> o = in_body(ulna, origin(radius));
    const V3<double> p5 = in_body(ulna, origin(mcp5));
    a->p_UE_ = o + dot(p5 - o, axis) * axis;
    a->endpoint_body_ = ulna;
  }
  // Palm normal (palmar side), fixed in the hand (capitate): normal of the
  // plane wrist centre (lunate origin), 2nd and 5th MCP joint centres.
  {
    const V3<double> pw = in_body(capitate, origin(lunate));
    const V3<double> p2 = in_body(capitate, origin(mcp2));
    const V3<double> p5 = in_body(capitate, origin(mcp5));
    V3<double> n = holz::normalized(holz::cross(p2 - pw, p5 - pw));
    // Right hand in the reference pose: the palm faces anterior (+X thorax).
    const V3<double> n_T = k0.X_TB[static_cast<std::size_t>(capitate)].R * n;
    if (n_T[0] < 0.0) n = -n;
    a->n_palm_H_ = n;
    a->hand_body_ = capitate;
  }
  // Winter's segments. Upper arm: glenohumeral centre (humerus origin) ->
  // elbow centre (ulna origin); forearm: elbow centre -> wrist centre (lunate
  // origin); hand: wrist centre -> 3rd MCP (knuckle II of the middle finger).
  auto make_segment = [&](const std::string& name, int body, int prox, int dist, const WinterSegment& w,
                          double height_fraction) {
    HolzbaurSegment s;
    s.name = name;
    s.body = body;
    const V3<double> pp = in_body(body, origin(prox)), pd = in_body(body, origin(dist));
    const double model_length = holz::norm(pd - pp);
    s.axis_B = holz::normalized(pd - pp);
    s.length_m = options.lengths_from_height ? height_fraction * options.body_height_m : model_length;
    s.mass_kg = w.mass_fraction * options.body_mass_kg;
    s.p_BCm = pp + (w.com_fraction * s.length_m) * s.axis_B;
    const double rt = w.gyration_fraction * s.length_m;
    const double rl = options.longitudinal_gyration_fraction * s.length_m;
    s.inertia_transverse_kgm2 = s.mass_kg * rt * rt;
    s.inertia_longitudinal_kgm2 = s.mass_kg * rl * rl;
    return s;
  };
  // Winter Fig. 4.1 length fractions of height: upper arm 0.186, forearm 0.146, hand 0.108.
  a->segments_.push_back(make_segment("upper_arm", humerus, humerus, ulna, options.upper_arm, 0.186));
  a->segments_.push_back(make_segment("forearm", ulna, ulna, lunate, options.forearm, 0.146));
  a->segments_.push_back(make_segment("hand", capitate, lunate, mcp3, options.hand, 0.108));
  a->warnings_.push_back("holzbaur2005: inertias from Winter's tables for body mass " +
                         std::to_string(options.body_mass_kg) + " kg (the file's masses are zero)");
  return a;
}

std::map<std::string, double> HolzbaurArm::parameters() const {
  std::map<std::string, double> p;
  p["body_mass_kg"] = options_.body_mass_kg;
  p["body_height_m"] = options_.body_height_m;
  p["lengths_from_height"] = options_.lengths_from_height ? 1.0 : 0.0;
  p["fes_force_scale"] = options_.fes_force_scale;
  p["gravity_mps2"] = options_.gravity_mps2;
  for (const auto& s : segments_) {
    p[s.name + ".mass_kg"] = s.mass_kg;
    p[s.name + ".length_m"] = s.length_m;
    p[s.name + ".inertia_transverse_kgm2"] = s.inertia_transverse_kgm2;
    p[s.name + ".inertia_longitudinal_kgm2"] = s.inertia_longitudinal_kgm2;
    for (int i = 0; i < 3; ++i) p[s.name + ".com_m." + "xyz"[i]] = s.p_BCm[i];
  }
  for (const auto& mu : muscles_) {
    p["muscle." + mu.name + ".max_isometric_force_N"] = mu.max_isometric_force_N;
    p["muscle." + mu.name + ".optimal_fibre_length_m"] = mu.optimal_fibre_length_m;
    p["muscle." + mu.name + ".tendon_slack_length_m"] = mu.tendon_slack_length_m;
    p["muscle." + mu.name + ".pennation_angle_rad"] = mu.pennation_angle_rad;
  }
  for (int i = 0; i < 3; ++i) p[std::string("endpoint_in_ulna_m.") + "xyz"[i]] = p_UE_[i];
  return p;
}

void HolzbaurMusclePath::compute(const Eigen::VectorXd& q, double& length_m, double* r) const {
  if (q.size() != kHolzbaurDofs) throw std::invalid_argument("HolzbaurMusclePath: q must have 5 entries");
  holz::D1 qd[kHolzbaurDofs];
  holz::seed(q.data(), qd);
  holz::Kinematics<holz::D1> k;
  holz::eval_kinematics(*arm_, qd, k);
  holz::eval_wrap_frames(*arm_, k);
  const holz::D1 L = holz::muscle_length(*arm_, muscle_, k);
  length_m = L.v;
  for (int j = 0; j < kHolzbaurDofs; ++j) r[j] = -L.d[j];
}

namespace {
struct HolzbaurPathScratch final : PathScratch {
  HolzbaurData data;
  bool valid = false;  // data holds the results at data.q
  std::unique_ptr<PathScratch> clone() const override { return std::make_unique<HolzbaurPathScratch>(*this); }
};
}  // namespace

std::unique_ptr<PathScratch> HolzbaurPathSet::make_scratch() const {
  auto s = std::make_unique<HolzbaurPathScratch>();
  s->data = make_holzbaur_data(*arm_);
  return s;
}

void HolzbaurPathSet::compute(const Eigen::VectorXd& q, PathScratch& scratch, Eigen::VectorXd& length_m,
                              Eigen::MatrixXd& moment_arm_m) const {
  if (q.size() != kHolzbaurDofs) throw std::invalid_argument("HolzbaurPathSet: q must have 5 entries");
  auto* s = dynamic_cast<HolzbaurPathScratch*>(&scratch);
  if (!s) throw std::invalid_argument("HolzbaurPathSet: scratch not made by this path set");
  const bool same_q =
      s->valid && std::memcmp(s->data.q.data(), q.data(), sizeof(double) * kHolzbaurDofs) == 0;  // bit for bit
  if (!same_q) {
    s->valid = false;  // stays false if the evaluation throws
    compute_stateless_muscle_geometry(*arm_, s->data, q);
    s->valid = true;
  }
  length_m = s->data.length_m;
  moment_arm_m = s->data.moment_arm_m;
}

}  // namespace fesarm
