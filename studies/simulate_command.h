#pragma once
// `fesarm simulate CONFIG --out DIR [--set key=value ...]`: one planar
// reaching movement. Writes into DIR:
//   timeseries.csv, timeseries.sto   the recorded time series
//   effective_config.toml             every setting used (re-runnable)
//   model_parameters.csv              every effective model parameter
//   summary.json                      eq. (5)/(6) metrics; written last
#include <string>
#include <vector>

namespace fesarm {
// Returns the process exit code; errors are printed to stderr.
int run_simulate(const std::string& config_path, const std::string& out_dir,
                 const std::vector<std::string>& overrides, bool quiet);
}  // namespace fesarm
