// `pgdvio bench`: a suite of sequences × modes × seeds (× an option grid) run locally with N
// jobs, or written as Slurm job arrays; then results.json, tables.md and the ATE plot
// (docs/bench.md). The work lives in pgdvio_suite; this file parses and dispatches.
//
// Runs are child processes of this very binary (`pgdvio run`, `pgdvio simulate`): an assert or a
// crash ends one run, not the bench; PLplot and OpenCV keep process-wide state that parallel runs
// would share; each run gets its own log; and a Slurm task executes the identical command line.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "command.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/suite/bench_outputs.hpp"
#include "pgdvio/suite/local_runner.hpp"
#include "pgdvio/suite/plan.hpp"
#include "pgdvio/suite/run_task.hpp"
#include "pgdvio/suite/sequence_cache.hpp"
#include "pgdvio/suite/slurm_script.hpp"
#include "pgdvio/suite/tables.hpp"

namespace pgdvio::app {
namespace {

namespace fs = std::filesystem;
using namespace pgdvio::suite;

struct BenchArgs {
  std::string suite, out, cache, slurm, collect, plan;
  int jobs = 0;
  bool submit = false;
  long run_task = -1, make_sequence = -1;
};

fs::path own_binary() { return fs::read_symlink("/proc/self/exe"); }

/// A bench writes only into an empty folder or one holding an earlier bench (resumed).
void check_out_folder(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw InputError(out.string(), 0, "exists and is not a folder");
  if (!fs::is_empty(out, ec) && !fs::exists(out / "plan.json", ec))
    throw InputError(out.string(), 0, "folder is not empty and holds no earlier bench (plan.json)");
}

Plan plan_from_suite(const BenchArgs& a, const std::string& out) {
  check_out_folder(out);
  const Suite suite = load_suite(a.suite);
  Plan plan = make_plan(suite, {out, a.cache, own_binary()});
  write_plan(plan);
  return plan;
}

int print_outputs(const Plan& plan) {
  const Results r = write_bench_outputs(plan);
  std::cout << accuracy_table(r) << "\n";
  std::cerr << "wrote " << plan.out << "/{results.json,tables.md,ate.png,ate.svg}\n";
  return 0;
}

int run_local_bench(const BenchArgs& a) {
  const Plan plan = plan_from_suite(a, a.out);
  const int jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  const LocalRunCounts c = run_local(plan, jobs, isatty(STDERR_FILENO));
  std::cerr << c.runs << " runs: " << c.skipped << " kept from before, " << c.done << " run now, " << c.failed
            << " of them failed\n";
  return print_outputs(plan);
}

int write_slurm(const BenchArgs& a) {
  const Plan plan = plan_from_suite(a, a.slurm);
  const SlurmScripts s = write_slurm_scripts(plan);
  std::cerr << "wrote " << s.run_script.string() << " (" << s.run_tasks << " run tasks)";
  if (s.make_tasks > 0) std::cerr << " and " << s.make_script.string() << " (" << s.make_tasks << " sequences)";
  std::cerr << "\n";
  if (!a.submit) {
    std::cerr << "submit with " << s.submit_script.string() << ", then: pgdvio bench --collect " << plan.out << "\n";
    return 0;
  }
  for (const std::string& id : submit_slurm(plan, s)) std::cout << id << "\n";
  std::cerr << "submitted; when the jobs are done: pgdvio bench --collect " << plan.out << "\n";
  return 0;
}

/// One Slurm array task (or a manual one): a run, kept when already finished.
int run_one_task(const BenchArgs& a) {
  const Plan plan = read_plan(a.plan);
  if (a.run_task >= static_cast<long>(plan.runs.size()))
    throw InputError("--run-task " + std::to_string(a.run_task) + ": the plan has " +
                     std::to_string(plan.runs.size()) + " runs");
  const RunSpec& run = plan.runs[static_cast<std::size_t>(a.run_task)];
  if (finished_result(run)) {
    std::cerr << run.id << ": finished before, kept\n";
    return 0;
  }
  const nlohmann::json res = execute_run(plan, static_cast<std::size_t>(a.run_task));
  std::cerr << run.id << ": " << res["status"].get<std::string>() << " " << res["reason"].get<std::string>() << "\n";
  return res["status"] == "interrupted" ? 1 : 0;  // a failed run is a result, not a failed task
}

int make_one_sequence(const BenchArgs& a) {
  const Plan plan = read_plan(a.plan);
  const std::vector<std::size_t> todo = sequences_to_make(plan);
  if (a.make_sequence >= static_cast<long>(todo.size()))
    throw InputError("--make-sequence " + std::to_string(a.make_sequence) + ": the plan makes " +
                     std::to_string(todo.size()) + " sequences");
  const SequenceInstance& q = plan.sequences[todo[static_cast<std::size_t>(a.make_sequence)]];
  const fs::path log = fs::path(plan.out) / "logs" / (q.row + "-s" + std::to_string(q.seed) + ".log");
  fs::create_directories(log.parent_path());
  const SequenceInfo info = prepare_sequence(plan, q, log);
  std::cerr << q.row << " seed " << q.seed << ": " << q.dataset << " (" << info.length_m << " m)\n";
  return 0;
}

int run_bench(const BenchArgs& a) {
  const int given = !a.collect.empty() + !a.slurm.empty() + (a.run_task >= 0) + (a.make_sequence >= 0) + !a.out.empty();
  if (given != 1)
    throw InputError("give one of --out DIR (run here), --slurm DIR, --collect DIR, --run-task N, --make-sequence N");
  if (!a.collect.empty()) return print_outputs(read_plan(a.collect));
  if (a.run_task >= 0 || a.make_sequence >= 0) {
    if (a.plan.empty()) throw InputError("--run-task / --make-sequence need --plan DIR");
    return a.run_task >= 0 ? run_one_task(a) : make_one_sequence(a);
  }
  if (a.suite.empty()) throw InputError("--suite FILE is required with --out and --slurm");
  if (a.submit && a.slurm.empty()) throw InputError("--submit goes with --slurm DIR");
  return a.slurm.empty() ? run_local_bench(a) : write_slurm(a);
}

}  // namespace

Command make_bench_command(CLI::App& parent) {
  auto a = std::make_shared<BenchArgs>();
  Command c;
  c.app = parent.add_subcommand("bench", "Run a benchmark suite (sequences x modes x seeds) and tabulate the ATE");
  c.app->add_option("--suite", a->suite, "suite file (YAML, docs/bench.md), e.g. bench/suites/sim.yaml")
      ->check(CLI::ExistingFile);
  c.app->add_option("--out", a->out, "output folder: run here, resuming an earlier bench in it");
  c.app->add_option("--jobs", a->jobs, "runs at a time (default: the number of cores)")->check(CLI::Range(1, 4096));
  c.app->add_option("--cache", a->cache, "folder of made sequences (default: OUT/sequences)");
  c.app->add_option("--slurm", a->slurm, "write Slurm job arrays for the suite into this output folder");
  c.app->add_flag("--submit", a->submit, "with --slurm: submit them with sbatch");
  c.app->add_option("--collect", a->collect, "build results.json, tables.md and the plot from a bench folder");
  c.app->add_option("--run-task", a->run_task, "execute run N of the plan in --plan DIR (a Slurm array task)")
      ->check(CLI::Range(0L, 100000000L));
  c.app->add_option("--make-sequence", a->make_sequence, "make sequence N of the plan in --plan DIR")
      ->check(CLI::Range(0L, 100000000L));
  c.app->add_option("--plan", a->plan, "bench folder holding plan.json (with --run-task, --make-sequence)");
  c.run = [a] { return run_bench(*a); };
  return c;
}

}  // namespace pgdvio::app
