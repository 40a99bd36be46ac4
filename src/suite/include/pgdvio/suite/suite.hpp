#pragma once
// A benchmark suite file (docs/bench.md): sequences (simulated, or recorded folders and bags) ×
// modes × seeds × an option grid, and how a run is judged. Parsing only; plan.hpp expands it.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace pgdvio::suite {

/// How to render a sequence with `pgdvio simulate` (its options, docs/scene-format.md).
struct SimulateSpec {
  std::string scene;       ///< scene file, absolute
  double duration = -1.0;  ///< s; <= 0 = the whole trajectory
  int width = 0;           ///< image width, pixels (0 = the scene's)
  int height = 0;          ///< image height, pixels (0 = the scene's)
  std::string sensors;     ///< sensor preset ("" = the scene's)
};

/// One row of the table: a simulated scene or a recording.
struct SequenceSpec {
  std::string name;
  bool simulated = false;
  SimulateSpec simulate;    ///< when simulated
  std::string dataset;      ///< recording: folder or .bag, absolute
  std::string groundtruth;  ///< TUM/EuRoC file, absolute ("" = <dataset>/groundtruth.txt)
  std::string config;       ///< run configuration, absolute ("" = the suite's)
  /// Recording without an IMU (the TUM fixture): make imu.txt from the ground truth with
  /// `pgdvio simulate-imu --seed S`, one sequence per seed.
  bool imu_from_groundtruth = false;
  std::vector<long> seeds;  ///< overrides the suite's seeds ("" = the suite's)
  long line = 0;            ///< line in the suite file, for messages
};

/// One option of the grid: a dotted configuration key and the values it takes.
struct GridAxis {
  std::string key;                 ///< e.g. "estimator.planes.sigma_floor"
  std::vector<YAML::Node> values;  ///< scalars, as written
};

/// How a run is judged; the failure rule is the paper's (Sec. V-A, Table I): a run fails when
/// its trajectory covers under half of the sequence or it drifts more than 10 m.
struct EvaluationSpec {
  std::string align = "se3";      ///< trajectory alignment before the ATE (pgdvio eval --align)
  double max_dt = 0.01;           ///< largest stamp difference of an associated pair, s
  double min_completeness = 0.5;  ///< share of the sequence's time span the estimate must cover
  double max_drift_m = 10.0;      ///< largest position error after alignment allowed, m
};

struct Suite {
  std::string name;
  std::string file;                    ///< the suite file, absolute
  std::vector<std::string> modes;      ///< estimator modes, the table's columns
  std::vector<long> seeds;             ///< seeds per sequence
  std::string config;                  ///< default run configuration, absolute ("" = built-in)
  std::vector<SequenceSpec> sequences; ///< the table's rows
  std::vector<GridAxis> grid;          ///< option grid; its cross product gives the variants
  EvaluationSpec evaluation;
  std::vector<std::string> sbatch_options;  ///< extra `#SBATCH` lines (e.g. "--time=00:30:00")
};

/// Reads and checks a suite file. Relative paths are relative to the suite file. Unknown keys,
/// wrong types, unknown modes, empty lists, duplicate names and missing files are InputErrors
/// with FILE:LINE.
Suite load_suite(const std::string& file);

}  // namespace pgdvio::suite
