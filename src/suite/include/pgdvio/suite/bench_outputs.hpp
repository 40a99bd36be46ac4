#pragma once
// The files a bench leaves in its output folder once runs are done (locally or on Slurm):
// results.json, tables.md (accuracy, timing, failures), ate.png and ate.svg.
#include "pgdvio/suite/plan.hpp"
#include "pgdvio/suite/results.hpp"

namespace pgdvio::suite {

/// Collects the runs' results and writes the files into plan.out; returns the results.
Results write_bench_outputs(const Plan& plan);

}  // namespace pgdvio::suite
