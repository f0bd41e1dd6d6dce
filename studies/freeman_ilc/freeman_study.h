#pragma once
// Everything one Freeman ILC study needs, read from a strict TOML config
// (configs/freeman_ilc.toml documents every key and its source).
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "arm_models/freeman/freeman_arm_parameters.h"
#include "engine/config_reader.h"
#include "engine/integrator.h"
#include "muscles/freeman_triceps.h"
#include "studies/freeman_ilc/impedance_assistance.h"
#include "studies/freeman_ilc/linear_design.h"
#include "studies/freeman_ilc/linearising_pd.h"
#include "studies/freeman_ilc/reference_trajectory.h"

namespace fesarm {

struct IlcSettings {
  std::string algorithm = "adjoint";      // "adjoint" (eq. 22) or "norm_optimal"
  double beta = 0.2;                      // adjoint gain (paper)
  double norm_optimal_weight = 0.1;       // w of (G^T G + w I)^{-1} G^T
  int trials = 20;
  double sample_time_s = 0.01;
  std::vector<double> design_ratios{0.03, 0.07, 0.4, 0.8, 1.5};  // Fig. 9, 12
  std::vector<double> criterion_betas{0.2, 0.5, 1.0, 1.5, 2.0};  // Fig. 10
};

struct Perturbations {  // beyond the paper
  double noise_std_deg = 0.0;        // on the measured ϑf used by the ILC update
  double disturbance_Nm = 0.0;       // sinusoidal torque on ϑf, random phase each trial
  double disturbance_frequency_Hz = 0.2;
  double fatigue_per_trial = 0.0;    // active triceps strength × (1 - f)^k
  long seed = 1;
};

// The matched model re-run with other ellipse half-widths (the paper does
// not print the minor axis; issue 20): trial-k errors against the width.
struct EllipseSensitivity {
  std::vector<double> semi_minor_m{0.02, 0.03, 0.04, 0.05, 0.06};
  int trials = 4;  // 0 = off
};

struct FreemanStudy {
  FreemanArmParameters arm;
  FreemanTricepsConstants triceps;            // the plant's muscle
  FreemanTricepsConstants triceps_model;      // what the linearising controller assumes
  JointFrictionModel shoulder_friction, elbow_friction, elbow_friction_model;
  AssistanceGains robot;
  DesignSettings design;
  double b3_design_kgm2 = 0.27;               // identified b3 (paper)
  ReferenceSettings reference;
  IlcSettings ilc;
  Perturbations perturbations;
  EllipseSensitivity ellipse_sensitivity;
  IntegratorSettings integrator;
  // integrator.state: true = step the coordinates [ϑu, ϑf] (engine/
  // coordinate_arm_system.h, no projection), false = the 3 mobilities with
  // CVODE's projection onto the forearm constraint (before issue 26).
  bool step_coordinates = true;
  // (b3 + K_M2)/K_B2 of the real arm: selects the feedback controller (P_0.45 in the paper)
  double matched_ratio_s() const {
    return (b3_design_kgm2 + robot.K_M2_Nms2_per_rad) / robot.K_B2_Nms_per_rad;
  }
};

// Reads and validates every key (ConfigError names file, key and value);
// calls reject_unknown().
FreemanStudy read_freeman_study(const Config& config);
// Every effective value, in the config's own schema.
toml::table effective_config(const FreemanStudy& s);

}  // namespace fesarm
