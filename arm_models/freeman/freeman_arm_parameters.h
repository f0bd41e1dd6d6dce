#pragma once
// Segment data of the constrained arm of Freeman et al. (2008 IFAC), Fig. 2.
// The paper identifies the subject but prints only b3 = 0.27 kg m^2 and
// Ie ~ 0.005 kg m^2 (sec. 4 point 3, sec. 6); every other value here is a
// documented *choice* (configs/freeman_ilc.toml, docs/freeman_ilc.md): the
// forearm inertia is set so that b3 = 0.27 kg m^2 near the middle of the
// reference of Fig. 11 (b3 includes the strapped-on robot end effector).
namespace fesarm {

struct FreemanArmParameters {
  double gamma_rad = 0.5235987755982988;  // upper-arm depression below the horizontal, γ (30 deg)
  double l_u1_m = 0.13;   // shoulder (acromion) -> upper-arm CoM
  double l_u2_m = 0.17;   // upper-arm CoM -> elbow; upper arm length l_u1 + l_u2
  double l_f1_m = 0.20;   // elbow -> forearm CoM (forearm + hand + end effector)
  double l_f2_m = 0.15;   // forearm CoM -> thumb web Q; forearm length l_f1 + l_f2
  double m_u_kg = 2.0;    // upper-arm mass
  double m_f_kg = 2.5;    // forearm + hand + end-effector mass
  double I_u_kgm2 = 0.02;   // upper-arm inertia about the vertical through its CoM
  double I_f_kgm2 = 0.168;  // forearm inertia about the vertical through its CoM
  double I_e_kgm2 = 0.005;  // upper-arm inertia about its long axis, Ie (paper)
  double gravity_mps2 = 9.81;  // does no work on the constrained motion

  double upper_arm_length_m() const { return l_u1_m + l_u2_m; }
  double forearm_length_m() const { return l_f1_m + l_f2_m; }
};

// Throws std::invalid_argument naming the first bad field.
void validate(const FreemanArmParameters& p);

}  // namespace fesarm
