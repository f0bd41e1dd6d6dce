#pragma once
// Fig. 7 of Freeman et al.: the linearising controller eq. (19) on the full
// nonlinear plant (Simbody arm, triceps, robot) driven by an open-loop w
// (no PD), against G(s) of eq. (21) driven by the same w. The default w
// makes ϑf roughly track the reference: w = (b3 + K_M2) ϑ̈f* + K_B2 ϑ̇f*
// (the inverse of the arm part of G), advanced by 2/ωn (the activation's
// low-frequency delay).
#include <functional>

#include <Eigen/Core>

#include "studies/freeman_ilc/ilc_trial.h"

namespace fesarm {

struct LinearisationCheck {
  Eigen::VectorXd t_s, w_Nm, thf_rad, thu_rad, thf_G_rad;  // samples t_0..t_N of the reference grid
};

// w(t) = (b3 + K_M2) ϑ̈f* + K_B2 ϑ̇f* from the reference samples (finite
// differences, linear interpolation) at t + 2/ωn, b3 the design value.
std::function<double(double)> reference_tracking_w(const FreemanContext& ctx);

// The plant starts at rest at q*(0) with the triceps activation at the
// level the linearising controller asks for (so the w = 0 hold is an
// equilibrium, as G assumes); G starts at rest at ϑf*(0).
LinearisationCheck linearisation_check(const FreemanContext& ctx, const std::function<double(double)>& w);

// ϑf of G(s) eq. (21) for ratio (b3 + K_M2)/K_B2 and input w, from rest at
// thf0, sampled at t (RK4, 20 substeps per sample).
Eigen::VectorXd simulate_G(const DesignSettings& d, double ratio_s, const std::function<double(double)>& w,
                           const Eigen::VectorXd& t_s, double thf0);

std::string linearisation_csv(const LinearisationCheck& c);

}  // namespace fesarm
