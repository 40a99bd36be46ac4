#include "pgdvio/suite/run_task.hpp"

#include <unistd.h>

#include <csignal>

#include <chrono>
#include <fstream>

#include "pgdvio/core/error.hpp"
#include "pgdvio/eval/trajectory_eval.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/suite/child_process.hpp"
#include "pgdvio/suite/content_hash.hpp"
#include "pgdvio/suite/run_verdict.hpp"
#include "pgdvio/suite/sequence_cache.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string host_name() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

json base_result(const Plan& plan, const RunSpec& run) {
  return {{"id", run.id},         {"row", plan.rows[run.row]}, {"mode", run.mode}, {"variant", run.variant},
          {"seed", run.seed},     {"fingerprint", run.fingerprint}, {"host", host_name()},
          {"status", "ok"},       {"reason", ""}};
}

/// The trajectory against the ground truth, and the timings from summary.json.
void evaluate_into(const Plan& plan, const RunSpec& run, const SequenceInstance& seq, json& res) {
  const json summary = json::parse(read_file_text(fs::path(run.dir) / "summary.json"));
  const json& total = summary["timings_ms"]["total"];
  res["timing"] = {{"mean_ms", total["mean"]}, {"p99_ms", total["p99"]},
                   {"real_time_factor", summary["real_time_factor"]}, {"frames", summary["frames"]}};
  TrajectoryReadOptions gt_read;
  gt_read.keep_first_duplicate = true;
  const Trajectory gt = read_trajectory(seq.groundtruth, gt_read);
  const Trajectory est = read_trajectory(fs::path(run.dir) / "trajectory.tum");
  TrajectoryEvalOptions opt;
  opt.align = plan.evaluation.align;
  opt.max_dt = plan.evaluation.max_dt;
  const TrajectoryEvalOutcome out = evaluate_trajectory(gt, est, opt);
  if (!out.result) {
    res["status"] = "failed";
    res["reason"] = "no evaluation: " + out.failure;
    return;
  }
  const TrajectoryEvalResult& r = *out.result;
  const double data_s = summary["data_duration_s"];
  TrajectoryFacts facts;
  facts.rmse_m = r.translation.rmse;
  facts.max_error_m = r.translation.max;
  facts.completeness = data_s > 0 ? ns_to_seconds(est.stamps.back() - est.stamps.front()) / data_s : 0.0;
  res["ate"] = {{"rmse_m", r.translation.rmse}, {"max_m", r.translation.max}, {"mean_m", r.translation.mean},
                {"rotation_rmse_deg", r.rotation_deg.rmse}, {"pairs", r.pairs}};
  res["completeness"] = facts.completeness;
  res["poses"] = est.size();
  const RunVerdict v = judge_run(plan.evaluation, facts);
  if (v.failed) {
    res["status"] = "failed";
    res["reason"] = v.reason;
  }
}

void write_result(const RunSpec& run, const json& res) {
  const fs::path file = fs::path(run.dir) / "result.json";
  const fs::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  std::ofstream(tmp) << res.dump(1) << "\n";
  fs::rename(tmp, file);
}

}  // namespace

std::optional<json> finished_result(const RunSpec& run) {
  const fs::path file = fs::path(run.dir) / "result.json";
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  try {
    json j = json::parse(read_file_text(file));
    if (j.value("fingerprint", "") != run.fingerprint) return std::nullopt;
    return j;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

json execute_run(const Plan& plan, std::size_t index) {
  const RunSpec& run = plan.runs.at(index);
  const SequenceInstance& seq = plan.sequences.at(run.sequence);
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::remove_all(run.dir, ec);
  fs::create_directories(run.dir);
  json res = base_result(plan, run);
  try {
    const SequenceInfo info = prepare_sequence(plan, seq, fs::path(run.dir) / "sequence.log");
    res["length_m"] = info.length_m;
    res["sequence_duration_s"] = info.duration_s;
  } catch (const std::exception& e) {
    res["status"] = "error";
    res["reason"] = std::string("sequence: ") + e.what();
  }
  if (res["status"] == "ok") {
    const fs::path log = fs::path(run.dir) / "run.log";
    const ChildResult c = run_child({plan.pgdvio, "run", "--quiet", "--dataset", seq.dataset, "--config", run.config,
                                     "--mode", run.mode, "--out", run.dir},
                                    log);
    res["exit_code"] = c.exit_code;
    if (c.signal == SIGINT || c.signal == SIGTERM || c.signal == SIGHUP) {
      // Stopped from outside (Ctrl-C, kill, a Slurm time limit): not a result; redone on resume.
      res["status"] = "interrupted";
      res["reason"] = "run ended with " + c.describe();
      return res;
    }
    if (!c.ok()) {
      res["status"] = "failed";
      res["reason"] = "run ended with " + c.describe() + ": " + last_line(log);
    } else {
      try {
        evaluate_into(plan, run, seq, res);
      } catch (const std::exception& e) {
        res["status"] = "failed";
        res["reason"] = std::string("evaluation: ") + e.what();
      }
    }
  }
  res["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_result(run, res);
  return res;
}

}  // namespace pgdvio::suite
