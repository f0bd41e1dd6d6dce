// fesarm command-line entry point. Subcommands:
//   simulate CONFIG --out DIR [--set key=value]...   one planar reaching movement
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "engine/config_reader.h"
#include "engine/integrator.h"
#include "studies/simulate_command.h"

int main(int argc, char** argv) {
  CLI::App app{"fesarm: musculoskeletal simulation for FES control of the arm"};
  app.require_subcommand(1);

  std::string config, out = "out/simulate";
  std::vector<std::string> sets;
  bool quiet = false;
  CLI::App* sim = app.add_subcommand("simulate", "simulate one PD-controlled reaching movement");
  sim->add_option("config", config, "TOML config file")->required();
  sim->add_option("--out", out, "output directory")->capture_default_str();
  sim->add_option("--set", sets, "override a config key, e.g. --set task.duration_s=1.5");
  sim->add_flag("-q,--quiet", quiet, "print nothing on success");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*sim) return fesarm::run_simulate(config, out, sets, quiet);
  } catch (const fesarm::ConfigError& e) {
    std::fprintf(stderr, "fesarm: error: %s\n", e.what());
    return 2;
  } catch (const fesarm::IntegrationError& e) {
    std::fprintf(stderr, "fesarm: integration failed: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fesarm: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
