#pragma once
// Random variates from std::mt19937_64 computed here, not with <random>'s
// distributions: those are implementation-defined (results could differ
// between standard libraries) and std::normal_distribution caches a value,
// which would be hidden state outside a checkpoint. With these functions the
// generator's own state (written with its stream operators) is the whole
// random state of an optimiser.
#include <cstdint>
#include <random>
#include <string>

namespace fesarm {

using Rng = std::mt19937_64;

// U[0, 1) with 53 random bits.
double uniform01(Rng& rng);
// U[-1, 1), 2 U[0,1) - 1 (the "RANMAR()*2 - 1" of Goffe's SIMANN).
double uniform_pm1(Rng& rng);
// N(0, 1) by Box-Muller (one variate per two uniforms, nothing cached).
double standard_normal(Rng& rng);

// The generator state as text (the standard's operator<<, classic locale)
// and back; rng_from_text throws std::invalid_argument on malformed text.
std::string rng_to_text(const Rng& rng);
Rng rng_from_text(const std::string& text);

}  // namespace fesarm
