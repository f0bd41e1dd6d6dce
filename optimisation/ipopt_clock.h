#pragma once
// Ipopt 3.11 reads the process's user and system CPU time (getrusage, one
// system call each) at the start and at the end of every timed task: for
// the Liao solves (17 variables) that is ~40 % of a solve on this machine
// (bench/RESULTS.md). 3.11 has no option to turn its timing off (3.12 added
// `timing_statistics`). Its two clock functions, Ipopt::CpuTime and
// Ipopt::SysTime, are exported from libipopt and called through its PLT, so
// fesarm's definitions (optimisation/ipopt_clock.cpp) take their place in
// every fesarm executable. They read the same clock as Ipopt's:
//   exact:  getrusage at every call, as Ipopt's own;
//   coarse (the default of every thread): the reading of getrusage
//          is reused while less than kIpoptCoarseClockPeriodS of monotonic
//          wall time (clock_gettime, no system call) has passed since it was
//          taken, on this thread; so a CPU time is at most that period old.
//          max_cpu_time_s is then checked to within that period; only
//          Ipopt's own timing statistics (never printed by fesarm) coarsen.
// Neither changes an iterate: Ipopt's decisions do not depend on its clock
// except the max_cpu_time limit.
#include <string>

namespace fesarm {

enum class IpoptClock { exact, coarse };

inline constexpr double kIpoptCoarseClockPeriodS = 1e-4;

// Sets this thread's clock mode for its lifetime, restores the previous one.
class ScopedIpoptClock {
 public:
  explicit ScopedIpoptClock(IpoptClock mode);
  ~ScopedIpoptClock();
  ScopedIpoptClock(const ScopedIpoptClock&) = delete;
  ScopedIpoptClock& operator=(const ScopedIpoptClock&) = delete;

 private:
  IpoptClock previous_;
};

// true if the Ipopt::CpuTime and Ipopt::SysTime that Ipopt calls are fesarm's
// (the dynamic linker resolved Ipopt's PLT entries to this executable's).
bool ipopt_clock_is_fesarms();

// "coarse" / "exact" (this thread's mode) when ipopt_clock_is_fesarms(), else "ipopt" (Ipopt's own).
std::string ipopt_clock_name();

// Number of getrusage calls made by fesarm's Ipopt clock on this thread (for the benchmark).
long long ipopt_clock_readings();

}  // namespace fesarm
