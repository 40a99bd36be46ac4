#pragma once
// One run of a plan, the unit of work both locally and as a Slurm array task: make the sequence
// if the cache lacks it, `pgdvio run` it in a child process, evaluate the trajectory and write
// RUN/result.json last. A run folder without result.json is unfinished and is redone.
#include <cstddef>
#include <nlohmann/json.hpp>

#include "pgdvio/suite/plan.hpp"

namespace pgdvio::suite {

/// Runs plan.runs[index] from scratch (its folder is emptied first) and returns the result that
/// was written: status "ok", "failed" (the run crashed, or failed by judge_run) or "error" (its
/// sequence could not be made). Never throws for a failing run. A run stopped from outside
/// (SIGINT, SIGTERM, SIGHUP) returns status "interrupted" and writes no result.json.
nlohmann::json execute_run(const Plan& plan, std::size_t index);

/// RUN/result.json when it exists and matches the run's fingerprint (a finished run to keep).
std::optional<nlohmann::json> finished_result(const RunSpec& run);

}  // namespace pgdvio::suite
