// Benchmark: all 16 muscle lengths + moment arms (exact, forward-mode AD) +
// gravity torques at one posture. Target <= 50 us. Usage: bench_holzbaur2005 [repeats]
#include <algorithm>
#include <chrono>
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
  std::vector<double> us;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      fesarm::compute_muscle_geometry(*arm, data, q);
      const auto g = fesarm::gravity_torque_Nm(*arm, data, q);
      sink += data.length_m[0] + data.moment_arm_m(3, 1) + g[1];
    }
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / n);
  }
  std::sort(us.begin(), us.end());
  // dR/dq (second derivatives), for reference.
  const auto t2 = std::chrono::steady_clock::now();
  for (int i = 0; i < n / 10; ++i) sink += fesarm::moment_arm_derivatives(*arm, data, q)[1](0, 1);
  const auto t3 = std::chrono::steady_clock::now();
  const double us_dr = std::chrono::duration<double, std::micro>(t3 - t2).count() / (n / 10);
  std::printf("holzbaur2005: 16 lengths + moment arms + gravity: median %.1f us, best %.1f us (%d calls x 5)\n",
              us[2], us[0], n);
  std::printf("holzbaur2005: dR/dq (16 x 5 x 5, exact second derivatives): %.1f us\n", us_dr);
  std::printf("(checksum %g)\n", sink);
  return 0;
}
