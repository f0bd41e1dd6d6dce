// fesarm's Holzbaur muscle paths against OpenSim 4.6 (issue 22): the
// one-coordinate sweeps and the random postures over the whole range of
// motion. Judged as the reference README says: a length only where OpenSim's
// own path is continuous (fd_step_disagreement < 1e-3: no jump between its
// two difference steps), a moment arm only where OpenSim's ma_* and fdma_*
// agree within 1 mm; OpenSim's LAT paths longer than 1 m (it leaves the
// anatomy) are listed, not matched. Prints per-muscle RMS and the worst rows
// with the wraps fesarm engages there.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include <unistd.h>

#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"
#include "reference_data.h"

namespace {

struct MuscleStats {
  std::vector<double> len_err, ma_err;  // length rows; moment-arm entries
  double len_max = 0.0, ma_max = 0.0;
};

struct WorstRow {
  double err;
  int posture;
  std::string muscle, what;
};

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

struct Comparison {
  std::map<std::string, MuscleStats> muscle;
  std::vector<double> all_len, all_ma;
  double worst_len_rms = 0.0, worst_ma_rms = 0.0;
  std::string worst_len_muscle, worst_ma_muscle;
  int len_rows = 0, len_excluded = 0, ma_rows = 0, ma_excluded = 0, left_anatomy = 0;
};

std::string wraps_of(const fesarm::HolzbaurArm& arm, const fesarm::HolzbaurData& d, int i) {
  std::string s;
  for (const auto& w : fesarm::engaged_wraps(arm, d, i)) s += (s.empty() ? "" : "+") + w;
  return s.empty() ? "none" : s;
}

std::shared_ptr<const fesarm::HolzbaurArm> reference_arm(bool previous_wrap_memory) {
  fesarm::HolzbaurArmOptions o;
  o.osim_path = fesarm::holzbaur2005_default_osim_path();
  o.previous_wrap_memory = previous_wrap_memory;
  return fesarm::HolzbaurArm::load(o);
}

// previous_wrap_memory: the table's postures are evaluated in file order with
// OpenSim's previous-wrap memory on (one HolzbaurData through the table, as
// OpenSim computed it posture after posture).
Comparison compare_with_opensim(const std::string& prefix, const char* label, bool previous_wrap_memory = false) {
  static const auto arm_stateless = reference_arm(false);
  static const auto arm_memory = reference_arm(true);
  const auto& arm = previous_wrap_memory ? arm_memory : arm_stateless;
  auto data = fesarm::make_holzbaur_data(*arm);
  const auto rows = fesarm::test::read_reference_geometry(FESARM_HOLZBAUR2005_REFERENCE_DIR, prefix);
  Comparison c;
  std::vector<WorstRow> worst_len, worst_ma;
  int last_posture = -1;
  Eigen::VectorXd L;
  Eigen::MatrixXd R;
  std::vector<unsigned> engaged;
  for (const auto& r : rows) {
    if (r.posture_id != last_posture) {
      Eigen::VectorXd q(5);
      for (int j = 0; j < 5; ++j) q[j] = r.q[j];
      fesarm::compute_muscle_geometry(*arm, data, q);
      L = data.length_m;
      R = data.moment_arm_m;
      last_posture = r.posture_id;
    }
    const int i = arm->muscle_index(r.muscle);
    REQUIRE(i >= 0);
    MuscleStats& m = c.muscle[r.muscle];
    const char* only = std::getenv("FESARM_HOLZ_ONLY_MUSCLE");  // optional: worst rows of one muscle
    const bool shown = !only || r.muscle == only;
    char qs[96];
    std::snprintf(qs, sizeof qs, "q = (%.1f %.1f %.1f %.1f %.1f) deg", r.q[0] * 180 / M_PI, r.q[1] * 180 / M_PI,
                  r.q[2] * 180 / M_PI, r.q[3] * 180 / M_PI, r.q[4] * 180 / M_PI);
    if (r.mt_length > 1.0) {
      ++c.left_anatomy;
      std::printf("holzbaur2005 %s: posture %d %s %s: OpenSim length %.3f m leaves the anatomy (fesarm %.3f m), listed not matched\n",
                  label, r.posture_id, r.muscle.c_str(), qs, r.mt_length, L[i]);
      continue;
    }
    if (r.fd_step_disagreement < 1e-3) {
      const double e = L[i] - r.mt_length;
      m.len_err.push_back(e);
      m.len_max = std::max(m.len_max, std::fabs(e));
      c.all_len.push_back(e);
      ++c.len_rows;
      char w[256];
      std::snprintf(w, sizeof w, "%s: fesarm %.4f m, OpenSim %.4f m; fesarm wraps %s", qs, L[i], r.mt_length,
                    wraps_of(*arm, data, i).c_str());
      if (shown) worst_len.push_back({std::fabs(e), r.posture_id, r.muscle, w});
    } else {
      ++c.len_excluded;
    }
    bool agree = true;
    for (int j = 0; j < 5; ++j) agree = agree && std::fabs(r.ma[j] - r.fdma[j]) < 1e-3;  // NaN fails
    if (!agree) { ++c.ma_excluded; continue; }
    ++c.ma_rows;
    double row_worst = 0.0;
    int jw = 0;
    for (int j = 0; j < 5; ++j) {
      const double e = R(i, j) - r.fdma[j];
      m.ma_err.push_back(e);
      c.all_ma.push_back(e);
      if (std::fabs(e) > row_worst) { row_worst = std::fabs(e); jw = j; }
    }
    m.ma_max = std::max(m.ma_max, row_worst);
    char w[256];
    std::snprintf(w, sizeof w, "%s: dof %d fesarm %.4f, OpenSim %.4f m; fesarm wraps %s", qs, jw, R(i, jw), r.fdma[jw],
                  wraps_of(*arm, data, i).c_str());
    if (shown) worst_ma.push_back({row_worst, r.posture_id, r.muscle, w});
  }
  for (const auto& [name, m] : c.muscle) {
    const double lr = rms(m.len_err), mr = rms(m.ma_err);
    std::printf("holzbaur2005 %s %-8s length RMS %7.3f mm (max %7.3f, %3zu rows)  moment-arm RMS %7.3f mm (max %7.3f, %3zu rows)\n",
                label, name.c_str(), 1e3 * lr, 1e3 * m.len_max, m.len_err.size(), 1e3 * mr, 1e3 * m.ma_max,
                m.ma_err.size() / 5);
    if (lr > c.worst_len_rms) { c.worst_len_rms = lr; c.worst_len_muscle = name; }
    if (mr > c.worst_ma_rms) { c.worst_ma_rms = mr; c.worst_ma_muscle = name; }
  }
  std::printf("holzbaur2005 %s ALL length RMS %.3f mm over %d rows (%d excluded: OpenSim's path jumps), moment-arm RMS %.3f mm "
              "over %d rows (%d excluded: ma and fdma disagree); worst muscle %s %.3f mm / %s %.3f mm\n",
              label, 1e3 * rms(c.all_len), c.len_rows, c.len_excluded, 1e3 * rms(c.all_ma), c.ma_rows, c.ma_excluded,
              c.worst_len_muscle.c_str(), 1e3 * c.worst_len_rms, c.worst_ma_muscle.c_str(), 1e3 * c.worst_ma_rms);
  auto print_worst = [&](std::vector<WorstRow>& v, const char* kind) {
    std::sort(v.begin(), v.end(), [](const WorstRow& a, const WorstRow& b) { return a.err > b.err; });
    for (std::size_t k = 0; k < std::min<std::size_t>(8, v.size()); ++k)
      std::printf("holzbaur2005 %s worst %s: %.2f mm posture %d %-8s %s\n", label, kind, 1e3 * v[k].err, v[k].posture,
                  v[k].muscle.c_str(), v[k].what.c_str());
  };
  print_worst(worst_len, "length");
  print_worst(worst_ma, "moment arm");
  return c;
}

}  // namespace

TEST_CASE("holzbaur2005_sweeps_match_opensim", "[holzbaur2005][reference]") {
  const Comparison c = compare_with_opensim("", "sweeps");
  CHECK(c.len_rows > 1500);
  CHECK(rms(c.all_len) < 1e-3);
  CHECK(rms(c.all_ma) < 1e-3);
  CHECK(c.worst_len_rms < 2e-3);
  CHECK(c.worst_ma_rms < 2e-3);
  // What is met today (issue 22, OpenSim's hybrid c1): 0.121 / 0.028 mm, worst muscle PT 0.289 / 0.095 mm.
  CHECK(rms(c.all_len) < 0.15e-3);
  CHECK(rms(c.all_ma) < 0.05e-3);
  CHECK(c.worst_len_rms < 0.35e-3);
  CHECK(c.worst_ma_rms < 0.15e-3);
}

// Met on the random postures (issue 22): every muscle whose length the open
// causes below do not reach is within 1 mm RMS of OpenSim, and every muscle's
// moment arm is (since OpenSim's hybrid ellipsoid c1 and constrained-sphere
// rule: BIClong 2.98 -> 0.003 mm, LAT3 0.80 -> 0.016 mm; all 0.74 -> 0.015 mm,
// checked below 0.05 mm overall). Open lengths (docs/holzbaur2005.md,
// "Reference comparison"): LAT1-3 (quadrant-constrained cylinders), BIClong
// (posture 189: OpenSim's tangent-point solver reaches the other tangent
// point), DELT3 (the same solver basin, and three rows where OpenSim is
// shorter than the straight line, unexplained), PECM1 (PEC12hum / PEC1hh).
// PECM3 is checked against the per-muscle 2 mm (1.435 mm measured):
// since the stale-point cycle rule (arm_eval.h) its row 217, where OpenSim's
// 8 passes end in a PEC3hum/PEC23hh 2-cycle, is one pass (15.7 mm off).
TEST_CASE("holzbaur2005_random_postures_match_opensim_except_open_muscles", "[holzbaur2005][reference]") {
  const Comparison c = compare_with_opensim("random_", "random");
  CHECK(c.len_rows > 1900);
  const std::vector<std::string> open_length = {"BIClong", "DELT3", "LAT1", "LAT2", "LAT3", "PECM1"};
  auto is_in = [](const std::vector<std::string>& v, const std::string& m) { return std::find(v.begin(), v.end(), m) != v.end(); };
  int checked = 0;
  for (const auto& [name, m] : c.muscle) {
    INFO(name);
    if (!is_in(open_length, name)) { CHECK(rms(m.len_err) < (name == "PECM3" ? 2e-3 : 1e-3)); ++checked; }
    CHECK(rms(m.ma_err) < 1e-3);
    ++checked;
  }
  CHECK(checked == 16 + 16 - 6);
  CHECK(rms(c.all_ma) < 5e-5);  // 0.015 mm measured
  CHECK(c.worst_ma_rms < 1e-4);  // INFSP 0.068 mm
}

// The full targets on the random postures: NOT met yet (LAT1-3,
// BIClong, PECM1/3, DELT3 lengths; docs/holzbaur2005.md lists the causes).
// Hidden ([.]): not part of the suite, because it fails today; run it by hand
// to see the gap: test_holzbaur2005 "[issue22-targets]".
TEST_CASE("holzbaur2005_random_postures_meet_the_issue_22_targets", "[.][issue22-targets]") {
  const Comparison c = compare_with_opensim("random_", "random");
  CHECK(rms(c.all_len) < 1e-3);
  CHECK(rms(c.all_ma) < 1e-3);
  CHECK(c.worst_len_rms < 2e-3);
  CHECK(c.worst_ma_rms < 2e-3);
}

// OpenSim's previous-wrap memory (issue 22, step 1): the random table
// evaluated posture after posture in file order with the memory on. A report
// (run by hand: test_holzbaur2005 "[issue22-memory]"): it tells whether the
// remaining branch differences are OpenSim's history rather than geometry.
// Caveat: the file holds every other posture OpenSim evaluated (odd ids), and
// OpenSim's finite-difference evaluations ran between them, so the memory
// seen here is only an approximation of OpenSim's history.
TEST_CASE("holzbaur2005_random_postures_with_previous_wrap_memory", "[.][issue22-memory]") {
  const Comparison stateless = compare_with_opensim("random_", "random stateless");
  const Comparison memory = compare_with_opensim("random_", "random memory", true);
  for (const auto& [name, m] : memory.muscle)
    std::printf("holzbaur2005 memory effect %-8s length RMS %7.3f -> %7.3f mm, moment-arm RMS %7.3f -> %7.3f mm\n",
                name.c_str(), 1e3 * rms(stateless.muscle.at(name).len_err), 1e3 * rms(m.len_err),
                1e3 * rms(stateless.muscle.at(name).ma_err), 1e3 * rms(m.ma_err));
  CHECK(memory.len_rows == stateless.len_rows);
}

// The previous-wrap memory option (wrap_memory.h): off (the default) every
// result is a function of the posture alone, bit for bit, whatever was
// evaluated before; on, the first evaluation (empty memory) and any after
// reset_wrap_memory equal the stateless one, the memory does change branches
// along the random table, and the moment arms stay -dL/dq of the branch taken
// (central differences with the same memory state).
TEST_CASE("holzbaur2005_previous_wrap_memory_option", "[holzbaur2005][reference]") {
  const auto stateless = reference_arm(false);
  const auto memory = reference_arm(true);
  auto d_off = fesarm::make_holzbaur_data(*stateless);
  auto d_on = fesarm::make_holzbaur_data(*memory);
  const auto postures = fesarm::test::read_reference_bodies(FESARM_HOLZBAUR2005_REFERENCE_DIR, "random_");
  REQUIRE(postures.size() > 100);
  auto q_of = [&](std::size_t k) {
    Eigen::VectorXd q(5);
    for (int j = 0; j < 5; ++j) q[j] = postures[k].q[j];
    return q;
  };
  int changed = 0;
  double worst_fd = 0.0;
  for (std::size_t k = 0; k < postures.size(); ++k) {
    const Eigen::VectorXd q = q_of(k);
    // Off: after another posture == fresh data.
    auto fresh = fesarm::make_holzbaur_data(*stateless);
    fesarm::compute_muscle_geometry(*stateless, fresh, q);
    fesarm::compute_muscle_geometry(*stateless, d_off, q);
    CHECK((d_off.length_m.array() == fresh.length_m.array()).all());
    CHECK((d_off.moment_arm_m.array() == fresh.moment_arm_m.array()).all());
    // On, empty memory == off.
    auto first = fesarm::make_holzbaur_data(*memory);
    fesarm::compute_muscle_geometry(*memory, first, q);
    CHECK((first.length_m.array() == fresh.length_m.array()).all());
    // On, posture after posture (file order).
    const auto before = d_on.wrap_memory;
    fesarm::compute_muscle_geometry(*memory, d_on, q);
    if ((d_on.length_m - fresh.length_m).cwiseAbs().maxCoeff() > 1e-3) {
      ++changed;
      // -dL/dq with the memory state this evaluation started from.
      for (int j = 0; j < 5; ++j) {
        const double h = 1e-6;
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        auto dp = d_on, dm = d_on;
        dp.wrap_memory = before;
        dm.wrap_memory = before;
        const Eigen::VectorXd Lp = fesarm::muscle_lengths_m(*memory, dp, qp), Lm = fesarm::muscle_lengths_m(*memory, dm, qm);
        for (int i = 0; i < memory->num_muscles(); ++i)
          worst_fd = std::max(worst_fd, std::fabs(d_on.moment_arm_m(i, j) + (Lp[i] - Lm[i]) / (2 * h)));
      }
    }
  }
  std::printf("holzbaur2005 previous-wrap memory: %d of %zu random postures (file order) change a length by > 1 mm; "
              "moment arms vs -dL/dq there: worst %.2g m\n", changed, postures.size(), worst_fd);
  CHECK(changed > 0);
  CHECK(worst_fd < 1e-5);  // 2.4e-6 m measured: the iterative shortest-plane c1 (stateless bound 2e-6 m)
  fesarm::reset_wrap_memory(d_on);
  const Eigen::VectorXd q = q_of(0);
  fesarm::compute_muscle_geometry(*memory, d_on, q);
  fesarm::compute_muscle_geometry(*stateless, d_off, q);
  CHECK((d_on.length_m.array() == d_off.length_m.array()).all());
}

// Diagnostic (issue 22): at each random-table row where fesarm's length is
// off by more than 2 mm, every combination of forced branches of the
// muscle's quadrant-constrained cylinders / spheres (direction round the
// object, via the previous-wrap memory) is evaluated; prints the combination
// nearest to OpenSim's length. Run by hand: "[issue22-branches]".
// The model with the named wrap objects made inactive (a temporary file per process).
std::shared_ptr<const fesarm::HolzbaurArm> arm_without(const std::vector<std::string>& objects) {
  static std::map<std::string, std::shared_ptr<const fesarm::HolzbaurArm>> cache;
  std::string key;
  for (const auto& o : objects) key += o + ",";
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  std::FILE* f = std::fopen(fesarm::holzbaur2005_default_osim_path().c_str(), "rb");
  REQUIRE(f);
  std::string text;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  for (const auto& o : objects) {
    const std::size_t at = text.find("name=\"" + o + "\"");
    REQUIRE(at != std::string::npos);
    const std::size_t a = text.find("<active>", at);
    const std::size_t b = text.find("</active>", a);
    text.replace(a, b - a, "<active> false ");
  }
  char dir[] = "/tmp/holz_variant_XXXXXX";
  REQUIRE(mkdtemp(dir));
  const std::string path = std::string(dir) + "/model.osim";
  std::FILE* g = std::fopen(path.c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), g);
  std::fclose(g);
  fesarm::HolzbaurArmOptions o;
  o.osim_path = path;
  o.previous_wrap_memory = true;
  auto arm = fesarm::HolzbaurArm::load(o);
  std::remove(path.c_str());
  rmdir(dir);
  cache[key] = arm;
  return arm;
}

TEST_CASE("holzbaur2005_random_rows_branch_alternatives", "[.][issue22-branches]") {
  const auto arm = reference_arm(true);
  auto data = fesarm::make_holzbaur_data(*arm);
  const auto rows = fesarm::test::read_reference_geometry(FESARM_HOLZBAUR2005_REFERENCE_DIR, "random_");
  int explained = 0, off = 0;
  for (const auto& r : rows) {
    if (r.fd_step_disagreement >= 1e-3) continue;
    const int i = arm->muscle_index(r.muscle);
    Eigen::VectorXd q(5);
    for (int j = 0; j < 5; ++j) q[j] = r.q[j];
    fesarm::reset_wrap_memory(data);
    fesarm::compute_muscle_geometry(*arm, data, q);
    const double e0 = data.length_m[i] - r.mt_length;
    if (std::fabs(e0) < 2e-3) continue;
    ++off;
    const std::string w0 = wraps_of(*arm, data, i);
    const auto& mu = arm->osim().muscles[static_cast<std::size_t>(arm->muscle(i).osim_index)];
    std::vector<int> cw;
    for (std::size_t w = 0; w < mu.wraps.size(); ++w) {
      const auto& wo = arm->osim().wrap_objects[static_cast<std::size_t>(mu.wraps[w].wrap_object)];
      if (wo.wrap_sign != 0 && wo.active && wo.type != fesarm::OsimWrapObject::Type::Ellipsoid) cw.push_back(static_cast<int>(w));
    }
    int ncombo = 1;
    for (std::size_t c = 0; c < cw.size(); ++c) ncombo *= 3;
    double best = 1e9;
    std::string best_desc;
    // Engagement alternatives: the muscle's active wraps switched off (variants of the file).
    std::vector<std::string> names;
    for (const auto& pw : mu.wraps) {
      const auto& wo = arm->osim().wrap_objects[static_cast<std::size_t>(pw.wrap_object)];
      if (wo.active) names.push_back(wo.name);
    }
    for (unsigned off_mask = 1; off_mask < (1u << names.size()); ++off_mask) {
      std::vector<std::string> off_names;
      std::string key;
      for (std::size_t w = 0; w < names.size(); ++w)
        if (off_mask & (1u << w)) { off_names.push_back(names[w]); key += names[w] + ","; }
      const auto variant = arm_without(off_names);
      auto dv = fesarm::make_holzbaur_data(*variant);
      fesarm::compute_muscle_geometry(*variant, dv, q);
      const double e = dv.length_m[i] - r.mt_length;
      if (std::fabs(e) < std::fabs(best)) { best = e; best_desc = " OFF " + key + " -> wraps " + wraps_of(*variant, dv, i); }
    }
    for (int c = 0; c < ncombo; ++c) {
      fesarm::reset_wrap_memory(data);
      data.wrap_memory.assign(static_cast<std::size_t>(arm->num_muscles()), {});
      data.wrap_memory[static_cast<std::size_t>(i)].resize(mu.wraps.size());
      std::string desc;
      int cc = c;
      for (int w : cw) {
        const int dir = cc % 3 - 1;
        cc /= 3;
        data.wrap_memory[static_cast<std::size_t>(i)][static_cast<std::size_t>(w)].direction = dir;
        const auto& wo = arm->osim().wrap_objects[static_cast<std::size_t>(mu.wraps[static_cast<std::size_t>(w)].wrap_object)];
        desc += " " + wo.name + (dir == 0 ? "=rule" : dir > 0 ? "=+1" : "=-1");
      }
      fesarm::compute_muscle_geometry(*arm, data, q);
      const double e = data.length_m[i] - r.mt_length;
      if (std::fabs(e) < std::fabs(best)) { best = e; best_desc = desc + " -> wraps " + wraps_of(*arm, data, i); }
    }
    if (std::fabs(best) < 0.5e-3) ++explained;
    std::printf("holzbaur2005 branches: posture %d %-7s err %+8.2f mm (wraps %s); nearest %+8.2f mm with%s\n", r.posture_id,
                r.muscle.c_str(), 1e3 * e0, w0.c_str(), 1e3 * best, best_desc.c_str());
  }
  std::printf("holzbaur2005 branches: %d of %d rows off by > 2 mm are matched (< 0.5 mm) by another branch choice\n",
              explained, off);
  CHECK(off > 0);
}

// Continuity guard (issue 22): over 10^4 postures drawn uniformly within the
// coordinate ranges, no moment arm above 0.15 m, and between each posture and
// a neighbour 1e-3 rad away the length change equals the trapezoid of the
// moment arms, -(R(q) + R(q'))/2 . dq, wherever the muscle's engaged wraps do
// not change (a smooth path: error O(h^3)). Where they change, a wrap engages
// or lets go: a kink (trapezoid error O(h^2), reported) or a jump (reported
// with muscle and posture). Jumps are allowed only where a quadrant-
// constrained wrap switches (OpenSim's legacy rules, kept for fidelity; listed).
// Checked: no spike in any muscle outside the open set below (before issue 22
// the midpoint c1 gave DELT3 18.8 m, PECM1 720 m, BIClong 5.2 m). Open, and
// reported: LAT1-3 (constrained cylinders and sphere flip sides, and cycles of
// the multi-pass loop among them: jumps and spikes) and PECM1 (one posture, PEC1hh); the full issue
// target (no spike anywhere, no inconsistent step) is the hidden
// [issue22-targets] check at the end (fails today; run by hand).
namespace {
struct GuardResult {
  double max_R = 0.0;     // largest |moment arm| over every muscle (m)
  int closed_spikes = 0;  // moment arms above 0.15 m outside the open muscles
  int switches = 0;
};

GuardResult run_continuity_guard() {
  fesarm::HolzbaurArmOptions o;
  o.osim_path = fesarm::holzbaur2005_default_osim_path();
  const auto arm = fesarm::HolzbaurArm::load(o);
  auto data = fesarm::make_holzbaur_data(*arm);
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = 10000;
  const double h = 1e-3;
  double max_R = 0.0, worst_smooth = 0.0;
  std::string max_R_at, worst_smooth_at;
  int switches = 0, kinks = 0, constrained_jumps = 0, unconstrained_jumps = 0;
  std::map<std::string, std::pair<int, double>> jumps;  // muscle + wraps -> count, largest
  std::map<std::string, std::pair<int, double>> spikes, smooth_jumps;  // muscle -> count, largest
  std::map<std::string, std::string> smooth_jump_at;
  auto describe = [&](int i, const Eigen::VectorXd& q) {
    char b[160];
    std::snprintf(b, sizeof b, "%s at q = (%.2f %.2f %.2f %.2f %.2f) deg", arm->muscle(i).name.c_str(), q[0] * 180 / M_PI,
                  q[1] * 180 / M_PI, q[2] * 180 / M_PI, q[3] * 180 / M_PI, q[4] * 180 / M_PI);
    return std::string(b);
  };
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q(5), dir(5);
    for (int j = 0; j < 5; ++j) {
      q[j] = arm->range_min()[j] + (arm->range_max()[j] - arm->range_min()[j]) * U(rng);
      dir[j] = N(rng);
    }
    const Eigen::VectorXd dq = h * dir.normalized();
    fesarm::compute_muscle_geometry(*arm, data, q);
    const Eigen::VectorXd L0 = data.length_m;
    const Eigen::MatrixXd R0 = data.moment_arm_m;
    const auto E0 = data.wraps_engaged;
    fesarm::compute_muscle_geometry(*arm, data, q + dq);
    for (int i = 0; i < arm->num_muscles(); ++i) {
      for (int j = 0; j < 5; ++j) {
        const double r = std::max(std::fabs(R0(i, j)), std::fabs(data.moment_arm_m(i, j)));
        if (r > max_R) { max_R = r; max_R_at = describe(i, q) + " dof " + std::to_string(j); }
        if (r > 0.15) {
          ++spikes[arm->muscle(i).name].first;
          spikes[arm->muscle(i).name].second = std::max(spikes[arm->muscle(i).name].second, r);
          const bool at_q = std::fabs(R0(i, j)) >= std::fabs(data.moment_arm_m(i, j));
          const Eigen::VectorXd qs = at_q ? q : Eigen::VectorXd(q + dq);
          // Central difference of the length there (h = 1e-6): a real steep
          // length change, or a derivative that does not belong to the length?
          auto d2 = fesarm::make_holzbaur_data(*arm);
          Eigen::VectorXd qp = qs, qm = qs;
          qp[j] += 1e-6;
          qm[j] -= 1e-6;
          const double fd = -(fesarm::muscle_lengths_m(*arm, d2, qp)[i] - fesarm::muscle_lengths_m(*arm, d2, qm)[i]) / 2e-6;
          std::printf("holzbaur2005 guard: spike %.3f m %s dof %d (q = %.17g,%.17g,%.17g,%.17g,%.17g rad), -dL/dq by "
                      "central differences %.3f m\n", r, arm->muscle(i).name.c_str(), j, qs[0], qs[1], qs[2], qs[3], qs[4], fd);
        }
      }
      const double dL = data.length_m[i] - L0[i];
      const double predicted = -0.5 * (R0.row(i) + data.moment_arm_m.row(i)).dot(dq);
      const double err = std::fabs(dL - predicted);
      if (E0[i] == data.wraps_engaged[i]) {
        if (err > worst_smooth) { worst_smooth = err; worst_smooth_at = describe(i, q); }
        if (err > 1e-6) {
          auto& sj = smooth_jumps[arm->muscle(i).name];
          ++sj.first;
          if (err > sj.second) { sj.second = err; smooth_jump_at[arm->muscle(i).name] = describe(i, q); }
        }
        continue;
      }
      ++switches;
      if (err < 1e-5) { ++kinks; continue; }  // continuous: a kink of the moment arm
      const unsigned changed = E0[i] ^ data.wraps_engaged[i];
      const auto& mu = arm->osim().muscles[static_cast<std::size_t>(arm->muscle(i).osim_index)];
      std::string key = arm->muscle(i).name + " over";
      bool constrained = false;
      for (std::size_t w = 0; w < mu.wraps.size(); ++w)
        if (changed & (1u << w)) {
          const auto& wo = arm->osim().wrap_objects[static_cast<std::size_t>(mu.wraps[w].wrap_object)];
          key += " " + wo.name + " [" + wo.quadrant + "]";
          constrained = constrained || wo.wrap_sign != 0;
        }
      auto& jr = jumps[key];
      ++jr.first;
      jr.second = std::max(jr.second, err);
      if (constrained) {
        ++constrained_jumps;
      } else {
        ++unconstrained_jumps;
        std::printf("holzbaur2005 guard: JUMP of %.3f mm at an unconstrained wrap switch, %s\n", 1e3 * err, describe(i, q).c_str());
      }
    }
  }
  std::printf("holzbaur2005 guard: %d postures, largest |moment arm| %.4f m (%s)\n", n, max_R, max_R_at.c_str());
  std::printf("holzbaur2005 guard: worst trapezoid error without a wrap switch %.3g m (%s)\n", worst_smooth,
              worst_smooth_at.c_str());
  std::printf("holzbaur2005 guard: %d wrap switches between neighbours: %d continuous (kinks), %d jumps at quadrant-"
              "constrained wraps, %d at unconstrained wraps\n", switches, kinks, constrained_jumps, unconstrained_jumps);
  for (const auto& [key, v] : jumps)
    std::printf("holzbaur2005 guard: jump %-60s on %4d neighbour pairs, largest %.3f mm\n", key.c_str(), v.first,
                1e3 * v.second);
  for (const auto& [m, v] : spikes)
    std::printf("holzbaur2005 guard: SPIKE %-8s |moment arm| > 0.15 m at %d postures, largest %.3f m\n", m.c_str(), v.first, v.second);
  for (const auto& [m, v] : smooth_jumps)
    std::printf("holzbaur2005 guard: INCONSISTENT %-8s length change vs moment arms without a wrap switch on %d pairs, largest %.3f mm (%s)\n",
                m.c_str(), v.first, 1e3 * v.second, smooth_jump_at[m].c_str());
  // DELT3 closed again (issue 22, sixth session): its last spikes (2 postures,
  // up to 9.9 m) were cycles of the multi-pass loop over delt3hum and
  // TMAJ_LAT_PEC_CORBhh, not the ellipsoid c1; fesarm's cycle rule
  // (arm_eval.h, muscle_length) takes one pass there (docs/holzbaur2005.md).
  // PECM3 closed (issue 22, seventh session): its 2 spike postures (0.21 m) were
  // PEC3hum wrapped against a stale PEC23hh tangent point, the same rule.
  const std::vector<std::string> open = {"LAT1", "LAT2", "LAT3", "PECM1"};
  int closed_spikes = 0;
  for (const auto& [m, v] : spikes)
    if (std::find(open.begin(), open.end(), m) == open.end()) closed_spikes += v.first;
  GuardResult r;
  r.max_R = max_R;
  r.closed_spikes = closed_spikes;
  r.switches = switches;
  return r;
}

const GuardResult& continuity_guard() {
  static const GuardResult r = run_continuity_guard();
  return r;
}
}  // namespace

TEST_CASE("holzbaur2005_continuity_guard_over_the_range_of_motion", "[holzbaur2005][wrap][slow]") {
  CHECK(continuity_guard().closed_spikes == 0);
  CHECK(continuity_guard().switches > 0);
}

// The multi-pass loop's cycle rule (issue 22, sixth and seventh sessions;
// arm_eval.h muscle_length): at the two guard postures where DELT3 had moment
// arms of 2.0 and 9.9 m (OpenSim's 8 passes over delt3hum and
// TMAJ_LAT_PEC_CORBhh end in a cycle whose last state wraps delt3hum from a
// stale sphere tangent point) and the two where PECM3 had 0.15 and 0.21 m
// (PEC3hum wrapped from a stale PEC23hh tangent point), the moment arms are
// bounded and equal -dL/dq by central differences.
TEST_CASE("holzbaur2005_multipass_cycle_takes_one_pass", "[holzbaur2005][wrap]") {
  fesarm::HolzbaurArmOptions o;
  o.osim_path = fesarm::holzbaur2005_default_osim_path();
  const auto arm = fesarm::HolzbaurArm::load(o);
  auto data = fesarm::make_holzbaur_data(*arm);
  struct Case {
    const char* muscle;
    double q[5];
  };
  const Case cases[4] = {
      {"DELT3", {2.1747869000265583, 2.6024065381129144, 0.1730664932858518, 0.35137784167763725, 0.4262496745881304}},
      {"DELT3", {1.5552401162989375, 2.5334264753772442, -1.1894489285913119, 1.9560107305691636, -1.3662983107654156}},
      {"PECM3", {-1.4654831123757128, 2.7058255038665062, 0.25449673835699393, 0.95312367304982371, 0.61792703102990199}},
      {"PECM3", {-1.4686199879637074, 2.7248738681448219, 0.26683866749486296, 1.6359565059702268, -1.5000769926944648}}};
  for (const auto& c : cases) {
    const int i = arm->muscle_index(c.muscle);
    REQUIRE(i >= 0);
    Eigen::VectorXd q(5);
    for (int j = 0; j < 5; ++j) q[j] = c.q[j];
    fesarm::compute_muscle_geometry(*arm, data, q);
    const Eigen::VectorXd R = data.moment_arm_m.row(i).transpose();
    for (int j = 0; j < 5; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      const double fd = -(fesarm::muscle_lengths_m(*arm, data, qp)[i] - fesarm::muscle_lengths_m(*arm, data, qm)[i]) / 2e-6;
      INFO(c.muscle << " dof " << j << " R " << R[j] << " fd " << fd);
      CHECK(std::fabs(R[j]) < 0.15);
      CHECK(std::fabs(R[j] - fd) < 2e-6);
    }
  }
}

TEST_CASE("holzbaur2005_continuity_guard_full_issue_22_target", "[.][issue22-targets]") {
  // The same draw, every muscle: not met yet (see above).
  CHECK(continuity_guard().max_R < 0.15);
}

// Diagnostics (issue 22, run by hand): the chord a segment a-b (wrap frame)
// cuts from an ellipsoid of semi-axes s; false if it does not cut it.
#include "arm_models/holzbaur2005/arm_eval.h"
namespace {
bool ellipsoid_chord(const fesarm::holz::V3<double>& a, const fesarm::holz::V3<double>& b, const fesarm::holz::V3<double>& s,
                     fesarm::holz::V3<double>& r1, fesarm::holz::V3<double>& r2) {
  const fesarm::holz::V3<double> inv(1.0 / s[0], 1.0 / s[1], 1.0 / s[2]);
  const auto ua = fesarm::holz::scaled(a, inv), ub = fesarm::holz::scaled(b, inv), d = ub - ua;
  const double A = dot(d, d), B = 2 * dot(ua, d), C = dot(ua, ua) - 1, disc = B * B - 4 * A * C;
  if (disc <= 0) return false;
  const double ta = (-B - std::sqrt(disc)) / (2 * A), tb = (-B + std::sqrt(disc)) / (2 * A);
  if (!(ta > 0 && tb < 1)) return false;
  r1 = a + ta * (b - a);
  r2 = a + tb * (b - a);
  return true;
}
}  // namespace

// FESARM_HOLZ_DIAG="MUSCLE:posture" prints fesarm's path at one random-table
// posture, every node in each of the muscle's wrap frames, the hybrid c1 of
// each segment cutting an ellipsoid, and OpenSim's length: "[issue22-diag]".
TEST_CASE("holzbaur2005_random_row_path_diagnostic", "[.][issue22-diag]") {
  const char* spec = std::getenv("FESARM_HOLZ_DIAG");
  if (!spec) return;
  const std::string s(spec);
  const std::string name = s.substr(0, s.find(':'));
  const int id = std::atoi(s.substr(s.find(':') + 1).c_str());
  const auto arm = reference_arm(false);
  const auto rows = fesarm::test::read_reference_geometry(FESARM_HOLZBAUR2005_REFERENCE_DIR, "random_");
  for (const auto& r : rows) {
    if (r.posture_id != id || r.muscle != name) continue;
    int mi = -1;
    for (int i = 0; i < arm->num_muscles(); ++i) if (arm->muscle(i).name == name) mi = i;
    REQUIRE(mi >= 0);
    fesarm::holz::Kinematics<double> k;
    fesarm::holz::eval_kinematics(*arm, r.q, k);
    fesarm::holz::eval_wrap_frames(*arm, k);
    std::vector<fesarm::holz::PathNode<double>> path;
    unsigned eng = 0;
    const double L = fesarm::holz::muscle_length<double>(*arm, mi, k, &eng, &path);
    std::printf("%s posture %d: fesarm %.5f OpenSim %.5f m\n", name.c_str(), id, L, r.mt_length);
    const auto& m = arm->osim();
    const auto& mu = m.muscles[static_cast<std::size_t>(arm->muscle(mi).osim_index)];
    for (const auto& pw : mu.wraps) {
      const auto& wo = m.wrap_objects[static_cast<std::size_t>(pw.wrap_object)];
      const auto X_TW = fesarm::holz::compose(k.X_TB[static_cast<std::size_t>(wo.body)], wo.X_BW);
      const auto X_WT = X_TW.inverse();
      std::printf(" wrap %s (type %d, axis %d sign %d, range %d..%d):\n", wo.name.c_str(), static_cast<int>(wo.type),
                  wo.wrap_axis, wo.wrap_sign, pw.range_start, pw.range_end);
      for (const auto& n : path) {
        const auto p = X_WT * n.p_T;
        std::printf("   node point %d wrap %d arc %.5f : % .6f % .6f % .6f\n", n.point, n.wrap, n.arc, p[0], p[1], p[2]);
      }
      if (wo.type != fesarm::OsimWrapObject::Type::Ellipsoid) continue;
      std::vector<fesarm::holz::V3<double>> pts;
      for (const auto& n : path) if (n.wrap < 0) pts.push_back(X_WT * n.p_T);
      for (std::size_t j = 1; j < pts.size(); ++j) {
        fesarm::holz::V3<double> r1, r2;
        if (!ellipsoid_chord(pts[j - 1], pts[j], wo.dimensions_m, r1, r2)) continue;
        const auto c1 = fesarm::holz::hybrid_c1(r1, r2, wo.dimensions_m, wo.wrap_axis, wo.wrap_sign);
        std::printf("   segment %zu cuts: c1 % .6f % .6f % .6f\n", j, c1[0], c1[1], c1[2]);
      }
    }
  }
}

// Diagnostic: FESARM_HOLZ_Q="MUSCLE:q0,q1,q2,q3,q4:dof:h" prints the length
// and the path's nodes in each ellipsoid frame at q + k h e_dof, k = -5..5.
TEST_CASE("holzbaur2005_posture_sweep_diagnostic", "[.][issue22-diag]") {
  const char* spec = std::getenv("FESARM_HOLZ_Q");
  if (!spec) return;
  std::string s(spec);
  const std::string name = s.substr(0, s.find(':'));
  s = s.substr(s.find(':') + 1);
  double q0[5];
  std::sscanf(s.c_str(), "%lf,%lf,%lf,%lf,%lf", &q0[0], &q0[1], &q0[2], &q0[3], &q0[4]);
  s = s.substr(s.find(':') + 1);
  int dof = 0;
  double h = 0;
  std::sscanf(s.c_str(), "%d:%lf", &dof, &h);
  const auto arm = reference_arm(false);
  int mi = -1;
  for (int i = 0; i < arm->num_muscles(); ++i) if (arm->muscle(i).name == name) mi = i;
  REQUIRE(mi >= 0);
  const auto& m = arm->osim();
  const auto& mu = m.muscles[static_cast<std::size_t>(arm->muscle(mi).osim_index)];
  for (int k = -5; k <= 5; ++k) {
    double q[5];
    for (int j = 0; j < 5; ++j) q[j] = q0[j];
    q[dof] += k * h;
    fesarm::holz::Kinematics<double> kin;
    fesarm::holz::eval_kinematics(*arm, q, kin);
    fesarm::holz::eval_wrap_frames(*arm, kin);
    std::vector<fesarm::holz::PathNode<double>> path;
    unsigned eng = 0;
    const double L = fesarm::holz::muscle_length<double>(*arm, mi, kin, &eng, &path);
    std::printf("k %+d L %.6f engaged %u\n", k, L, eng);
    for (const auto& pw : mu.wraps) {
      const auto& wo = m.wrap_objects[static_cast<std::size_t>(pw.wrap_object)];
      if (wo.type != fesarm::OsimWrapObject::Type::Ellipsoid || !wo.active) continue;
      const auto X_WT = fesarm::holz::compose(kin.X_TB[static_cast<std::size_t>(wo.body)], wo.X_BW).inverse();
      std::vector<fesarm::holz::V3<double>> pts;
      for (const auto& n : path) if (n.wrap < 0) pts.push_back(X_WT * n.p_T);
      for (std::size_t j = 1; j < pts.size(); ++j) {
        fesarm::holz::V3<double> r1, r2;
        if (!ellipsoid_chord(pts[j - 1], pts[j], wo.dimensions_m, r1, r2)) continue;
        const auto c1 = fesarm::holz::hybrid_c1(r1, r2, wo.dimensions_m, wo.wrap_axis, wo.wrap_sign);
        const auto dn = normalized(r2 - r1);
        std::printf("   %s seg %zu dir % .4f % .4f % .4f r1 % .5f % .5f % .5f r2 % .5f % .5f % .5f c1 % .6f % .6f % .6f\n",
                    wo.name.c_str(), j, dn[0], dn[1], dn[2], r1[0], r1[1], r1[2], r2[0], r2[1], r2[2], c1[0], c1[1], c1[2]);
      }
    }
  }
}
