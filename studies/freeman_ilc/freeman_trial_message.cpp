#include "studies/freeman_ilc/freeman_trial_message.h"

#include <stdexcept>
#include <string>

namespace fesarm {

namespace {
constexpr std::size_t kSampleVectors = 8;
}

std::vector<double> encode(const TrialResult& r, bool with_samples) {
  std::vector<double> d{r.rms_hand_error_mm, r.rms_thf_error_deg, with_samples ? 1.0 : 0.0};
  d.insert(d.end(), r.e_rad.data(), r.e_rad.data() + r.e_rad.size());
  if (with_samples)
    for (const Eigen::VectorXd* v :
         {&r.t_s, &r.thu, &r.thf, &r.v, &r.excitation, &r.T_beta_Nm, &r.w_Nm, &r.hand_error_mm})
      d.insert(d.end(), v->data(), v->data() + v->size());
  return d;
}

TrialResult decode_trial_result(const std::vector<double>& d, int N) {
  const auto n = static_cast<std::size_t>(N);
  if (d.size() < 3) throw std::invalid_argument("freeman trial message: too short");
  const bool with_samples = d[2] != 0.0;
  const std::size_t expected = 3 + n + (with_samples ? kSampleVectors * (n + 1) : 0);
  if (d.size() != expected)
    throw std::invalid_argument("freeman trial message: " + std::to_string(d.size()) + " values, expected " +
                                std::to_string(expected));
  TrialResult r;
  r.rms_hand_error_mm = d[0];
  r.rms_thf_error_deg = d[1];
  r.e_rad = Eigen::Map<const Eigen::VectorXd>(d.data() + 3, N);
  if (with_samples) {
    std::size_t p = 3 + n;
    for (Eigen::VectorXd* v : {&r.t_s, &r.thu, &r.thf, &r.v, &r.excitation, &r.T_beta_Nm, &r.w_Nm, &r.hand_error_mm}) {
      *v = Eigen::Map<const Eigen::VectorXd>(d.data() + p, N + 1);
      p += n + 1;
    }
  }
  return r;
}

}  // namespace fesarm
