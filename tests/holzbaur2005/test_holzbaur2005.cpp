// Tests of the Holzbaur 2005 arm (issue 4): reader, kinematics, muscle paths
// against OpenSim 4.6's reference tables, exact derivatives vs finite
// differences, gravity, Jacobian, engine integration.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>

#include <Eigen/LU>
#include <sstream>

#include "arm_models/holzbaur2005/arm_statics.h"
#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"
#include "engine/data.h"
#include "engine/forward_dynamics.h"
#include "muscles/muscle_registry.h"
#include "holzbaur_test_support.h"
#include "reference_data.h"

using fesarm::HolzbaurArm;
using fesarm::HolzbaurArmOptions;
namespace S = SimTK;

namespace {

std::shared_ptr<const HolzbaurArm> arm16() { return fesarm::test::holzbaur_arm16(); }

Eigen::VectorXd vec(const double* q) { Eigen::VectorXd v(5); for (int i = 0; i < 5; ++i) v[i] = q[i]; return v; }

// Random postures inside the coordinate ranges (shoulder_elv 10..120 deg).
std::vector<Eigen::VectorXd> postures(int n, unsigned seed) { return fesarm::test::holzbaur_random_postures(n, seed); }

std::string slurp(const std::string& p) { std::ifstream in(p); std::stringstream s; s << in.rdbuf(); return s.str(); }

}  // namespace

TEST_CASE("holzbaur2005_loads_16_muscles_with_file_values", "[holzbaur2005]") {
  const auto arm = arm16();
  REQUIRE(arm->num_muscles() == 16);
  // muscles16.csv (F0 from the file, 50 % scaling, lopt, lts, pennation).
  struct Row { const char* n; double F0, lopt, lts, pen; };
  const Row rows[] = {{"BIClong", 624.3, 0.1157, 0.2723, 0.0},    {"BICshort", 435.56, 0.1321, 0.1923, 0.0},
                      {"BRA", 987.26, 0.0858, 0.0535, 0.0},       {"DELT1", 1142.6, 0.0976, 0.093, 0.383972},
                      {"DELT2", 1142.6, 0.1078, 0.1095, 0.261799}, {"DELT3", 259.88, 0.1367, 0.038, 0.314159},
                      {"INFSP", 1210.84, 0.0755, 0.0308, 0.322886}, {"LAT1", 389.1, 0.254, 0.12, 0.436332},
                      {"LAT2", 389.1, 0.2324, 0.1765, 0.331613},  {"LAT3", 281.66, 0.2789, 0.1403, 0.366519},
                      {"PECM1", 364.41, 0.1442, 0.0028, 0.296706}, {"PECM3", 390.55, 0.1385, 0.132, 0.436332},
                      {"PT", 566.22, 0.0492, 0.098, 0.174533},    {"SUPSP", 487.82, 0.0682, 0.0395, 0.122173},
                      {"TRIlat", 624.3, 0.1138, 0.098, 0.15708},  {"TRImed", 624.3, 0.1138, 0.0908, 0.15708}};
  const int npts[] = {11, 8, 4, 4, 4, 3, 2, 5, 5, 5, 4, 5, 5, 3, 5, 5};
  int k = 0;
  for (const Row& r : rows) {
    const int i = arm->muscle_index(r.n);
    REQUIRE(i >= 0);
    const auto& m = arm->muscle(i);
    CHECK(m.file_max_isometric_force_N == Approx(r.F0));
    CHECK(m.max_isometric_force_N == Approx(0.5 * r.F0));
    CHECK(m.optimal_fibre_length_m == Approx(r.lopt));
    CHECK(m.tendon_slack_length_m == Approx(r.lts));
    CHECK(m.pennation_angle_rad == Approx(r.pen).margin(1e-6));
    CHECK(arm->osim().muscles[m.osim_index].points.size() == static_cast<std::size_t>(npts[k++]));
  }
  // Every other muscle is loadable too.
  HolzbaurArmOptions all;
  all.osim_path = fesarm::holzbaur2005_default_osim_path();
  all.muscles.clear();
  const auto full = HolzbaurArm::load(all);
  CHECK(full->num_muscles() == 50);
  auto data = fesarm::make_holzbaur_data(*full);
  const Eigen::VectorXd L = fesarm::muscle_lengths_m(*full, data, Eigen::VectorXd::Zero(5));
  CHECK(L.allFinite());
  CHECK(L.minCoeff() > 0.0);
}

TEST_CASE("holzbaur2005_reader_reports_element_and_line", "[holzbaur2005][reader]") {
  const std::string text = slurp(fesarm::holzbaur2005_default_osim_path());
  auto expect_error = [&](const std::string& from, const std::string& to, const std::string& needle) {
    std::string t = text;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    try {
      fesarm::read_osim_model_from_string(t, "bad.osim");
      FAIL("no error for " << needle);
    } catch (const fesarm::OsimError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(needle) != std::string::npos);
    }
  };
  {  // an unsupported joint type, named with its line
    std::string t = text;
    const auto at = t.find("<CustomJoint name=\"elbow\">");
    REQUIRE(at != std::string::npos);
    const auto close = t.find("</CustomJoint>", at);
    t.replace(close, 14, "</BallJoint>");
    t.replace(at, 12, "<BallJoint");
    try {
      fesarm::read_osim_model_from_string(t, "bad.osim");
      FAIL("no error for BallJoint");
    } catch (const fesarm::OsimError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find("<BallJoint name=\"elbow\"> (line 3212)") != std::string::npos);
      CHECK(std::string(e.what()).find("unsupported joint type") != std::string::npos);
    }
  }
  expect_error("<parent_body> humerus </parent_body>", "<parent_body> humerusX </parent_body>", "humerusX");
  expect_error("<location_in_parent> 0.006100000000 -0.290400000000", "<location_in_parent> 0.0061x -0.290400000000",
               "bad number '0.0061x'");
  expect_error("<wrap_object> Elbow_BIC_BRD </wrap_object>", "<wrap_object> NoSuchWrap </wrap_object>",
               "<Schutte1993Muscle name=\"BIClong\"> (line 906)");
  expect_error("<inner_radius> 0.00800000 </inner_radius>", "<inner_radius> -0.008 </inner_radius>",
               "<WrapTorus name=\"INFSP\"> (line 2675) > <inner_radius>: must be > 0");
  // Supported-but-ignored content is listed.
  const fesarm::OsimModel m = fesarm::read_osim_model_from_string(text, "ok.osim");
  const std::string w = fesarm::ignored_content_warning(m);
  CHECK(w.find("VisibleObject") != std::string::npos);
  CHECK(w.find("MarkerSet") != std::string::npos);
  // 79 of the 94 transform axes naming a coordinate have no function (identity).
  int identity = 0;
  for (const auto& b : m.bodies)
    for (const auto& ax : b.joint.axes) if (ax.coordinate >= 0 && ax.function < 0) ++identity;
  CHECK(identity == 79);
}

TEST_CASE("holzbaur2005_kinematics_match_opensim_body_origins", "[holzbaur2005][reference]") {
  const auto arm = arm16();
  const auto rows = fesarm::test::read_reference_bodies(FESARM_HOLZBAUR2005_REFERENCE_DIR);
  double max_err = 0.0;
  for (const auto& r : rows) {
    for (const auto& [body, p] : r.origin) {
      const auto pose = fesarm::body_pose(*arm, vec(r.q), body);
      for (int i = 0; i < 3; ++i) max_err = std::max(max_err, std::fabs(pose.p_TB[i] - p[i]));
    }
  }
  std::printf("holzbaur2005: body origins vs OpenSim: max |error| = %.3g m over %zu postures\n", max_err, rows.size());
  CHECK(max_err < 1e-5);
}

// The comparison with OpenSim's tables is in test_opensim_reference.cpp.

// Issue 26: an evaluation reuses the kinematics scratch of HolzbaurData
// (coordinates, body poses, wrap frames, the derivative frames filled on
// first use, the path vectors). Whatever was evaluated before, the results at
// a posture must be those of a fresh data object, bit for bit, and the
// per-muscle path of the engine must give the same rows.
TEST_CASE("holzbaur2005_reused_scratch_gives_the_results_of_fresh_data", "[holzbaur2005][derivatives]") {
  const auto arm = arm16();
  auto reused = fesarm::make_holzbaur_data(*arm);
  int k = 0;
  for (const Eigen::VectorXd& q : postures(24, 11)) {
    auto fresh = fesarm::make_holzbaur_data(*arm);
    fesarm::compute_muscle_geometry_and_gravity(*arm, fresh, q);
    const Eigen::VectorXd L_fresh = fesarm::muscle_lengths_m(*arm, fresh, q);
    // the reused object: other postures and other entry points in between
    if (k % 3 == 1) fesarm::muscle_lengths_m(*arm, reused, q + Eigen::VectorXd::Constant(5, 0.05));
    fesarm::compute_muscle_geometry_and_gravity(*arm, reused, q);
    CHECK(reused.length_m == fresh.length_m);
    CHECK(reused.moment_arm_m == fresh.moment_arm_m);
    CHECK(reused.gravity_torque_Nm == fresh.gravity_torque_Nm);
    CHECK(reused.wraps_engaged == fresh.wraps_engaged);
    CHECK(fesarm::muscle_lengths_m(*arm, reused, q) == L_fresh);
    for (int i = 0; i < arm->num_muscles(); ++i) {
      double L = 0, r[5];
      fesarm::HolzbaurMusclePath(arm, i).compute(q, L, r);
      CHECK(L == fresh.length_m[i]);
      for (int j = 0; j < 5; ++j) CHECK(r[j] == fresh.moment_arm_m(i, j));
    }
    if (k % 8 == 0) {
      const auto dR_fresh = fesarm::moment_arm_derivatives(*arm, fresh, q);
      fesarm::compute_muscle_geometry(*arm, reused, q - Eigen::VectorXd::Constant(5, 0.03));
      const auto dR = fesarm::moment_arm_derivatives(*arm, reused, q);
      for (int j = 0; j < 5; ++j) CHECK(dR[static_cast<std::size_t>(j)] == dR_fresh[static_cast<std::size_t>(j)]);
    }
    ++k;
  }
}

TEST_CASE("holzbaur2005_moment_arms_equal_minus_dL_dq", "[holzbaur2005][derivatives]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  const double h = 1e-6;
  int checked = 0, skipped = 0;
  double worst = 0.0;
  for (const Eigen::VectorXd& q : postures(40, 7)) {
    fesarm::compute_muscle_geometry(*arm, data, q);
    const Eigen::MatrixXd R = data.moment_arm_m;
    const auto engaged = data.wraps_engaged;
    for (int j = 0; j < 5; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h; qm[j] -= h;
      const Eigen::VectorXd Lp = fesarm::muscle_lengths_m(*arm, data, qp);
      const auto ep = data.wraps_engaged;
      const Eigen::VectorXd Lm = fesarm::muscle_lengths_m(*arm, data, qm);
      const auto em = data.wraps_engaged;
      for (int i = 0; i < arm->num_muscles(); ++i) {
        if (ep[i] != engaged[i] || em[i] != engaged[i]) { ++skipped; continue; }  // wrap switch inside the step
        const double fd = -(Lp[i] - Lm[i]) / (2 * h);
        worst = std::max(worst, std::fabs(fd - R(i, j)));
        ++checked;
        INFO(arm->muscle(i).name << " dof " << j);
        CHECK(R(i, j) == Approx(fd).margin(2e-6));
      }
    }
  }
  std::printf("holzbaur2005: moment arm vs -dL/dq: %d checked, %d skipped (switch), worst %.2e m\n", checked, skipped, worst);
  CHECK(checked > 3000);
}

TEST_CASE("holzbaur2005_moment_arm_derivatives_match_fd", "[holzbaur2005][derivatives]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  const double h = 1e-6;
  for (const Eigen::VectorXd& q : postures(6, 11)) {
    const auto dR = fesarm::moment_arm_derivatives(*arm, data, q);
    fesarm::compute_muscle_geometry(*arm, data, q);
    const auto engaged = data.wraps_engaged;
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h; qm[k] -= h;
      fesarm::compute_muscle_geometry(*arm, data, qp);
      const Eigen::MatrixXd Rp = data.moment_arm_m; const auto ep = data.wraps_engaged;
      fesarm::compute_muscle_geometry(*arm, data, qm);
      const Eigen::MatrixXd Rm = data.moment_arm_m; const auto em = data.wraps_engaged;
      for (int i = 0; i < arm->num_muscles(); ++i) {
        if (ep[i] != engaged[i] || em[i] != engaged[i]) continue;
        for (int j = 0; j < 5; ++j) {
          INFO(arm->muscle(i).name << " dr_" << j << "/dq_" << k);
          CHECK(dR[k](i, j) == Approx((Rp(i, j) - Rm(i, j)) / (2 * h)).margin(1e-5));
        }
      }
    }
  }
}

TEST_CASE("holzbaur2005_gravity_is_minus_dV_dq", "[holzbaur2005][statics]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  const double h = 1e-6;
  for (const Eigen::VectorXd& q : postures(10, 3)) {
    const auto g = fesarm::gravity_torque_Nm(*arm, data, q);
    const auto dg = fesarm::gravity_torque_derivative(*arm, data, q);
    for (int j = 0; j < 5; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h; qm[j] -= h;
      const double fd = -(fesarm::potential_energy_J(*arm, data, qp) - fesarm::potential_energy_J(*arm, data, qm)) / (2 * h);
      CHECK(g[j] == Approx(fd).margin(1e-6));
      const auto gp = fesarm::gravity_torque_Nm(*arm, data, qp), gm = fesarm::gravity_torque_Nm(*arm, data, qm);
      for (int i = 0; i < 5; ++i) CHECK(dg(i, j) == Approx((gp[i] - gm[i]) / (2 * h)).margin(1e-5));
    }
  }
  // Arm hanging (q = 0): shoulder-elevation torque small, elbow flexed 90 deg: gravity extends the elbow.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
  q[3] = M_PI / 2;
  const auto g = fesarm::gravity_torque_Nm(*arm, data, q);
  CHECK(g[3] < -0.5);  // N m: forearm + hand weight x lever arm
}

TEST_CASE("holzbaur2005_jacobian_matches_fd", "[holzbaur2005][statics]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  const double h = 1e-6;
  for (const Eigen::VectorXd& q : postures(10, 5)) {
    const auto J = fesarm::endpoint_jacobian(*arm, data, q);
    const auto dJ = fesarm::endpoint_jacobian_derivative(*arm, data, q);
    const auto Jn = fesarm::palm_normal_jacobian(*arm, data, q);
    CHECK(fesarm::palm_normal(*arm, data, q).norm() == Approx(1.0));
    for (int j = 0; j < 5; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h; qm[j] -= h;
      const Eigen::Vector3d fd = (fesarm::endpoint_position_m(*arm, data, qp) - fesarm::endpoint_position_m(*arm, data, qm)) / (2 * h);
      const Eigen::Vector3d fdn = (fesarm::palm_normal(*arm, data, qp) - fesarm::palm_normal(*arm, data, qm)) / (2 * h);
      const auto Jp = fesarm::endpoint_jacobian(*arm, data, qp), Jm = fesarm::endpoint_jacobian(*arm, data, qm);
      for (int i = 0; i < 3; ++i) {
        CHECK(J(i, j) == Approx(fd[i]).margin(1e-7));
        CHECK(Jn(i, j) == Approx(fdn[i]).margin(1e-6));
        for (int c = 0; c < 5; ++c) CHECK(dJ[j](i, c) == Approx((Jp(i, c) - Jm(i, c)) / (2 * h)).margin(1e-6));
      }
    }
    CHECK(std::fabs(J(0, 4)) + std::fabs(J(1, 4)) + std::fabs(J(2, 4)) < 1e-12);  // E on the pro/sup axis
  }
}

TEST_CASE("holzbaur2005_lengths_continuous_across_wrap_engagement", "[holzbaur2005][wrap]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  // Sweep each coordinate finely; wherever a muscle's set of engaged wraps
  // changes between neighbours, bisect the switch down to 1e-9 rad and check
  // the length jump there.
  int switches = 0, legacy = 0;
  double worst_jump = 0.0;
  std::string worst;
  const double lo[5] = {-1.5, 0.05, -1.5, 0.05, -1.5}, hi[5] = {2.2, 2.3, 0.3, 2.2, 1.5};
  for (int j = 0; j < 5; ++j) {
    Eigen::VectorXd q(5);
    q << 0.3, 0.8, -0.4, 1.2, 0.2;
    const int n = 400;
    std::vector<Eigen::VectorXd> L;
    std::vector<std::vector<unsigned>> E;
    for (int s = 0; s <= n; ++s) {
      q[j] = lo[j] + (hi[j] - lo[j]) * s / n;
      L.push_back(fesarm::muscle_lengths_m(*arm, data, q));
      E.push_back(data.wraps_engaged);
    }
    for (int s = 0; s < n; ++s) {
      for (int i = 0; i < arm->num_muscles(); ++i) {
        if (E[s][i] == E[s + 1][i]) continue;
        double a = lo[j] + (hi[j] - lo[j]) * s / n, b = lo[j] + (hi[j] - lo[j]) * (s + 1) / n;
        const unsigned ea = E[s][i];
        for (int it = 0; it < 40; ++it) {
          const double m = 0.5 * (a + b);
          q[j] = m;
          fesarm::muscle_lengths_m(*arm, data, q);
          if (data.wraps_engaged[i] == ea) a = m; else b = m;
        }
        q[j] = a; const double La = fesarm::muscle_lengths_m(*arm, data, q)[i];
        q[j] = b; const double Lb = fesarm::muscle_lengths_m(*arm, data, q)[i];
        ++switches;
        // Which wraps switched: quadrant-constrained ones may engage without
        // the segment touching the surface (OpenSim's "potential wrap"), a
        // legacy jump reported here; unconstrained engagement must be continuous.
        const unsigned changed = ea ^ data.wraps_engaged[i];
        bool constrained = false;
        const auto& mu = arm->osim().muscles[arm->muscle(i).osim_index];
        for (std::size_t w = 0; w < mu.wraps.size(); ++w)
          if ((changed & (1u << w)) && arm->osim().wrap_objects[mu.wraps[w].wrap_object].wrap_sign != 0 &&
              arm->osim().wrap_objects[mu.wraps[w].wrap_object].type == fesarm::OsimWrapObject::Type::Cylinder)
            constrained = true;
        if (constrained) {
          std::printf("holzbaur2005: constrained-cylinder switch %s dof %d at %.6f: length jump %.3g m\n",
                      arm->muscle(i).name.c_str(), j, a, std::fabs(La - Lb));
          ++legacy;
          continue;
        }
        if (std::fabs(La - Lb) > worst_jump) {
          worst_jump = std::fabs(La - Lb);
          worst = arm->muscle(i).name + " dof " + std::to_string(j) + " at " + std::to_string(a) + " (L " + std::to_string(La) + " -> " + std::to_string(Lb) + ")";
        }
      }
    }
  }
  std::printf("holzbaur2005: %d wrap switches on the sweeps, largest length jump %.3g m (%s)\n", switches, worst_jump, worst.c_str());
  CHECK(switches > 0);
  CHECK(worst_jump < 5e-4);  // OpenSim stops its wrap passes at a 0.5 mm length change
}

TEST_CASE("holzbaur2005_engine_model_drives_the_arm", "[holzbaur2005][engine]") {
  const auto arm = arm16();
  fesarm::MuscleRegistry reg;
  fesarm::register_builtin_muscles(reg);
  auto model = fesarm::build_model(fesarm::make_holzbaur2005_spec(arm, reg));
  REQUIRE(model->nq() == 5);
  REQUIRE(model->num_muscles() == 16);
  fesarm::Data d = fesarm::make_data(*model);
  Eigen::VectorXd q(5);
  q << 0.3, 0.7, -0.3, 1.1, 0.4;
  d.q = q;
  d.u = Eigen::VectorXd::Zero(5);
  fesarm::compute_muscle_paths(*model, d);
  auto hd = fesarm::make_holzbaur_data(*arm);
  fesarm::compute_muscle_geometry(*arm, hd, q);
  for (int i = 0; i < 16; ++i) {
    CHECK(d.muscle_length_m[i] == Approx(hd.length_m[i]).epsilon(1e-12));
    for (int j = 0; j < 5; ++j) CHECK(d.moment_arm_m(i, j) == Approx(hd.moment_arm_m(i, j)).margin(1e-12));
  }
  // Simbody's gravity generalized force equals -dV/dq.
  S::State s = model->default_state();
  for (int i = 0; i < 5; ++i) s.updQ()[i] = q[i];
  model->system().realize(s, S::Stage::Dynamics);
  const auto g = fesarm::gravity_torque_Nm(*arm, hd, q);
  // Gravity applied through the force subsystem: compare via the rigid-body forces.
  const S::Vector_<S::SpatialVec>& Fb = model->system().getRigidBodyForces(s, S::Stage::Dynamics);
  S::Vector tau;
  model->matter().multiplyBySystemJacobianTranspose(s, Fb, tau);
  for (int j = 0; j < 5; ++j) CHECK(tau[j] == Approx(g[j]).margin(1e-9));
}

// Wrap engagement along the kinematic null space of Liao's task: endpoint at
// x_des = (0, 0.27, -0.05) m in Liao's frame (x lateral, y anterior, z up,
// origin at the incisura jugularis, taken here as the thorax origin), palm
// vertical, shoulder_elv q2 = 0..90 deg; also targets 5 cm away along each
// axis. Solves the remaining 4 coordinates by Newton (exact Jacobians), then
// reports every wrap switch and checks the lengths stay continuous there.
TEST_CASE("holzbaur2005_liao_workspace_wrap_switches", "[holzbaur2005][wrap][slow]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  auto liao_to_thorax = [](double x, double y, double z) { return Eigen::Vector3d(y, z, x); };
  const double off[7][3] = {{0, 0, 0}, {0.05, 0, 0}, {-0.05, 0, 0}, {0, 0.05, 0}, {0, -0.05, 0}, {0, 0, 0.05}, {0, 0, -0.05}};
  int solved = 0, total = 0, switches = 0;
  double worst_jump = 0.0;
  for (const auto& o : off) {
    const Eigen::Vector3d target = liao_to_thorax(0.0 + o[0], 0.27 + o[1], -0.05 + o[2]);
    Eigen::VectorXd q(5);
    q << 60 * M_PI / 180, 0.0, -30 * M_PI / 180, 90 * M_PI / 180, 0.0;
    std::vector<unsigned> last;
    Eigen::VectorXd lastL;
    double last_q2 = 0;
    for (int deg = 0; deg <= 90; ++deg) {
      q[1] = deg * M_PI / 180;
      ++total;
      bool ok = false;
      for (int it = 0; it < 50; ++it) {
        const Eigen::Vector3d e = fesarm::endpoint_position_m(*arm, data, q) - target;
        const double nv = fesarm::palm_normal(*arm, data, q)[1];
        Eigen::Vector4d r(e[0], e[1], e[2], nv);
        if (r.norm() < 1e-10) { ok = true; break; }
        const auto J = fesarm::endpoint_jacobian(*arm, data, q);
        const auto Jn = fesarm::palm_normal_jacobian(*arm, data, q);
        Eigen::Matrix4d A;
        const int free_idx[4] = {0, 2, 3, 4};
        for (int c = 0; c < 4; ++c) {
          for (int i = 0; i < 3; ++i) A(i, c) = J(i, free_idx[c]);
          A(3, c) = Jn(1, free_idx[c]);
        }
        const Eigen::Vector4d dx = A.fullPivLu().solve(-r);
        const double scale = std::min(1.0, 0.3 / dx.cwiseAbs().maxCoeff());
        for (int c = 0; c < 4; ++c) q[free_idx[c]] += scale * dx[c];
      }
      for (int c = 0; c < 5; ++c)
        if (q[c] < arm->range_min()[c] - 1e-9 || q[c] > arm->range_max()[c] + 1e-9) ok = false;
      if (deg % 15 == 0 && o[0] == 0 && o[1] == 0 && o[2] == 0)
        std::printf("holzbaur2005 liao null space: q2 %2d deg: q = (%.1f %.1f %.1f %.1f %.1f) deg%s\n", deg, q[0] * 180 / M_PI,
                    q[1] * 180 / M_PI, q[2] * 180 / M_PI, q[3] * 180 / M_PI, q[4] * 180 / M_PI, ok ? "" : " (unsolved or out of range)");
      if (!ok) {  // no solution inside the coordinate ranges: restart the continuation
        last.clear();
        q << 60 * M_PI / 180, q[1], -30 * M_PI / 180, 90 * M_PI / 180, 0.0;
        continue;
      }
      ++solved;
      const Eigen::VectorXd L = fesarm::muscle_lengths_m(*arm, data, q);
      const auto engaged = data.wraps_engaged;
      if (!last.empty()) {
        for (int i = 0; i < arm->num_muscles(); ++i) {
          if (engaged[i] == last[i]) continue;
          ++switches;
          const double jump = std::fabs(L[i] - lastL[i]);
          const auto& mu = arm->osim().muscles[arm->muscle(i).osim_index];
          bool constrained = false;
          for (std::size_t w = 0; w < mu.wraps.size(); ++w)
            if (((engaged[i] ^ last[i]) & (1u << w)) && arm->osim().wrap_objects[mu.wraps[w].wrap_object].wrap_sign != 0)
              constrained = true;
          if (!constrained) worst_jump = std::max(worst_jump, jump);
          std::string on, off_s;
          for (std::size_t w = 0; w < mu.wraps.size(); ++w) {
            const std::string n = arm->osim().wrap_objects[mu.wraps[w].wrap_object].name;
            if ((engaged[i] & (1u << w)) && !(last[i] & (1u << w))) on += " +" + n;
            if (!(engaged[i] & (1u << w)) && (last[i] & (1u << w))) off_s += " -" + n;
          }
          std::printf("holzbaur2005 liao switch: target offset (%+.2f %+.2f %+.2f) q2 %2.0f->%2.0f deg %-8s%s%s%s (dL over 1 deg %.2f mm)\n",
                      o[0], o[1], o[2], last_q2, double(deg), arm->muscle(i).name.c_str(), on.c_str(), off_s.c_str(),
                      constrained ? " [quadrant]" : "", 1e3 * jump);
        }
      }
      last = engaged;
      lastL = L;
      last_q2 = deg;
    }
  }
  std::printf("holzbaur2005 liao workspace: %d of %d null-space postures solved inside the coordinate ranges, %d wrap switches along them\n",
              solved, total, switches);
  // The task's postures (Liao's q2 = 16-24 deg, elbow flexed, hand in front of
  // the chest) lie in the grid below; every grid edge where a wrap toggles is
  // bisected and the length jump at the switch measured.
  const int n = 5;
  const double glo[5] = {30 * M_PI / 180, 5 * M_PI / 180, -60 * M_PI / 180, 30 * M_PI / 180, -60 * M_PI / 180};
  const double ghi[5] = {130 * M_PI / 180, 90 * M_PI / 180, 20 * M_PI / 180, 130 * M_PI / 180, 60 * M_PI / 180};
  std::map<std::string, int> toggles;
  std::map<std::string, double> jump_at;
  int edges = 0;
  for (int idx = 0; idx < n * n * n * n * n; ++idx) {
    int r = idx;
    Eigen::VectorXd q0(5);
    int coord[5];
    for (int c = 0; c < 5; ++c) { coord[c] = r % n; r /= n; q0[c] = glo[c] + (ghi[c] - glo[c]) * coord[c] / (n - 1); }
    fesarm::muscle_lengths_m(*arm, data, q0);
    const auto e0 = data.wraps_engaged;
    for (int c = 0; c < 5; ++c) {
      if (coord[c] == n - 1) continue;
      Eigen::VectorXd q1 = q0;
      q1[c] += (ghi[c] - glo[c]) / (n - 1);
      fesarm::muscle_lengths_m(*arm, data, q1);
      const auto e1 = data.wraps_engaged;
      ++edges;
      for (int i = 0; i < arm->num_muscles(); ++i) {
        if (e0[i] == e1[i]) continue;
        const auto& mu = arm->osim().muscles[arm->muscle(i).osim_index];
        const unsigned changed = e0[i] ^ e1[i];
        bool constrained = false;
        std::string key = arm->muscle(i).name + " over";
        for (std::size_t w = 0; w < mu.wraps.size(); ++w)
          if (changed & (1u << w)) {
            const auto& wo = arm->osim().wrap_objects[mu.wraps[w].wrap_object];
            key += " " + wo.name + (wo.wrap_sign != 0 ? " [" + wo.quadrant + "]" : "");
            if (wo.wrap_sign != 0) constrained = true;
          }
        ++toggles[key];
        // bisect for the switch along this edge
        double ta = 0, tb = 1;
        for (int it = 0; it < 40; ++it) {
          const double tm = 0.5 * (ta + tb);
          fesarm::muscle_lengths_m(*arm, data, q0 + tm * (q1 - q0));
          if (data.wraps_engaged[i] == e0[i]) ta = tm; else tb = tm;
        }
        const double La = fesarm::muscle_lengths_m(*arm, data, q0 + ta * (q1 - q0))[i];
        const double Lb = fesarm::muscle_lengths_m(*arm, data, q0 + tb * (q1 - q0))[i];
        jump_at[key] = std::max(jump_at[key], std::fabs(La - Lb));
        if (!constrained) worst_jump = std::max(worst_jump, std::fabs(La - Lb));
      }
    }
  }
  std::printf("holzbaur2005 liao grid: %d postures (5^5 over elv 30..130, q2 5..90, rot -60..20, elbow 30..130, pro_sup -60..60 deg), %d edges\n",
              n * n * n * n * n, edges);
  for (const auto& [key, count] : toggles)
    std::printf("holzbaur2005 liao grid switch: %-55s on %4d edges, largest length jump at the switch %.3f mm\n", key.c_str(),
                count, 1e3 * jump_at[key]);
  CHECK(!toggles.empty());
  // Unconstrained wraps engage continuously (OpenSim's 0.5 mm pass tolerance).
  CHECK(worst_jump < 5e-4);
}

// The Simbody system (custom mobilizers with AD-derived H and HDot) conserves
// energy in a passive swing and puts the bodies where the file's kinematics do.
TEST_CASE("holzbaur2005_simbody_mobilizers_consistent", "[holzbaur2005][engine]") {
  const auto arm = arm16();
  fesarm::MuscleRegistry reg;
  fesarm::register_builtin_muscles(reg);
  auto model = fesarm::build_model(fesarm::make_holzbaur2005_spec(arm, reg));
  S::State s = model->default_state();
  const double q0[5] = {0.4, 0.9, -0.5, 1.0, 0.3}, u0[5] = {0.5, -0.3, 0.8, -1.0, 1.5};
  for (int i = 0; i < 5; ++i) { s.updQ()[i] = q0[i]; s.updU()[i] = u0[i]; }
  model->system().realize(s, S::Stage::Velocity);
  // Body poses: Simbody vs the arm's kinematics.
  Eigen::VectorXd q(5);
  for (int i = 0; i < 5; ++i) q[i] = q0[i];
  const auto& mobod = model->matter();
  const char* names[3] = {"humerus", "ulna", "capitate"};
  for (int b = 0; b < 3; ++b) {
    const auto pose = fesarm::body_pose(*arm, q, names[b]);
    const S::Transform X = mobod.getMobilizedBody(S::MobilizedBodyIndex(b + 1)).getBodyTransform(s);
    for (int i = 0; i < 3; ++i) {
      CHECK(X.p()[i] == Approx(pose.p_TB[i]).margin(1e-12));
      for (int j = 0; j < 3; ++j) CHECK(X.R().asMat33()(i, j) == Approx(pose.R_TB(i, j)).margin(1e-12));
    }
  }
  // Passive swing under gravity: total energy conserved.
  const double E0 = model->system().calcEnergy(s);
  S::RungeKuttaMersonIntegrator integ(model->system());
  integ.setAccuracy(1e-9);
  S::TimeStepper ts(model->system(), integ);
  ts.initialize(s);
  ts.stepTo(0.3);
  const S::State& s1 = integ.getState();
  const double E1 = model->system().calcEnergy(s1);
  INFO("E0 " << E0 << " E1 " << E1);
  CHECK(std::fabs(E1 - E0) < 1e-6 * std::max(1.0, std::fabs(E0)));
  CHECK(std::fabs(s1.getQ()[3] - q0[3]) > 1e-3);  // it moved
}

// f0m(q): fibre length from the muscle-tendon equilibrium at full activation
// (file's Schutte curves); f0m = F0 f_A cos(alpha) <= F0.
TEST_CASE("holzbaur2005_max_isometric_force_rule", "[holzbaur2005][statics]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  const auto& cv = arm->osim().curves;
  REQUIRE(cv.present);
  for (const Eigen::VectorXd& q : postures(8, 21)) {
    Eigen::VectorXd lnorm;
    const Eigen::VectorXd f = fesarm::max_isometric_force_N(*arm, data, q, &lnorm);
    const Eigen::VectorXd L = fesarm::muscle_lengths_m(*arm, data, q);
    for (int i = 0; i < arm->num_muscles(); ++i) {
      const auto& mu = arm->muscle(i);
      INFO(mu.name);
      CHECK(f[i] >= 0.0);
      CHECK(f[i] <= mu.max_isometric_force_N * 1.001);  // the natural spline of f_A overshoots 1 by < 0.1 %
      // Equilibrium: tendon force = (active + passive) fibre force along the tendon.
      const double lm = lnorm[i] * mu.optimal_fibre_length_m;
      const double h = mu.optimal_fibre_length_m * std::sin(mu.pennation_angle_rad);
      const double cosa = std::sqrt(lm * lm - h * h) / lm;
      const double lt = L[i] - lm * cosa;
      const double ft = cv.tendon_force_length((lt - mu.tendon_slack_length_m) / mu.tendon_slack_length_m);
      const double fm = (cv.active_force_length(lnorm[i]) + cv.passive_force_length(lnorm[i])) * cosa;
      if (ft > 1e-9) CHECK(ft == Approx(fm).margin(1e-6));
      CHECK(f[i] == Approx(mu.max_isometric_force_N * std::max(0.0, cv.active_force_length(lnorm[i])) * cosa).margin(1e-9));
    }
  }
  // A muscle at its optimal fibre length with a taut tendon is near F0 cos(alpha0).
  const Eigen::VectorXd f0 = fesarm::max_isometric_force_N(*arm, data, Eigen::VectorXd::Zero(5));
  CHECK(f0.maxCoeff() > 0.0);
}

TEST_CASE("holzbaur2005_dRT_dq_times_force", "[holzbaur2005][derivatives]") {
  const auto arm = arm16();
  auto data = fesarm::make_holzbaur_data(*arm);
  Eigen::VectorXd q(5);
  q << 0.5, 0.6, -0.4, 1.3, 0.2;
  Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(arm->num_muscles(), 10.0, 160.0);
  const Eigen::MatrixXd K = fesarm::moment_arm_derivative_times_force(*arm, data, q, f);
  const double h = 1e-6;
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h; qm[k] -= h;
    fesarm::compute_muscle_geometry(*arm, data, qp);
    const Eigen::VectorXd tp = data.moment_arm_m.transpose() * f;
    fesarm::compute_muscle_geometry(*arm, data, qm);
    const Eigen::VectorXd tm = data.moment_arm_m.transpose() * f;
    for (int j = 0; j < 5; ++j) CHECK(K(j, k) == Approx((tp[j] - tm[j]) / (2 * h)).margin(1e-4));
  }
}
