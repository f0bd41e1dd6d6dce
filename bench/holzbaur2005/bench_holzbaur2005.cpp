// Benchmark: all 16 muscle lengths + moment arms (exact, forward-mode AD) +
// gravity torques at one posture. Target <= 50 us. Usage: bench_holzbaur2005 [repeats]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "arm_models/holzbaur2005/arm_statics.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 2000;
  fesarm::HolzbaurArmOptions o;
  o.osim_path = fesarm::holzbaur2005_default_osim_path();
  const auto arm = fesarm::HolzbaurArm::load(o);
  auto data = fesarm::make_holzbaur_data(*arm);
  Eigen::VectorXd q(5);
  q << 0.3, 0.7, -0.3, 1.1, 0.4;  // rad
  double sink = 0.0;
  std::vector<double> us, cpu_us;
  // Thread CPU time as well as wall time: on a shared machine the wall time
  // includes time the thread was descheduled.
  auto cpu_now = [] { timespec t; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); return t.tv_sec * 1e6 + t.tv_nsec * 1e-3; };
  for (int rep = 0; rep < 5; ++rep) {
    const double c0 = cpu_now();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      fesarm::compute_muscle_geometry_and_gravity(*arm, data, q);
      sink += data.length_m[0] + data.moment_arm_m(3, 1) + data.gravity_torque_Nm[1];
    }
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / n);
    cpu_us.push_back((cpu_now() - c0) / n);
  }
  std::sort(us.begin(), us.end());
  std::sort(cpu_us.begin(), cpu_us.end());
  // dR/dq (second derivatives), for reference.
  const auto t2 = std::chrono::steady_clock::now();
  for (int i = 0; i < n / 10; ++i) sink += fesarm::moment_arm_derivatives(*arm, data, q)[1](0, 1);
  const auto t3 = std::chrono::steady_clock::now();
  const double us_dr = std::chrono::duration<double, std::micro>(t3 - t2).count() / (n / 10);
  std::printf("holzbaur2005: 16 lengths + moment arms + gravity: wall median %.1f us (best %.1f), thread CPU median %.1f us (best %.1f) (%d calls x 5)\n",
              us[2], us[0], cpu_us[2], cpu_us[0], n);
  std::printf("holzbaur2005: dR/dq (16 x 5 x 5, exact second derivatives): %.1f us\n", us_dr);
  std::printf("(checksum %g)\n", sink);
  return 0;
}
