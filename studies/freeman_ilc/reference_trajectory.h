#pragma once
// The reference of Fig. 11: a half ellipse in the horizontal plane whose
// chord lies at 20 deg from the y axis (x lateral, y anterior, shoulder at
// the origin), from 55 % to 95 % of the maximum reach, held for 5 s and then
// traversed in 7.5 s at constant speed along the arc. q*(t) by inverse
// kinematics (ϑf > 0 branch); Ψ: ϑu = Ψ(ϑf) (eq. (16)) by eliminating t.
#include <vector>

#include <Eigen/Core>

#include "arm_models/freeman/freeman_arm_parameters.h"

namespace fesarm {

struct ReferenceSettings {
  double angle_from_y_deg = 20.0;
  double start_reach_fraction = 0.55;
  double end_reach_fraction = 0.95;
  double semi_minor_m = 0.04;   // half-width of the ellipse (*choice*; Fig. 11 shows a flat one)
  double bulge_sign = 1.0;      // +1: towards +x (lateral), -1: medial
  double wait_s = 5.0;
  double move_s = 7.5;
};

struct Reference {
  double Ts_s = 0;
  int N = 0;                          // samples t_1..t_N compared; t_0 = 0 is the start
  std::vector<double> t_s;            // N + 1 times
  Eigen::MatrixXd q;                  // (N + 1) x 2: ϑu*, ϑf*
  Eigen::MatrixXd x;                  // (N + 1) x 2: hand (m)
  std::vector<double> psi_thf, psi_thu;  // Ψ table, ϑf ascending
  Eigen::MatrixXd curve_x;               // the reference curve (hand, m), M x 2, along the arc
  std::vector<double> curve_thu, curve_thf;  // q* at those points
  double psi(double theta_f) const;      // linear interpolation, constant beyond the ends
  double psi_slope(double theta_f) const;
};

// Throws std::invalid_argument if the settings are out of range or if ϑf*
// is not strictly monotone over the movement (Ψ must be a function, sec. 4 (1)).
Reference make_reference(const FreemanArmParameters& arm, const ReferenceSettings& s, double Ts_s);

}  // namespace fesarm
