#include "pgdvio/suite/suite.hpp"

#include <filesystem>
#include <set>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/options_yaml.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;

/// Where the suite file's keys are read from, for messages and relative paths.
struct Source {
  std::string file;
  fs::path dir;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    throw InputError(file, at.IsDefined() ? yaml_line(at) : 0, what);
  }
  template <class T>
  T scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key + ": expected a single value");
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key + ": cannot read '" + n.Scalar() + "'");
    }
  }
  /// A path relative to the suite file made absolute; it must exist.
  std::string existing_path(const YAML::Node& n, const std::string& key) const {
    const fs::path p = fs::weakly_canonical(dir / scalar<std::string>(n, key));
    if (!fs::exists(p)) fail(n, key + ": " + p.string() + " does not exist");
    return p.string();
  }
  std::vector<long> seeds(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() == 0) fail(n, key + ": expected a non-empty list of seeds");
    std::vector<long> out;
    for (const YAML::Node& s : n) {
      const long v = scalar<long>(s, key);
      if (v < 0) fail(s, key + ": seeds are >= 0");
      out.push_back(v);
    }
    return out;
  }
};

void read_simulate_defaults(const Source& src, const YAML::Node& n, SimulateSpec& d) {
  require_yaml_map(n, src.file, "simulate.");
  reject_unknown_keys(n, {"duration", "width", "height", "sensors"}, src.file, "simulate.");
  if (n["duration"]) d.duration = src.scalar<double>(n["duration"], "simulate.duration");
  if (n["width"]) d.width = src.scalar<int>(n["width"], "simulate.width");
  if (n["height"]) d.height = src.scalar<int>(n["height"], "simulate.height");
  if (n["sensors"]) d.sensors = src.scalar<std::string>(n["sensors"], "simulate.sensors");
}

SequenceSpec read_sequence(const Source& src, const YAML::Node& n, const SimulateSpec& sim_defaults) {
  const std::string p = "sequences.";
  if (!n.IsMap()) src.fail(n, "sequences: each entry is a mapping with scene: or dataset:");
  reject_unknown_keys(n, {"name", "scene", "duration", "width", "height", "sensors", "dataset", "groundtruth",
                          "config", "imu_from_groundtruth", "seeds"},
                      src.file, p);
  SequenceSpec s;
  s.line = yaml_line(n);
  if (static_cast<bool>(n["scene"]) == static_cast<bool>(n["dataset"]))
    src.fail(n, "sequences: give either scene: (simulate) or dataset: (a recording)");
  s.simulated = static_cast<bool>(n["scene"]);
  if (s.simulated) {
    s.simulate = sim_defaults;
    s.simulate.scene = src.existing_path(n["scene"], p + "scene");
    if (n["duration"]) s.simulate.duration = src.scalar<double>(n["duration"], p + "duration");
    if (n["width"]) s.simulate.width = src.scalar<int>(n["width"], p + "width");
    if (n["height"]) s.simulate.height = src.scalar<int>(n["height"], p + "height");
    if (n["sensors"]) s.simulate.sensors = src.scalar<std::string>(n["sensors"], p + "sensors");
    for (const char* k : {"groundtruth", "imu_from_groundtruth"})
      if (n[k]) src.fail(n[k], p + k + ": only for dataset: sequences");
    s.name = fs::path(s.simulate.scene).stem().string();
  } else {
    s.dataset = src.existing_path(n["dataset"], p + "dataset");
    for (const char* k : {"duration", "width", "height", "sensors"})
      if (n[k]) src.fail(n[k], p + k + ": only for simulated (scene:) sequences");
    s.groundtruth = n["groundtruth"] ? src.existing_path(n["groundtruth"], p + "groundtruth")
                                     : (fs::path(s.dataset) / "groundtruth.txt").string();
    if (!fs::exists(s.groundtruth)) src.fail(n, p + "groundtruth: " + s.groundtruth + " does not exist");
    if (n["imu_from_groundtruth"])
      s.imu_from_groundtruth = src.scalar<bool>(n["imu_from_groundtruth"], p + "imu_from_groundtruth");
    s.name = fs::path(s.dataset).stem().string();
  }
  if (n["name"]) s.name = src.scalar<std::string>(n["name"], p + "name");
  if (s.name.empty() || s.name.find_first_of("/ \t|") != std::string::npos)
    src.fail(n, p + "name: '" + s.name + "' must be non-empty without '/', '|' or blanks");
  if (n["config"]) s.config = src.existing_path(n["config"], p + "config");
  if (n["seeds"]) s.seeds = src.seeds(n["seeds"], p + "seeds");
  return s;
}

void read_grid(const Source& src, const YAML::Node& n, Suite& suite) {
  if (!n.IsMap()) src.fail(n, "options: expected a mapping of dotted keys to lists of values");
  for (const auto& kv : n) {
    GridAxis axis;
    axis.key = src.scalar<std::string>(kv.first, "options");
    const std::string top = axis.key.substr(0, axis.key.find('.'));
    if (axis.key.find('.') == std::string::npos || (top != "estimator" && top != "sensors" && top != "dataset"))
      src.fail(kv.first, "options." + axis.key + ": expected a dotted key under estimator., sensors. or dataset.");
    if (axis.key == "estimator.mode") src.fail(kv.first, "options.estimator.mode: use modes: instead");
    const YAML::Node& values = kv.second;
    if (!values.IsSequence() || values.size() == 0)
      src.fail(values, "options." + axis.key + ": expected a non-empty list of values");
    for (const YAML::Node& v : values) {
      if (!v.IsScalar()) src.fail(v, "options." + axis.key + ": each value is a single value");
      axis.values.push_back(YAML::Clone(v));
    }
    suite.grid.push_back(std::move(axis));
  }
}

void read_evaluation(const Source& src, const YAML::Node& n, EvaluationSpec& e) {
  require_yaml_map(n, src.file, "evaluation.");
  reject_unknown_keys(n, {"align", "max_dt", "min_completeness", "max_drift"}, src.file, "evaluation.");
  if (n["align"]) e.align = src.scalar<std::string>(n["align"], "evaluation.align");
  if (n["max_dt"]) e.max_dt = src.scalar<double>(n["max_dt"], "evaluation.max_dt");
  if (n["min_completeness"]) e.min_completeness = src.scalar<double>(n["min_completeness"], "evaluation.min_completeness");
  if (n["max_drift"]) e.max_drift_m = src.scalar<double>(n["max_drift"], "evaluation.max_drift");
  const std::set<std::string> aligns = {"se3", "sim3", "posyaw", "origin", "none"};
  if (!aligns.count(e.align)) src.fail(n["align"], "evaluation.align: expected se3, sim3, posyaw, origin or none");
}

void read_modes(const Source& src, const YAML::Node& n, Suite& suite) {
  if (!n || !n.IsSequence() || n.size() == 0) src.fail(n, "modes: expected a non-empty list");
  for (const YAML::Node& m : n) {
    const std::string mode = src.scalar<std::string>(m, "modes");
    if (mode != "points" && mode != "mono" && mode != "planes" && mode != "full")
      src.fail(m, "modes: '" + mode + "': expected points, mono, planes or full");
    suite.modes.push_back(mode);
  }
}

void check_unique_names(const Source& src, const YAML::Node& root, const Suite& suite) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < suite.sequences.size(); ++i)
    if (!names.insert(suite.sequences[i].name).second)
      src.fail(root["sequences"][i], "sequences: name '" + suite.sequences[i].name + "' appears twice");
}

}  // namespace

Suite load_suite(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  Source src{fs::absolute(file).string(), fs::absolute(file).parent_path()};
  if (!root.IsMap()) src.fail(root, "a suite is a mapping (docs/bench.md)");
  reject_unknown_keys(root, {"name", "config", "modes", "seeds", "simulate", "options", "evaluation", "slurm",
                             "sequences"},
                      src.file, "");
  Suite suite;
  suite.file = src.file;
  suite.name = root["name"] ? src.scalar<std::string>(root["name"], "name") : fs::path(file).stem().string();
  if (root["config"]) suite.config = src.existing_path(root["config"], "config");
  read_modes(src, root["modes"], suite);
  suite.seeds = root["seeds"] ? src.seeds(root["seeds"], "seeds") : std::vector<long>{0};
  SimulateSpec sim_defaults;
  if (root["simulate"]) read_simulate_defaults(src, root["simulate"], sim_defaults);
  if (root["options"]) read_grid(src, root["options"], suite);
  if (root["evaluation"]) read_evaluation(src, root["evaluation"], suite.evaluation);
  if (const YAML::Node sl = root["slurm"]) {
    require_yaml_map(sl, src.file, "slurm.");
    reject_unknown_keys(sl, {"sbatch"}, src.file, "slurm.");
    if (sl["sbatch"]) {
      if (!sl["sbatch"].IsSequence()) src.fail(sl["sbatch"], "slurm.sbatch: expected a list of sbatch options");
      for (const YAML::Node& o : sl["sbatch"]) suite.sbatch_options.push_back(src.scalar<std::string>(o, "slurm.sbatch"));
    }
  }
  const YAML::Node seqs = root["sequences"];
  if (!seqs || !seqs.IsSequence() || seqs.size() == 0) src.fail(root, "sequences: expected a non-empty list");
  for (const YAML::Node& s : seqs) suite.sequences.push_back(read_sequence(src, s, sim_defaults));
  check_unique_names(src, root, suite);
  return suite;
}

}  // namespace pgdvio::suite
