#include "arm_models/holzbaur2005/muscle_geometry.h"

#include <cmath>
#include <stdexcept>

#include "arm_models/holzbaur2005/arm_eval.h"

namespace fesarm {

using holz::D1;
using holz::D2;

namespace {
void check(const Eigen::VectorXd& q) {
  if (q.size() != kHolzbaurDofs) throw std::invalid_argument("holzbaur2005: q must have 5 entries");
}
// The previous-wrap memory of muscle i, or nullptr when the option is off.
std::vector<holz::WrapBranch>* memory_of(const HolzbaurArm& arm, HolzbaurData& data, int i) {
  if (!arm.options().previous_wrap_memory) return nullptr;
  data.wrap_memory.resize(static_cast<std::size_t>(arm.num_muscles()));
  return &data.wrap_memory[static_cast<std::size_t>(i)];
}
}  // namespace

namespace {
void geometry_from(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q, const holz::Kinematics<D1>& k,
                   bool with_memory) {
  data.q = q;
  data.length_m.resize(arm.num_muscles());
  data.moment_arm_m.resize(arm.num_muscles(), kHolzbaurDofs);
  data.wraps_engaged.resize(static_cast<std::size_t>(arm.num_muscles()));
  for (int i = 0; i < arm.num_muscles(); ++i) {
    const D1 L = holz::muscle_length<D1>(arm, i, k, &data.wraps_engaged[static_cast<std::size_t>(i)], nullptr,
                                         with_memory ? memory_of(arm, data, i) : nullptr);
    data.length_m[i] = L.v;
    for (int j = 0; j < kHolzbaurDofs; ++j) data.moment_arm_m(i, j) = -L.d[j];
  }
}
}  // namespace

namespace {
// The kinematics (first derivatives) and wrap frames at q, then every muscle's path.
const holz::Kinematics<D1>& geometry_pass(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q,
                                          bool with_memory) {
  check(q);
  D1 qd[kHolzbaurDofs];
  holz::seed(q.data(), qd);
  holz::Kinematics<D1>& k = data.kinematics_d1;
  holz::eval_kinematics(arm, qd, k);
  holz::eval_wrap_frames(arm, k);
  geometry_from(arm, data, q, k, with_memory);
  return k;
}
}  // namespace

void compute_muscle_geometry(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  geometry_pass(arm, data, q, true);
}

void compute_stateless_muscle_geometry(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  geometry_pass(arm, data, q, false);
}

void compute_muscle_geometry_and_gravity(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  const holz::Kinematics<D1>& k = geometry_pass(arm, data, q, true);
  D1 V(0.0);
  const double g = arm.options().gravity_mps2;
  for (const HolzbaurSegment& s : arm.segments())
    V = V + (s.mass_kg * g) * holz::apply(k.X_TB[static_cast<std::size_t>(s.body)], s.p_BCm)[1];
  data.gravity_torque_Nm.resize(kHolzbaurDofs);
  for (int j = 0; j < kHolzbaurDofs; ++j) data.gravity_torque_Nm[j] = -V.d[j];
}

Eigen::VectorXd muscle_lengths_m(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  check(q);
  holz::Kinematics<double>& k = data.kinematics;
  holz::eval_kinematics(arm, q.data(), k);
  holz::eval_wrap_frames(arm, k);
  Eigen::VectorXd L(arm.num_muscles());
  data.wraps_engaged.resize(static_cast<std::size_t>(arm.num_muscles()));
  for (int i = 0; i < arm.num_muscles(); ++i)
    L[i] = holz::muscle_length<double>(arm, i, k, &data.wraps_engaged[static_cast<std::size_t>(i)], nullptr,
                               memory_of(arm, data, i));
  return L;
}

std::array<Eigen::MatrixXd, kHolzbaurDofs> moment_arm_derivatives(const HolzbaurArm& arm, HolzbaurData& data,
                                                                  const Eigen::VectorXd& q) {
  check(q);
  D2 qd[kHolzbaurDofs];
  holz::seed(q.data(), qd);
  holz::Kinematics<D2> k;
  holz::eval_kinematics(arm, qd, k);
  holz::eval_wrap_frames(arm, k);
  std::array<Eigen::MatrixXd, kHolzbaurDofs> dR;
  for (auto& m : dR) m.resize(arm.num_muscles(), kHolzbaurDofs);
  for (int i = 0; i < arm.num_muscles(); ++i) {
    const D2 L = holz::muscle_length<D2>(arm, i, k, nullptr, nullptr, memory_of(arm, data, i));
    for (int j = 0; j < kHolzbaurDofs; ++j)
      for (int kk = 0; kk < kHolzbaurDofs; ++kk) dR[kk](i, j) = -L.d[j].d[kk];
  }
  data.q = q;
  return dR;
}

Eigen::MatrixXd moment_arm_derivative_times_force(const HolzbaurArm& arm, HolzbaurData& data,
                                                  const Eigen::VectorXd& q, const Eigen::VectorXd& force_N) {
  if (force_N.size() != arm.num_muscles()) throw std::invalid_argument("holzbaur2005: one force per muscle");
  const auto dR = moment_arm_derivatives(arm, data, q);
  Eigen::MatrixXd K(kHolzbaurDofs, kHolzbaurDofs);
  for (int k = 0; k < kHolzbaurDofs; ++k) K.col(k) = dR[static_cast<std::size_t>(k)].transpose() * force_N;
  return K;
}

Eigen::VectorXd lengthening_speeds_mps(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& qdot) {
  if (qdot.size() != kHolzbaurDofs) throw std::invalid_argument("holzbaur2005: qdot must have 5 entries");
  compute_muscle_geometry(arm, data, q);
  return -data.moment_arm_m * qdot;
}

Eigen::VectorXd max_isometric_force_N(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q,
                                      Eigen::VectorXd* normalised_fibre_length) {
  const OsimMuscleCurves& cv = arm.osim().curves;
  if (!cv.present) throw std::invalid_argument("holzbaur2005: the model file has no Schutte1993Muscle curves in <defaults>");
  const Eigen::VectorXd L = muscle_lengths_m(arm, data, q);
  Eigen::VectorXd f(arm.num_muscles());
  if (normalised_fibre_length) normalised_fibre_length->resize(arm.num_muscles());
  for (int i = 0; i < arm.num_muscles(); ++i) {
    const HolzbaurMuscle& mu = arm.muscle(i);
    const double lopt = mu.optimal_fibre_length_m, lts = mu.tendon_slack_length_m;
    const double h = lopt * std::sin(mu.pennation_angle_rad);  // constant fibre thickness
    auto along = [&](double lm) { return std::sqrt(std::max(lm * lm - h * h, 0.0)); };  // l_M cos(alpha)
    // residual(lm) = tendon force - fibre force along the tendon (per F0); increasing in lm... search by bisection.
    auto residual = [&](double lm) {
      const double cosa = along(lm) / lm;
      const double lt = L[i] - along(lm);
      const double ft = cv.tendon_force_length((lt - lts) / lts);
      const double fm = (cv.active_force_length(lm / lopt) + cv.passive_force_length(lm / lopt)) * cosa;
      return ft - fm;
    };
    // Fibre length range: from max(h, 0.3 lopt) up to the length with a slack tendon.
    double lo = std::max(h * 1.0000001, 1e-6 * lopt);
    double hi = std::sqrt(std::max(L[i] - lts, 0.0) * std::max(L[i] - lts, 0.0) + h * h);
    double lm;
    // residual(lo) > 0 (short fibres, stretched tendon), residual(hi) <= 0 (slack tendon).
    if (!(hi > lo)) {
      lm = lo;  // muscle-tendon shorter than the slack tendon: fibres at their minimum
    } else if (residual(hi) >= 0.0) {
      lm = hi;  // fibres carry no force with a slack tendon
    } else if (residual(lo) <= 0.0) {
      lm = lo;
    } else {
      for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (residual(mid) > 0.0) lo = mid; else hi = mid;
      }
      lm = 0.5 * (lo + hi);
    }
    const double cosa = along(lm) / lm;
    f[i] = mu.max_isometric_force_N * std::max(cv.active_force_length(lm / lopt), 0.0) * cosa;
    if (normalised_fibre_length) (*normalised_fibre_length)[i] = lm / lopt;
  }
  return f;
}

std::vector<std::string> engaged_wraps(const HolzbaurArm& arm, const HolzbaurData& data, int muscle) {
  std::vector<std::string> out;
  const OsimModel& m = arm.osim();
  const OsimMuscle& mu = m.muscles[static_cast<std::size_t>(arm.muscle(muscle).osim_index)];
  const unsigned e = data.wraps_engaged[static_cast<std::size_t>(muscle)];
  for (std::size_t w = 0; w < mu.wraps.size(); ++w)
    if (e & (1u << w)) out.push_back(m.wrap_objects[static_cast<std::size_t>(mu.wraps[w].wrap_object)].name);
  return out;
}

}  // namespace fesarm
