#pragma once
// Job arrays for Liao's stability map (issue 27, docs/cluster.md):
// `fesarm_liao --shard I/N` computes the map points i with i % N == I (over
// the MPI ranks, if started by mpirun) into DIR/map_shard.txt, every double
// exactly; `fesarm_liao --merge DIR...` runs the study taking the map from
// the shards, so map.csv equals a single run's.
#include <memory>
#include <string>
#include <vector>

#include "engine/config_reader.h"
#include "optimisation/batch_evaluator.h"
#include "studies/liao/liao_study.h"
#include "studies/shard_option.h"

namespace fesarm {

// The map's points in the study's order: {x_m, y_m, z_m, force_N} each.
std::vector<JobInput> liao_map_inputs(const LiaoStudyConfig& cfg);

// What the map points depend on: the config without [output] and
// map.threads (a shard and its merge must agree on it).
std::string liao_map_problem_text(const Config& config);

// Computes this shard's points with `points` and writes map_shard.txt,
// problem.toml and shard_done.txt into dir. Returns the number of points.
std::size_t run_liao_map_shard(const LiaoStudyConfig& cfg, const ShardOption& shard, BatchEvaluator& points,
                               const std::string& dir, const std::string& problem_text);

// The map of finished shard folders, as an evaluator of the map's points
// (run_liao_study's map_points): checks each folder (problem, finished),
// that every point comes from exactly one shard and equals the config's.
// Throws BadInput naming the folder.
std::unique_ptr<BatchEvaluator> merged_liao_map(const LiaoStudyConfig& cfg, const std::vector<std::string>& dirs,
                                                const std::string& problem_text);

}  // namespace fesarm
