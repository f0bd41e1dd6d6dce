// fesarm command-line entry point. Subcommands:
//   simulate CONFIG --out DIR [--set key=value]...      one movement of any arm (arm.model)
//   jagodnik2010 CONFIG --out DIR [--set key=value]...  the Jagodnik 2010 study
//   study CONFIG --out DIR [--set key=value]...         a controller-tuning study scripted in a config
//   animate OUT_DIR [--fps N] [--no-mp4]                 GIF/MP4 of a simulated movement
//   inspect [CONFIG] [--q a,b,c,d,e]... [--deg] [--format csv|json]  Holzbaur arm geometry
#include <CLI/CLI.hpp>

#include "studies/animate_command.h"
#include "studies/command_line.h"
#include "studies/inspect_command.h"
#include "studies/jagodnik2010/study.h"
#include "studies/simulate_command.h"
#include "studies/study/scripted_study.h"

int main(int argc, char** argv) {
  CLI::App app{"fesarm: musculoskeletal simulation for FES control of the arm"};
  app.require_subcommand(1);

  std::string config, out = "out/simulate";
  std::vector<std::string> sets;
  bool quiet = false;
  CLI::App* sim = app.add_subcommand(
      "simulate", "simulate one movement of any arm (arm.model = jagodnik2010 | holzbaur2005 | freeman)");
  sim->add_option("config", config, "TOML config file")->required();
  sim->add_option("--out", out, "output directory")->capture_default_str();
  sim->add_option("--set", sets, "override a config key, e.g. --set task.duration_s=1.5");
  sim->add_flag("-q,--quiet", quiet, "print nothing on success");

  std::string study_config, study_out = "out/jagodnik2010";
  std::vector<std::string> study_sets;
  CLI::App* jag = app.add_subcommand(
      "jagodnik2010", "Jagodnik 2010 PD study: optimise, Table 3, Table 4, figures, report (resumable)");
  jag->add_option("config", study_config, "TOML study config")->required();
  jag->add_option("--out", study_out, "output directory (checkpoints live here)")->capture_default_str();
  jag->add_option("--set", study_sets, "override a config key, e.g. --set study.threads=1");
  std::string study_shard;
  std::vector<std::string> study_merge;
  jag->add_option("--shard", study_shard, "I/N: only optimisation runs i with i % N == I, then stop (job arrays)");
  jag->add_option("--merge", study_merge, "shard output folders whose finished runs this study takes");

  std::string inspect_config, inspect_format = "csv";
  std::vector<std::string> inspect_q, inspect_sets;
  bool inspect_deg = false;
  CLI::App* insp = app.add_subcommand(
      "inspect", "Holzbaur 2005 arm: muscle lengths, moment arms, gravity torques, endpoint, Jacobian");
  insp->add_option("config", inspect_config, "TOML config with [arm] and [postures] (optional)");
  insp->add_option("--q", inspect_q, "posture: 5 comma-separated angles (rad, or deg with --deg)");
  insp->add_flag("--deg", inspect_deg, "--q angles in degrees");
  insp->add_option("--format", inspect_format, "csv or json")->capture_default_str();
  insp->add_option("--set", inspect_sets, "override a config key");

  std::string animate_dir;
  int animate_fps = 25;
  bool animate_no_mp4 = false;
  CLI::App* anim = app.add_subcommand("animate", "GIF and MP4 of a movement simulated into OUT_DIR");
  anim->add_option("out_dir", animate_dir, "output directory of `fesarm simulate`")->required();
  anim->add_option("--fps", animate_fps, "frames per second")->capture_default_str()->check(CLI::Range(1, 100));
  anim->add_flag("--no-mp4", animate_no_mp4, "write the GIF only");

  std::string generic_config, generic_out = "out/study";
  std::vector<std::string> generic_sets;
  CLI::App* gen = app.add_subcommand(
      "study", "controller-tuning study scripted in a config: arm, gain layout, tasks, cost, optimiser, tests (resumable)");
  gen->add_option("config", generic_config, "TOML study config (docs/study.md)")->required();
  gen->add_option("--out", generic_out, "output directory (checkpoints live here)")->capture_default_str();
  gen->add_option("--set", generic_sets, "override a config key, e.g. --set optimiser.threads=1");

  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  return fesarm::run_command_line("fesarm", app, argc, argv, [&]() -> int {
    if (*sim) return fesarm::run_simulate(config, out, sets, quiet);
    if (*jag) {
      fesarm::StudyParts parts;
      if (!study_shard.empty()) parts.shard = fesarm::parse_shard_option(study_shard);
      parts.merge_dirs = study_merge;
      return fesarm::run_jagodnik2010_study(study_config, study_out, study_sets, command_line, parts);
    }
    if (*gen) return fesarm::run_study(generic_config, generic_out, generic_sets, command_line);
    if (*anim) return fesarm::run_animate(animate_dir, animate_fps, animate_no_mp4);
    return fesarm::run_inspect(inspect_config, inspect_q, inspect_deg, inspect_format, inspect_sets);
  });
}
