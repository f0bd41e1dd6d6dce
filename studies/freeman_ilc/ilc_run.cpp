#include "studies/freeman_ilc/ilc_run.h"

#include <Eigen/Cholesky>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "engine/atomic_file.h"
#include "engine/bad_input.h"
#include "engine/simulate.h"

namespace fesarm {

namespace {
std::string fmt(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
}  // namespace

std::string fnv1a_digest(const std::string& text) {
  unsigned long long h = 14695981039346656037ull;  // offset basis 0xcbf29ce484222325
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", h);
  return b;
}

std::string to_text(const IlcCheckpoint& c) {
  std::ostringstream o;
  o << "fesarm_freeman_ilc_checkpoint 1\nconfig " << c.config_digest << "\nnext_trial " << c.next_trial
    << "\nv " << c.v.size();
  for (Eigen::Index i = 0; i < c.v.size(); ++i) o << ' ' << fmt(c.v[i]);
  o << "\nrms_hand_error_mm " << c.rms_hand_error_mm.size();
  for (double x : c.rms_hand_error_mm) o << ' ' << fmt(x);
  o << "\nrms_thf_error_deg " << c.rms_thf_error_deg.size();
  for (double x : c.rms_thf_error_deg) o << ' ' << fmt(x);
  o << "\nend\n";
  return o.str();
}

IlcCheckpoint checkpoint_from_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  auto bad = [&](const std::string& what) -> BadInput {
    return BadInput("checkpoint '" + source + "': " + what);
  };
  std::string word;
  int version = 0;
  if (!(in >> word >> version) || word != "fesarm_freeman_ilc_checkpoint" || version != 1)
    throw bad("not a version-1 Freeman ILC checkpoint");
  IlcCheckpoint c;
  if (!(in >> word >> c.config_digest) || word != "config") throw bad("bad config digest");
  if (!(in >> word >> c.next_trial) || word != "next_trial" || c.next_trial < 0) throw bad("bad next_trial");
  long n = 0;
  if (!(in >> word >> n) || word != "v" || n < 1) throw bad("bad v");
  c.v.resize(n);
  for (long i = 0; i < n; ++i)
    if (!(in >> c.v[i])) throw bad("truncated v");
  for (auto* vec : {&c.rms_hand_error_mm, &c.rms_thf_error_deg}) {
    if (!(in >> word >> n) || n < 0) throw bad("bad norm history");
    vec->resize(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i)
      if (!(in >> (*vec)[static_cast<std::size_t>(i)])) throw bad("truncated norm history");
  }
  if (!(in >> word) || word != "end") throw bad("missing end marker (truncated file)");
  if (static_cast<int>(c.rms_hand_error_mm.size()) != c.next_trial) throw bad("history does not match next_trial");
  return c;
}

IlcUpdate::IlcUpdate(const DiscreteModel& model, const IlcSettings& settings, int N)
    : model_(model), settings_(settings) {
  if (settings_.algorithm == "norm_optimal") {
    G_ = lifted_matrix(model_, N);
    Eigen::MatrixXd A = G_.transpose() * G_;
    A.diagonal().array() += settings_.norm_optimal_weight;
    H_ = A.llt().solve(G_.transpose());
  }
}

Eigen::VectorXd IlcUpdate::next(const Eigen::VectorXd& v, const Eigen::VectorXd& e) const {
  if (settings_.algorithm == "norm_optimal") return v + H_ * e;
  return v + settings_.beta * adjoint(model_, e);  // eq. (22)
}

IlcCheckpoint start_ilc(const FreemanContext& ctx, const IlcRunOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(o.out_dir);
  const int N = ctx.reference.N;
  const std::string ck_path = (fs::path(o.out_dir) / "checkpoint.txt").string();
  IlcCheckpoint c;
  if (o.resume && fs::exists(ck_path)) {
    c = checkpoint_from_text(read_file(ck_path), ck_path);
    if (c.config_digest != o.config_digest)
      throw BadInput("checkpoint '" + ck_path +
                               "' was made with a different configuration; rerun with --fresh");
    if (c.v.size() != N) throw BadInput("checkpoint '" + ck_path + "': input length does not match the config");
  } else {
    c.v = ctx.reference.q.col(1).head(N);  // v_0 = ϑf* (the feedback system alone)
    c.config_digest = o.config_digest;
  }
  return c;
}

void record_ilc_trial(const Reference& ref, const IlcUpdate& update, const IlcRunOptions& o, const TrialResult& r,
                      IlcCheckpoint& c) {
  namespace fs = std::filesystem;
  if (o.write_trials) {
    char name[32];
    std::snprintf(name, sizeof name, "trial_%02d.csv", c.next_trial + 1);
    write_file_atomically((fs::path(o.out_dir) / name).string(), trial_csv(r, ref));
  }
  c.rms_hand_error_mm.push_back(r.rms_hand_error_mm);
  c.rms_thf_error_deg.push_back(r.rms_thf_error_deg);
  c.v = update.next(c.v, r.e_rad);
  ++c.next_trial;
  std::ostringstream norms;
  norms << "trial,rms_hand_error_mm,rms_thf_error_deg\n";
  for (std::size_t i = 0; i < c.rms_hand_error_mm.size(); ++i)
    norms << i + 1 << ',' << fmt(c.rms_hand_error_mm[i]) << ',' << fmt(c.rms_thf_error_deg[i]) << '\n';
  write_file_atomically((fs::path(o.out_dir) / "norms.csv").string(), norms.str());
  write_file_atomically((fs::path(o.out_dir) / "checkpoint.txt").string(), to_text(c));
}

IlcCheckpoint run_ilc(const FreemanContext& ctx, const DiscreteModel& design, const IlcRunOptions& o) {
  IlcCheckpoint c = start_ilc(ctx, o);
  const IlcUpdate update(design, ctx.study.ilc, ctx.reference.N);
  int done = 0;
  while (c.next_trial < ctx.study.ilc.trials) {
    if (o.stop_after_trials >= 0 && done >= o.stop_after_trials) break;
    TrialResult r;
    try {
      r = run_trial(ctx, c.v, c.next_trial, o.stop_requested);
    } catch (const SimulationInterrupted&) {
      break;  // the checkpoint of the last finished trial stands; resumed, this trial is rerun
    }
    record_ilc_trial(ctx.reference, update, o, r, c);
    ++done;
    if (o.stop_requested && o.stop_requested()) break;
  }
  return c;
}

}  // namespace fesarm
