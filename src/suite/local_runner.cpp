#include "pgdvio/suite/local_runner.hpp"

#include <fmt/format.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <set>
#include <thread>

#include "pgdvio/suite/progress_bar.hpp"
#include "pgdvio/suite/run_task.hpp"
#include "pgdvio/suite/sequence_cache.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;

/// Calls work(i) for i in [0, n) on `jobs` threads while the calling thread redraws `bar`.
void parallel_for(std::size_t n, int jobs, ProgressBar& bar, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0}, finished{0};
  std::vector<std::thread> pool;
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, jobs)), n);
  for (std::size_t t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < n;) {
        work(i);
        ++finished;
      }
    });
  while (finished < n) {
    bar.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : pool) t.join();
  bar.close();
}

/// The sequences that unfinished runs need and the cache does not hold yet.
void prepare_missing(const Plan& plan, const std::vector<std::size_t>& todo, int jobs, bool tty) {
  // Rows that differ only in their configuration share a sequence (the same cache folder).
  std::set<std::string> seen;
  std::vector<std::size_t> seqs;
  for (const std::size_t r : todo) {
    const SequenceInstance& q = plan.sequences[plan.runs[r].sequence];
    if (!sequence_ready(q) && seen.insert(q.dataset).second) seqs.push_back(plan.runs[r].sequence);
  }
  if (seqs.empty()) return;
  const fs::path logs = fs::path(plan.out) / "logs";
  fs::create_directories(logs);
  ProgressBar bar("sequences", seqs.size(), tty);
  parallel_for(seqs.size(), jobs, bar, [&](std::size_t i) {
    const SequenceInstance& q = plan.sequences[seqs[i]];
    const std::string name = fmt::format("{}/s{}", q.row, q.seed);
    try {
      const SequenceInfo info = prepare_sequence(plan, q, logs / fmt::format("make-{}-s{}.log", q.row, q.seed));
      bar.finish_item(1.0, double(seqs.size()), false, fmt::format("{}: made, {:.1f} m", name, info.length_m));
    } catch (const std::exception& e) {
      // The run tasks retry and record the error in their results.
      bar.finish_item(1.0, double(seqs.size()), true, fmt::format("{}: could not be made: {}", name, e.what()));
    }
  });
}

std::string run_note(const RunSpec& run, const nlohmann::json& res) {
  const std::string status = res["status"];
  if (status != "ok") return fmt::format("{}: {}: {}", run.id, status, res["reason"].get<std::string>());
  return fmt::format("{}: ATE {:.4f} m ({:.1f} s)", run.id, res["ate"]["rmse_m"].get<double>(),
                     res["wall_s"].get<double>());
}

}  // namespace

LocalRunCounts run_local(const Plan& plan, int jobs, bool tty) {
  LocalRunCounts counts;
  counts.runs = plan.runs.size();
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (finished_result(plan.runs[i])) {
      ++counts.skipped;
    } else {
      todo.push_back(i);
    }
  }
  if (counts.skipped > 0)
    std::fprintf(stderr, "%zu of %zu runs finished before: kept\n", counts.skipped, counts.runs);
  if (todo.empty()) return counts;
  prepare_missing(plan, todo, jobs, tty);
  // A run's share of the work is its sequence's duration: the ETA weighs long sequences so.
  std::vector<double> weight(todo.size(), 1.0);
  double total = 0.0;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const SequenceInstance& q = plan.sequences[plan.runs[todo[i]].sequence];
    try {
      if (sequence_ready(q)) weight[i] = std::max(1.0, measure_groundtruth(q.groundtruth).duration_s);
    } catch (const std::exception&) {
    }
    total += weight[i];
  }
  std::atomic<std::size_t> failed{0};
  ProgressBar bar("runs", todo.size(), tty);
  parallel_for(todo.size(), jobs, bar, [&](std::size_t i) {
    const nlohmann::json res = execute_run(plan, todo[i]);
    const bool bad = res["status"] != "ok" && res["status"] != "interrupted";
    if (bad) ++failed;
    bar.finish_item(weight[i], total, bad, run_note(plan.runs[todo[i]], res));
  });
  counts.done = todo.size();
  counts.failed = failed;
  return counts;
}

}  // namespace pgdvio::suite
