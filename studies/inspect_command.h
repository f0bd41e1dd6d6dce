#pragma once
// `fesarm inspect [CONFIG] [--q a,b,c,d,e]... [--deg] [--format csv|json] [--set k=v]`:
// for each posture (config table [postures], name = [5 angles], and/or --q),
// prints the Holzbaur arm's muscle lengths, moment arms, gravity torques,
// endpoint position, Jacobian and palm normal to stdout as CSV or JSON.
#include <string>
#include <vector>

namespace fesarm {
// Returns the process exit code.
int run_inspect(const std::string& config_path, const std::vector<std::string>& q_args, bool degrees,
                const std::string& format, const std::vector<std::string>& overrides);
}  // namespace fesarm
