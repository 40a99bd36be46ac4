#pragma once
// A suite expanded into what is to be done: the sequences to make (or read), and one run per
// sequence × mode × variant × seed, each with its own folder. The plan is written to
// OUT/plan.json so that a run task (locally or on a Slurm node) and `bench --collect` need
// nothing but the output folder.
#include <filesystem>
#include <string>
#include <vector>

#include "pgdvio/suite/option_grid.hpp"
#include "pgdvio/suite/suite.hpp"

namespace pgdvio::suite {

/// One sequence a run reads: a row of the table at one seed.
struct SequenceInstance {
  std::string row;   ///< the row (sequence name)
  long seed = 0;     ///< simulation / IMU seed (0 for a plain recording, which runs once)
  /// "simulate" (pgdvio simulate), "imu_from_groundtruth" (a folder of links + pgdvio
  /// simulate-imu) or "recording" (read as it is).
  std::string kind;
  /// pgdvio arguments that make it (without --out); empty for a recording.
  std::vector<std::string> make_args;
  std::string key;       ///< content hash of the inputs: the cache key
  std::string key_text;  ///< what was hashed; kept in the cache entry and compared on reuse
  std::string source;    ///< imu_from_groundtruth: the recording whose files are linked
  std::string dataset;   ///< what `pgdvio run --dataset` reads
  std::string groundtruth;
};

struct RunSpec {
  std::string id;            ///< "office/planes/s1", with "-v2" after the mode in a grid
  std::size_t sequence = 0;  ///< index into Plan::sequences
  std::size_t row = 0;       ///< index into Plan::rows
  std::string mode;
  std::size_t variant = 0;   ///< index into Plan::variants
  long seed = 0;
  std::string config;        ///< the run's configuration file, absolute
  std::string dir;           ///< the run's folder, absolute
  /// Hash of everything the result depends on (sequence key, configuration, mode, evaluation):
  /// a finished run is reused on resume only when it matches.
  std::string fingerprint;
};

struct Plan {
  std::string suite_name;
  std::string suite_file;
  std::string pgdvio;  ///< the binary that runs the tasks, absolute
  std::string out;     ///< output folder, absolute
  std::string cache;   ///< sequence cache folder, absolute
  std::vector<std::string> rows;
  std::vector<std::string> modes;
  std::vector<Variant> variants;
  EvaluationSpec evaluation;
  std::vector<std::string> sbatch_options;
  std::vector<SequenceInstance> sequences;
  std::vector<RunSpec> runs;
};

struct PlanPaths {
  std::filesystem::path out;     ///< output folder
  std::filesystem::path cache;   ///< sequence cache ("" = OUT/sequences)
  std::filesystem::path pgdvio;  ///< the pgdvio binary
};

/// Expands the suite and writes each run configuration under OUT/configs (validated: a bad
/// option key fails here).
Plan make_plan(const Suite& suite, const PlanPaths& paths);

/// OUT/plan.json, written whole to a temporary file and renamed.
void write_plan(const Plan& plan);
/// Reads DIR/plan.json; InputError when absent or malformed.
Plan read_plan(const std::filesystem::path& dir);

}  // namespace pgdvio::suite
