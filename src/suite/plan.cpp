#include "pgdvio/suite/plan.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "pgdvio/core/error.hpp"
#include "pgdvio/suite/content_hash.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string number_text(double v) { return fmt::format("{}", v); }

/// A simulated row at one seed: `pgdvio simulate` with the suite's settings. The key hashes the
/// scene file's content, not its path, so an edited scene is simulated again.
SequenceInstance simulated_instance(const SequenceSpec& s, long seed, const fs::path& cache) {
  SequenceInstance q;
  q.row = s.name;
  q.seed = seed;
  q.kind = "simulate";
  const SimulateSpec& sim = s.simulate;
  q.make_args = {"simulate", "--scene", sim.scene, "--seed", std::to_string(seed)};
  if (sim.duration > 0) q.make_args.insert(q.make_args.end(), {"--duration", number_text(sim.duration)});
  if (sim.width > 0) q.make_args.insert(q.make_args.end(), {"--width", std::to_string(sim.width)});
  if (sim.height > 0) q.make_args.insert(q.make_args.end(), {"--height", std::to_string(sim.height)});
  if (!sim.sensors.empty()) q.make_args.insert(q.make_args.end(), {"--sensors", sim.sensors});
  const json k = {{"kind", q.kind}, {"scene_content_hash", ContentHash().file(sim.scene).hex()},
                  {"seed", seed},   {"duration", sim.duration},
                  {"width", sim.width}, {"height", sim.height}, {"sensors", sim.sensors}};
  q.key_text = k.dump();
  q.key = ContentHash().field(q.key_text).hex();
  // Named by the scene, not the row: rows that differ only in their configuration share it.
  q.dataset = (cache / fmt::format("{}-s{}-{}", fs::path(sim.scene).stem().string(), seed, q.key)).string();
  q.groundtruth = q.dataset + "/groundtruth.txt";
  return q;
}

/// A recording; with imu_from_groundtruth, a folder of links to it plus an IMU made per seed.
SequenceInstance recorded_instance(const SequenceSpec& s, long seed, const fs::path& cache) {
  SequenceInstance q;
  q.row = s.name;
  q.seed = seed;
  q.groundtruth = s.groundtruth;
  if (!s.imu_from_groundtruth) {
    q.kind = "recording";
    q.dataset = s.dataset;
    q.key = ContentHash().field(s.dataset).file(s.groundtruth).hex();
    q.key_text = json{{"kind", q.kind}, {"dataset", s.dataset}}.dump();
    return q;
  }
  q.kind = "imu_from_groundtruth";
  q.source = s.dataset;
  q.make_args = {"simulate-imu", "--trajectory", s.groundtruth, "--seed", std::to_string(seed)};
  const json k = {{"kind", q.kind}, {"dataset", s.dataset},
                  {"groundtruth_content_hash", ContentHash().file(s.groundtruth).hex()}, {"seed", seed}};
  q.key_text = k.dump();
  q.key = ContentHash().field(q.key_text).hex();
  q.dataset = (cache / fmt::format("{}-s{}-{}", s.name, seed, q.key)).string();
  return q;
}

/// Seeds of a row: its own, else the suite's; a plain recording runs once (its input, and so
/// the deterministic filter's output, is the same for every seed).
std::vector<long> seeds_of(const Suite& suite, const SequenceSpec& s) {
  if (!s.simulated && !s.imu_from_groundtruth) return {0};
  return s.seeds.empty() ? suite.seeds : s.seeds;
}

json variant_json(const Variant& v) {
  json values = json::array();
  for (const auto& [key, value] : v.values) values.push_back({{"key", key}, {"value", value}});
  return values;
}

}  // namespace

Plan make_plan(const Suite& suite, const PlanPaths& paths) {
  Plan plan;
  plan.suite_name = suite.name;
  plan.suite_file = suite.file;
  plan.pgdvio = fs::absolute(paths.pgdvio).string();
  plan.out = fs::absolute(paths.out).lexically_normal().string();
  plan.cache = (paths.cache.empty() ? fs::path(plan.out) / "sequences" : fs::absolute(paths.cache)).lexically_normal().string();
  plan.modes = suite.modes;
  plan.variants = expand_grid(suite.grid);
  plan.evaluation = suite.evaluation;
  plan.sbatch_options = suite.sbatch_options;
  const EvaluationSpec& e = suite.evaluation;
  const std::string eval_text = fmt::format("{} {} {} {}", e.align, e.max_dt, e.min_completeness, e.max_drift_m);
  for (std::size_t r = 0; r < suite.sequences.size(); ++r) {
    const SequenceSpec& s = suite.sequences[r];
    plan.rows.push_back(s.name);
    const std::string base = s.config.empty() ? suite.config : s.config;
    std::vector<std::string> configs, texts;
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      const fs::path cfg = fs::path(plan.out) / "configs" / fmt::format("{}-v{}.yaml", s.name, v);
      texts.push_back(write_variant_config(base, plan.variants[v], cfg));
      configs.push_back(cfg.string());
    }
    for (const long seed : seeds_of(suite, s)) {
      plan.sequences.push_back(s.simulated ? simulated_instance(s, seed, plan.cache)
                                           : recorded_instance(s, seed, plan.cache));
      const SequenceInstance& q = plan.sequences.back();
      for (const std::string& mode : suite.modes)
        for (std::size_t v = 0; v < plan.variants.size(); ++v) {
          RunSpec run;
          run.sequence = plan.sequences.size() - 1;
          run.row = r;
          run.mode = mode;
          run.variant = v;
          run.seed = seed;
          run.config = configs[v];
          const std::string col = plan.variants.size() > 1 ? fmt::format("{}-v{}", mode, v) : mode;
          run.id = fmt::format("{}/{}/s{}", s.name, col, seed);
          run.dir = (fs::path(plan.out) / "runs" / run.id).string();
          run.fingerprint = ContentHash().field(q.key).field(texts[v]).field(mode).field(eval_text).hex();
          plan.runs.push_back(std::move(run));
        }
    }
  }
  return plan;
}

void write_plan(const Plan& p) {
  json j;
  j["suite"] = {{"name", p.suite_name}, {"file", p.suite_file}};
  j["pgdvio"] = p.pgdvio;
  j["out"] = p.out;
  j["cache"] = p.cache;
  j["rows"] = p.rows;
  j["modes"] = p.modes;
  j["variants"] = json::array();
  for (const Variant& v : p.variants) j["variants"].push_back(variant_json(v));
  const EvaluationSpec& e = p.evaluation;
  j["evaluation"] = {{"align", e.align}, {"max_dt", e.max_dt}, {"min_completeness", e.min_completeness},
                     {"max_drift_m", e.max_drift_m}};
  j["sbatch_options"] = p.sbatch_options;
  for (const SequenceInstance& q : p.sequences)
    j["sequences"].push_back({{"row", q.row}, {"seed", q.seed}, {"kind", q.kind}, {"make_args", q.make_args},
                              {"key", q.key}, {"key_text", q.key_text}, {"source", q.source},
                              {"dataset", q.dataset}, {"groundtruth", q.groundtruth}});
  for (const RunSpec& r : p.runs)
    j["runs"].push_back({{"id", r.id}, {"sequence", r.sequence}, {"row", r.row}, {"mode", r.mode},
                         {"variant", r.variant}, {"seed", r.seed}, {"config", r.config}, {"dir", r.dir},
                         {"fingerprint", r.fingerprint}});
  const fs::path file = fs::path(p.out) / "plan.json";
  fs::create_directories(p.out);
  const fs::path tmp = file.string() + fmt::format(".tmp{}", static_cast<long>(::getpid()));
  std::ofstream(tmp) << j.dump(1) << "\n";
  fs::rename(tmp, file);
}

Plan read_plan(const fs::path& dir) {
  const fs::path file = dir / "plan.json";
  if (!fs::exists(file)) throw InputError(file.string(), 0, "no plan here: not a pgdvio bench output folder");
  Plan p;
  try {
    const json j = json::parse(read_file_text(file));
    p.suite_name = j["suite"]["name"];
    p.suite_file = j["suite"]["file"];
    p.pgdvio = j["pgdvio"];
    p.out = j["out"];
    p.cache = j["cache"];
    p.rows = j["rows"].get<std::vector<std::string>>();
    p.modes = j["modes"].get<std::vector<std::string>>();
    for (const json& v : j["variants"]) {
      Variant var;
      for (const json& kv : v) var.values.emplace_back(kv["key"], kv["value"]);
      p.variants.push_back(var);
    }
    const json& e = j["evaluation"];
    p.evaluation = {e["align"], e["max_dt"], e["min_completeness"], e["max_drift_m"]};
    p.sbatch_options = j["sbatch_options"].get<std::vector<std::string>>();
    for (const json& q : j["sequences"])
      p.sequences.push_back({q["row"], q["seed"], q["kind"], q["make_args"].get<std::vector<std::string>>(),
                             q["key"], q["key_text"], q["source"], q["dataset"], q["groundtruth"]});
    for (const json& r : j["runs"])
      p.runs.push_back({r["id"], r["sequence"], r["row"], r["mode"], r["variant"], r["seed"], r["config"], r["dir"],
                        r["fingerprint"]});
  } catch (const json::exception& ex) {
    throw InputError(file.string(), 0, std::string("malformed plan: ") + ex.what());
  }
  return p;
}

}  // namespace pgdvio::suite
