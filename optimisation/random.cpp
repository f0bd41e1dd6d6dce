#include "optimisation/random.h"

#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace fesarm {

double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double uniform_pm1(Rng& rng) { return 2.0 * uniform01(rng) - 1.0; }

double standard_normal(Rng& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: log is finite
  const double u2 = uniform01(rng);
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

std::string rng_to_text(const Rng& rng) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << rng;
  return out.str();
}

Rng rng_from_text(const std::string& text) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  Rng rng;
  in >> rng;
  if (in.fail()) throw std::invalid_argument("malformed mt19937_64 state");
  in >> std::ws;
  if (!in.eof()) throw std::invalid_argument("trailing characters after mt19937_64 state");
  return rng;
}

}  // namespace fesarm
