#include "studies/freeman_ilc/freeman_runs.h"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "engine/simulate.h"
#include "studies/freeman_ilc/freeman_trial_message.h"

namespace fesarm {

namespace {

// In every checkpoint digest: a checkpoint of the study's former
// minimal-coordinate plant (before issue 24) is not resumed on the engine's.
const char* const kPlantTag = "\nplant engine";

}  // namespace

std::string design_ratio_label(double r) {
  char b[32];
  std::snprintf(b, sizeof b, "r%.3g", r);
  return b;
}

std::vector<FreemanRun> freeman_runs(const FreemanStudy& s) {
  std::vector<FreemanRun> runs;
  // The design models: one study and context for all, digest of the
  // effective config without the trial count and the sweep (own digests).
  const auto study = std::make_shared<const FreemanStudy>(s);
  const auto ctx = std::make_shared<const FreemanContext>(*study);
  std::string digest_text;
  {
    FreemanStudy s0 = s;
    s0.ilc.trials = 0;
    s0.ellipse_sensitivity = {};
    std::ostringstream t;
    t << "# effective configuration of fesarm_freeman (every default filled in)\n" << effective_config(s0) << '\n';
    digest_text = t.str() + kPlantTag;
  }
  for (double r : s.ilc.design_ratios) {
    FreemanRun run;
    run.kind = FreemanRun::Kind::design_model;
    run.value = r;
    run.folder = "model_" + design_ratio_label(r);
    run.study = study;
    run.ctx = ctx;
    run.design = discretise_zoh(design_closed_loop(s.design, r), s.ilc.sample_time_s);
    run.config_digest = fnv1a_digest(digest_text + "\ndesign_ratio " + design_ratio_label(r));
    run.write_trials = true;
    runs.push_back(std::move(run));
  }
  // The matched model with other ellipse half-widths (issue 20).
  if (s.ellipse_sensitivity.trials > 0)
    for (double w : s.ellipse_sensitivity.semi_minor_m) {
      auto sw = std::make_shared<FreemanStudy>(s);
      sw->reference.semi_minor_m = w;
      sw->ilc.trials = s.ellipse_sensitivity.trials;
      sw->ilc.design_ratios = {s.matched_ratio_s()};
      FreemanRun run;
      run.kind = FreemanRun::Kind::ellipse_width;
      run.value = w;
      char label[48];
      std::snprintf(label, sizeof label, "ellipse_w%.4g", w);
      run.folder = label;
      run.study = sw;
      run.ctx = std::make_shared<const FreemanContext>(*sw);
      run.design = discretise_zoh(design_closed_loop(sw->design, s.matched_ratio_s()), sw->ilc.sample_time_s);
      FreemanStudy sd = *sw;  // the digest ignores the trial count (a finished sweep can be extended)
      sd.ilc.trials = 0;
      sd.ellipse_sensitivity = {};
      std::ostringstream t;
      t << effective_config(sd);
      run.config_digest = fnv1a_digest(t.str() + kPlantTag + "\nellipse sensitivity");
      run.write_trials = false;
      runs.push_back(std::move(run));
    }
  return runs;
}

Job freeman_trial_job(std::shared_ptr<const std::vector<FreemanRun>> runs, std::function<bool()> stop_requested) {
  return [runs = std::move(runs), stop = std::move(stop_requested)](const JobInput& in) -> JobOutput {
    if (in.size() < 2 || !(in[0] >= 0.0) || in[0] >= static_cast<double>(runs->size()))
      throw std::invalid_argument("freeman trial job: bad run index");
    const FreemanRun& run = (*runs)[static_cast<std::size_t>(in[0])];
    const int N = run.ctx->reference.N;
    if (in.size() != 2 + static_cast<std::size_t>(N)) throw std::invalid_argument("freeman trial job: input length");
    const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(in.data() + 2, N);
    try {
      return encode(run_trial(*run.ctx, v, static_cast<int>(in[1]), stop), run.write_trials);
    } catch (const SimulationInterrupted&) {
      return {};
    }
  };
}

FreemanRunsOutcome run_freeman_runs(const std::vector<FreemanRun>& runs, const std::string& out_dir, bool fresh,
                                    BatchEvaluator& trials, const std::function<bool()>& stop_requested,
                                    const std::vector<std::size_t>& which) {
  namespace fs = std::filesystem;
  FreemanRunsOutcome out;
  std::vector<IlcRunOptions> options(which.size());
  std::vector<std::unique_ptr<IlcUpdate>> updates;
  for (std::size_t k = 0; k < which.size(); ++k) {
    const FreemanRun& run = runs.at(which[k]);
    IlcRunOptions& o = options[k];
    o.out_dir = (fs::path(out_dir) / run.folder).string();
    o.resume = !fresh;
    o.write_trials = run.write_trials;
    o.config_digest = run.config_digest;
    if (fresh && fs::exists(o.out_dir + "/checkpoint.txt")) fs::remove(o.out_dir + "/checkpoint.txt");
    out.runs.push_back(start_ilc(*run.ctx, o));
    updates.push_back(std::make_unique<IlcUpdate>(run.design, run.study->ilc, run.ctx->reference.N));
  }
  while (true) {
    std::vector<std::size_t> owner;  // index into which
    std::vector<JobInput> inputs;
    for (std::size_t k = 0; k < which.size(); ++k) {
      const IlcCheckpoint& c = out.runs[k];
      if (c.next_trial >= runs[which[k]].trials()) continue;
      JobInput in{static_cast<double>(which[k]), static_cast<double>(c.next_trial)};
      in.insert(in.end(), c.v.data(), c.v.data() + c.v.size());
      inputs.push_back(std::move(in));
      owner.push_back(k);
    }
    if (inputs.empty()) break;
    const std::vector<JobOutput> results = trials.map(inputs);
    bool stopped = false;
    for (std::size_t j = 0; j < results.size(); ++j) {
      if (results[j].empty()) {  // stopped by a signal (here or on another rank): re-run on resume
        stopped = true;
        continue;
      }
      const std::size_t k = owner[j];
      const FreemanRun& run = runs[which[k]];
      record_ilc_trial(run.ctx->reference, *updates[k], options[k],
                       decode_trial_result(results[j], run.ctx->reference.N), out.runs[k]);
    }
    if (stopped || (stop_requested && stop_requested())) return out;
  }
  out.finished = true;
  return out;
}

}  // namespace fesarm
