#pragma once
// `fesarm jagodnik2010`'s config as a scripted study (studies/study/,
// docs/study.md "The shipped study"): the planar arm and its 12 training
// tasks, eq. (4) as the cost {error_deg: 1, effort_N: W}, one controller per
// structure ("2", "16", "24": layouts jagodnik2010_S, gains in ±gain_bound,
// started from initial_kp_kd or, with study.warm_start, from the richest
// smaller structure optimised before it), the Discussion's extra runs as
// controllers of their own ("p_only", "pid" warm-started from "2",
// "low_weight" with W = figures.low_weight_per_N; CMA-ES, seed 1,
// figures.extra_run_evaluations) and the Table 4 tests as perturbed arms on
// the random evaluation tasks. Every rank of an MPI job builds the same one.
#include <string>
#include <vector>

#include "studies/jagodnik2010/study.h"
#include "studies/study/study_config.h"

namespace fesarm {

// The names the extra runs have as controllers (and in their checkpoint names).
inline const std::vector<std::string> kJagodnikExtraRuns{"p_only", "pid", "low_weight"};

StudyConfig jagodnik2010_as_study(const Jagodnik2010StudyConfig& config, const MuscleRegistry& registry);
// read_jagodnik2010_study_config, then the translation (the ranks' reader).
StudyConfig read_jagodnik2010_as_study(const Config& config, const MuscleRegistry& registry);

// The Table 4 test as a perturbation of the generic study's arm.
ArmPerturbation table4_perturbation(const Jagodnik2010StudyConfig& config, const std::string& test);

}  // namespace fesarm
