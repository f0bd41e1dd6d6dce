// fesarm's Ipopt::CpuTime / Ipopt::SysTime (optimisation/ipopt_clock.h).
#include "optimisation/ipopt_clock.h"

#include <dlfcn.h>
#include <sys/resource.h>
#include <time.h>

#include <coin/IpUtils.hpp>

namespace fesarm {
namespace {

struct ClockState {
  IpoptClock mode = IpoptClock::coarse;
  double taken_wall_s = -1.0;  // monotonic time of the last getrusage (-1: none)
  double user_s = 0, sys_s = 0;
  long long readings = 0;
};

// Per thread: a clock reading and the mode; no state shared between threads.
thread_local ClockState t_clock;

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const ClockState& read_clock() {
  ClockState& c = t_clock;
  if (c.mode == IpoptClock::coarse) {
    const double now = monotonic_s();
    if (c.taken_wall_s >= 0 && now - c.taken_wall_s < kIpoptCoarseClockPeriodS) return c;
    c.taken_wall_s = now;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  c.user_s = static_cast<double>(usage.ru_utime.tv_sec) + 1e-6 * static_cast<double>(usage.ru_utime.tv_usec);
  c.sys_s = static_cast<double>(usage.ru_stime.tv_sec) + 1e-6 * static_cast<double>(usage.ru_stime.tv_usec);
  ++c.readings;
  return c;
}

}  // namespace

ScopedIpoptClock::ScopedIpoptClock(IpoptClock mode) : previous_(t_clock.mode) {
  t_clock.mode = mode;
  t_clock.taken_wall_s = -1.0;  // a fresh reading at the first call
}

ScopedIpoptClock::~ScopedIpoptClock() {
  t_clock.mode = previous_;
  t_clock.taken_wall_s = -1.0;
}

bool ipopt_clock_is_fesarms() {
  using Clock = Ipopt::Number (*)();
  const Clock ours_cpu = &Ipopt::CpuTime, ours_sys = &Ipopt::SysTime;
  return dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv") == reinterpret_cast<void*>(ours_cpu) &&
         dlsym(RTLD_DEFAULT, "_ZN5Ipopt7SysTimeEv") == reinterpret_cast<void*>(ours_sys);
}

std::string ipopt_clock_name() {
  if (!ipopt_clock_is_fesarms()) return "ipopt";
  return t_clock.mode == IpoptClock::coarse ? "coarse" : "exact";
}

long long ipopt_clock_readings() { return t_clock.readings; }

}  // namespace fesarm

// Ipopt's user / system CPU time in seconds (IpUtils.hpp), read as above.
namespace Ipopt {
Number CpuTime() { return fesarm::read_clock().user_s; }
Number SysTime() { return fesarm::read_clock().sys_s; }
}  // namespace Ipopt
