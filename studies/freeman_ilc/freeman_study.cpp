#include "studies/freeman_ilc/freeman_study.h"

#include <cmath>

#include "engine/simulate.h"

namespace fesarm {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

FreemanStudy read_freeman_study(const Config& c) {
  FreemanStudy s;
  const FreemanStudy d;
  // [arm]
  s.arm.gamma_rad = c.number("arm.gamma_deg", d.arm.gamma_rad / kDeg, 1.0, 80.0) * kDeg;
  s.arm.l_u1_m = c.number("arm.l_u1_m", d.arm.l_u1_m, 0.0, 1.0, true);
  s.arm.l_u2_m = c.number("arm.l_u2_m", d.arm.l_u2_m, 0.0, 1.0, true);
  s.arm.l_f1_m = c.number("arm.l_f1_m", d.arm.l_f1_m, 0.0, 1.0, true);
  s.arm.l_f2_m = c.number("arm.l_f2_m", d.arm.l_f2_m, 0.0, 1.0, true);
  s.arm.m_u_kg = c.number("arm.m_u_kg", d.arm.m_u_kg, 0.0, 50.0, true);
  s.arm.m_f_kg = c.number("arm.m_f_kg", d.arm.m_f_kg, 0.0, 50.0, true);
  s.arm.I_u_kgm2 = c.number("arm.I_u_kgm2", d.arm.I_u_kgm2, 0.0, 5.0, true);
  s.arm.I_f_kgm2 = c.number("arm.I_f_kgm2", d.arm.I_f_kgm2, 0.0, 5.0, true);
  s.arm.I_e_kgm2 = c.number("arm.I_e_kgm2", d.arm.I_e_kgm2, 0.0, 1.0);
  s.arm.gravity_mps2 = c.number("arm.gravity_mps2", d.arm.gravity_mps2, 0.0, 20.0);
  try {
    validate(s.arm);
  } catch (const std::invalid_argument& e) {
    c.fail("arm.I_e_kgm2", e.what());
  }
  // [friction]
  auto friction = [&](const std::string& k, JointFrictionModel& f, const JointFrictionModel& fd) {
    f.viscous_Nms_per_rad = c.number(k + ".viscous_Nms_per_rad", fd.viscous_Nms_per_rad, 0.0, 10.0);
    f.coulomb_Nm = c.number(k + ".coulomb_Nm", fd.coulomb_Nm, 0.0, 10.0);
    f.smoothing_radps = c.number(k + ".smoothing_radps", fd.smoothing_radps, 0.0, 10.0, true);
  };
  JointFrictionModel fdef{0.05, 0.02, 0.01};
  friction("friction.shoulder", s.shoulder_friction, fdef);
  friction("friction.elbow", s.elbow_friction, fdef);
  friction("controller.elbow_friction_model", s.elbow_friction_model, s.elbow_friction);
  // [triceps] and [controller.triceps_model]: every constant of the muscle type
  const MuscleTypeInfo info = FreemanTricepsMuscle::type_info();
  NamedValues tv, mv;
  for (const ConstantSpec& k : info.constants)
    tv[k.key] = c.number("triceps." + k.key, k.default_value, k.min_value, k.max_value);
  for (const ConstantSpec& k : info.constants)
    mv[k.key] = c.number("controller.triceps_model." + k.key, tv[k.key], k.min_value, k.max_value);
  MuscleParameters mp{"triceps", 1.0, 1.0, 1.0};
  try {
    s.triceps = dynamic_cast<const FreemanTricepsMuscle&>(*info.make(mp, tv)).constants();
    s.triceps_model = dynamic_cast<const FreemanTricepsMuscle&>(*info.make(mp, mv)).constants();
  } catch (const std::invalid_argument& e) {
    c.fail("triceps.threshold_us", e.what());
  }
  // [robot]
  s.robot.K_K1_Nm_per_rad = c.number("robot.K_K1_Nm_per_rad", d.robot.K_K1_Nm_per_rad, 0.0, 1e4);
  s.robot.K_B1_Nms_per_rad = c.number("robot.K_B1_Nms_per_rad", d.robot.K_B1_Nms_per_rad, 0.0, 1e3);
  s.robot.K_M1_Nms2_per_rad = c.number("robot.K_M1_Nms2_per_rad", d.robot.K_M1_Nms2_per_rad, 0.0, 10.0);
  s.robot.K_B2_Nms_per_rad = c.number("robot.K_B2_Nms_per_rad", d.robot.K_B2_Nms_per_rad, 0.0, 1e3, true);
  s.robot.K_M2_Nms2_per_rad = c.number("robot.K_M2_Nms2_per_rad", d.robot.K_M2_Nms2_per_rad, 0.0, 10.0);
  s.robot.shoulder_target = c.string("robot.shoulder_target", d.robot.shoulder_target, {"psi", "intersection", "intersection_end", "intersection_line", "intersection_prev"});
  // [design]
  s.b3_design_kgm2 = c.number("design.b3_kgm2", d.b3_design_kgm2, 0.0, 10.0, true);
  s.design.omega_n_radps = c.number("design.omega_n_radps", s.triceps_model.omega_n_radps, 0.0, 100.0, true);
  s.design.K_B2_Nms_per_rad = s.robot.K_B2_Nms_per_rad;
  s.design.zn_kp_factor = c.number("design.zn_kp_factor", d.design.zn_kp_factor, 0.0, 2.0, true);
  s.design.zn_td_factor = c.number("design.zn_td_factor", d.design.zn_td_factor, 0.0, 1.0);
  // [reference]
  auto& r = s.reference;
  r.angle_from_y_deg = c.number("reference.angle_from_y_deg", d.reference.angle_from_y_deg, -90.0, 90.0);
  r.start_reach_fraction = c.number("reference.start_reach_fraction", d.reference.start_reach_fraction, 0.0, 1.0, true);
  r.end_reach_fraction = c.number("reference.end_reach_fraction", d.reference.end_reach_fraction, 0.0, 0.999);
  if (!(r.end_reach_fraction > r.start_reach_fraction))
    c.fail("reference.end_reach_fraction", "must exceed reference.start_reach_fraction");
  r.semi_minor_m = c.number("reference.semi_minor_m", d.reference.semi_minor_m, 0.0, 0.5);
  r.bulge_sign = c.number("reference.bulge_sign", d.reference.bulge_sign, -1.0, 1.0);
  if (std::abs(r.bulge_sign) != 1.0) c.fail("reference.bulge_sign", "must be 1 or -1");
  r.wait_s = c.number("reference.wait_s", d.reference.wait_s, 0.0, 60.0);
  r.move_s = c.number("reference.move_s", d.reference.move_s, 0.0, 120.0, true);
  // [ilc]
  auto& il = s.ilc;
  il.algorithm = c.string("ilc.algorithm", d.ilc.algorithm, {"adjoint", "norm_optimal"});
  il.beta = c.number("ilc.beta", d.ilc.beta, 0.0, 10.0, true);
  il.norm_optimal_weight = c.number("ilc.norm_optimal_weight", d.ilc.norm_optimal_weight, 0.0, 1e6, true);
  il.trials = static_cast<int>(c.integer("ilc.trials", d.ilc.trials, 1, 1000));
  il.sample_time_s = c.number("ilc.sample_time_s", d.ilc.sample_time_s, 1e-4, 0.5);
  il.design_ratios = c.numbers("ilc.design_ratios", d.ilc.design_ratios, 0, 1e-3, 100.0);
  il.criterion_betas = c.numbers("ilc.criterion_betas", d.ilc.criterion_betas, 0, 1e-6, 100.0);
  // [perturbations]
  auto& pb = s.perturbations;
  pb.noise_std_deg = c.number("perturbations.noise_std_deg", 0.0, 0.0, 10.0);
  pb.disturbance_Nm = c.number("perturbations.disturbance_Nm", 0.0, 0.0, 10.0);
  pb.disturbance_frequency_Hz = c.number("perturbations.disturbance_frequency_Hz", 0.2, 0.0, 10.0);
  pb.fatigue_per_trial = c.number("perturbations.fatigue_per_trial", 0.0, 0.0, 0.5);
  pb.seed = c.integer("perturbations.seed", 1, 0, 1L << 40);
  // [sensitivity]
  s.ellipse_sensitivity.semi_minor_m = c.numbers("sensitivity.ellipse_semi_minor_m",
                                                 d.ellipse_sensitivity.semi_minor_m, 0, 1e-3, 0.5);
  s.ellipse_sensitivity.trials =
      static_cast<int>(c.integer("sensitivity.ellipse_trials", d.ellipse_sensitivity.trials, 0, 1000));
  // [integrator]
  // Issue 26: by default explicit Dormand-Prince 5(4) ("erk") on the 2
  // coordinates (the arm is not stiff: docs/freeman_ilc.md), each step
  // ending on the sample grid, where the ILC input's slope jumps. Before:
  // method = "cvode", state = "mobilities" (BDF on the 3 mobilities with
  // projection onto the forearm constraint). Only CVODE projects, so "erk"
  // needs the coordinates.
  s.integrator.method = c.string("integrator.method", std::string("erk"), {"erk", "cvode"});
  const std::string state = c.string("integrator.state", std::string("coordinates"), {"coordinates", "mobilities"});
  s.step_coordinates = state == "coordinates";
  if (s.integrator.method == "erk" && !s.step_coordinates)
    c.fail("integrator.state", "= \"mobilities\" needs integrator.method = \"cvode\" (only CVODE projects onto "
                               "the forearm constraint; \"erk\" steps the coordinates)");
  s.integrator.stop_at_outputs = s.integrator.method == "erk";
  s.integrator.relative_tolerance = c.number("integrator.relative_tolerance", 1e-7, 1e-12, 1e-2);
  s.integrator.absolute_tolerance = c.number("integrator.absolute_tolerance", 1e-9, 1e-14, 1e-2);
  s.integrator.max_step_s = c.number("integrator.max_step_s", il.sample_time_s, 0.0, 1.0);
  // Bounded allocation: the trial records one sample per Ts (the engine's
  // output-grid rule), and norm-optimal ILC keeps three N x N matrices.
  try {
    validate_output_grid(r.wait_s + r.move_s, il.sample_time_s);
  } catch (const std::invalid_argument& e) {
    c.fail("ilc.sample_time_s", std::string(e.what()) + " (reference.wait_s + reference.move_s)");
  }
  const double samples = std::round((r.wait_s + r.move_s) / il.sample_time_s);
  constexpr double kMaxLiftedBytes = 1024.0 * 1024.0 * 1024.0;
  if (il.algorithm == "norm_optimal" && 3.0 * 8.0 * samples * samples > kMaxLiftedBytes)
    c.fail("ilc.sample_time_s", "norm-optimal ILC with " + std::to_string(static_cast<long>(samples)) +
                                    " samples needs three " + std::to_string(static_cast<long>(samples)) + " x " +
                                    std::to_string(static_cast<long>(samples)) +
                                    " matrices (more than 1 GiB); use a longer sample time or ilc.algorithm = "
                                    "\"adjoint\"");
  try {
    make_reference(s.arm, s.reference, il.sample_time_s);
  } catch (const std::exception& e) {
    c.fail("reference.semi_minor_m", e.what());
  }
  c.reject_unknown();
  return s;
}

toml::table effective_config(const FreemanStudy& s) {
  toml::table t;
  toml::table arm{{"gamma_deg", s.arm.gamma_rad / kDeg}, {"l_u1_m", s.arm.l_u1_m}, {"l_u2_m", s.arm.l_u2_m},
                  {"l_f1_m", s.arm.l_f1_m}, {"l_f2_m", s.arm.l_f2_m}, {"m_u_kg", s.arm.m_u_kg},
                  {"m_f_kg", s.arm.m_f_kg}, {"I_u_kgm2", s.arm.I_u_kgm2}, {"I_f_kgm2", s.arm.I_f_kgm2},
                  {"I_e_kgm2", s.arm.I_e_kgm2}, {"gravity_mps2", s.arm.gravity_mps2}};
  t.insert("arm", arm);
  auto fr = [](const JointFrictionModel& f) {
    return toml::table{{"viscous_Nms_per_rad", f.viscous_Nms_per_rad}, {"coulomb_Nm", f.coulomb_Nm},
                       {"smoothing_radps", f.smoothing_radps}};
  };
  t.insert("friction", toml::table{{"shoulder", fr(s.shoulder_friction)}, {"elbow", fr(s.elbow_friction)}});
  auto tri = [](const FreemanTricepsConstants& k) {
    return toml::table{{"pulse_width_max_us", k.pulse_width_max_us}, {"threshold_us", k.threshold_us},
                       {"saturation_us", k.saturation_us}, {"torque_max_Nm", k.torque_max_Nm},
                       {"omega_n_radps", k.omega_n_radps}, {"fa_beta_opt_rad", k.fa_beta_opt_rad},
                       {"fa_width_rad", k.fa_width_rad}, {"fv_slope_s_per_rad", k.fv_slope_s_per_rad},
                       {"passive_stiffness_Nm_per_rad", k.passive_stiffness_Nm_per_rad},
                       {"passive_rest_rad", k.passive_rest_rad},
                       {"passive_damping_Nms_per_rad", k.passive_damping_Nms_per_rad},
                       {"moment_arm_m", k.moment_arm_m}, {"length_at_zero_m", k.length_at_zero_m}};
  };
  t.insert("triceps", tri(s.triceps));
  t.insert("controller", toml::table{{"triceps_model", tri(s.triceps_model)},
                                     {"elbow_friction_model", fr(s.elbow_friction_model)}});
  t.insert("robot", toml::table{{"K_K1_Nm_per_rad", s.robot.K_K1_Nm_per_rad},
                                {"K_B1_Nms_per_rad", s.robot.K_B1_Nms_per_rad},
                                {"K_M1_Nms2_per_rad", s.robot.K_M1_Nms2_per_rad},
                                {"K_B2_Nms_per_rad", s.robot.K_B2_Nms_per_rad},
                                {"K_M2_Nms2_per_rad", s.robot.K_M2_Nms2_per_rad},
                                {"shoulder_target", s.robot.shoulder_target}});
  t.insert("design", toml::table{{"b3_kgm2", s.b3_design_kgm2}, {"omega_n_radps", s.design.omega_n_radps},
                                 {"zn_kp_factor", s.design.zn_kp_factor}, {"zn_td_factor", s.design.zn_td_factor}});
  const auto& r = s.reference;
  t.insert("reference", toml::table{{"angle_from_y_deg", r.angle_from_y_deg},
                                    {"start_reach_fraction", r.start_reach_fraction},
                                    {"end_reach_fraction", r.end_reach_fraction}, {"semi_minor_m", r.semi_minor_m},
                                    {"bulge_sign", r.bulge_sign}, {"wait_s", r.wait_s}, {"move_s", r.move_s}});
  toml::array ratios, betas;
  for (double v : s.ilc.design_ratios) ratios.push_back(v);
  for (double v : s.ilc.criterion_betas) betas.push_back(v);
  t.insert("ilc", toml::table{{"algorithm", s.ilc.algorithm}, {"beta", s.ilc.beta},
                              {"norm_optimal_weight", s.ilc.norm_optimal_weight}, {"trials", s.ilc.trials},
                              {"sample_time_s", s.ilc.sample_time_s}, {"design_ratios", ratios},
                              {"criterion_betas", betas}});
  const auto& p = s.perturbations;
  t.insert("perturbations", toml::table{{"noise_std_deg", p.noise_std_deg}, {"disturbance_Nm", p.disturbance_Nm},
                                        {"disturbance_frequency_Hz", p.disturbance_frequency_Hz},
                                        {"fatigue_per_trial", p.fatigue_per_trial}, {"seed", p.seed}});
  toml::array widths;
  for (double v : s.ellipse_sensitivity.semi_minor_m) widths.push_back(v);
  t.insert("sensitivity", toml::table{{"ellipse_semi_minor_m", widths},
                                      {"ellipse_trials", s.ellipse_sensitivity.trials}});
  t.insert("integrator", toml::table{{"method", s.integrator.method},
                                     {"state", s.step_coordinates ? "coordinates" : "mobilities"},
                                     {"relative_tolerance", s.integrator.relative_tolerance},
                                     {"absolute_tolerance", s.integrator.absolute_tolerance},
                                     {"max_step_s", s.integrator.max_step_s}});
  return t;
}

}  // namespace fesarm
