#include "pgdvio/suite/slurm_script.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <fstream>
#include <set>

#include "pgdvio/core/error.hpp"
#include "pgdvio/suite/child_process.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;

/// Single quotes for the shell.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string array_script(const Plan& plan, const std::string& job, std::size_t tasks, const std::string& option) {
  const fs::path logs = fs::path(plan.out) / "slurm" / "logs";
  std::string s = "#!/bin/bash\n";
  s += fmt::format("# pgdvio bench, suite {}: {} tasks, one per {}.\n", plan.suite_name, tasks,
                   option == "--run-task" ? "run" : "sequence");
  s += fmt::format("#SBATCH --job-name={}\n", job);
  s += fmt::format("#SBATCH --array=0-{}\n", tasks - 1);
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  s += fmt::format("#SBATCH --output={}/%x-%A_%a.out\n", logs.string());
  for (const std::string& o : plan.sbatch_options) s += "#SBATCH " + o + "\n";
  s += "set -eu\n";
  s += fmt::format("exec {} bench {} \"$SLURM_ARRAY_TASK_ID\" --plan {}\n", quoted(plan.pgdvio), option,
                   quoted(plan.out));
  return s;
}

void write_executable(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
  ::chmod(file.c_str(), 0755);
}

std::string job_name(const Plan& plan, const char* what) { return fmt::format("pgdvio-{}-{}", plan.suite_name, what); }

}  // namespace

std::vector<std::size_t> sequences_to_make(const Plan& plan) {
  // Rows that differ only in their configuration share a sequence: make it once.
  std::vector<std::size_t> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < plan.sequences.size(); ++i)
    if (plan.sequences[i].kind != "recording" && seen.insert(plan.sequences[i].dataset).second) out.push_back(i);
  return out;
}

SlurmScripts write_slurm_scripts(const Plan& plan) {
  const fs::path dir = fs::path(plan.out) / "slurm";
  fs::create_directories(dir / "logs");
  SlurmScripts s;
  s.make_tasks = sequences_to_make(plan).size();
  s.run_tasks = plan.runs.size();
  if (s.make_tasks > 0) {
    s.make_script = dir / "make-sequences.sbatch";
    write_executable(s.make_script, array_script(plan, job_name(plan, "sequences"), s.make_tasks, "--make-sequence"));
  }
  s.run_script = dir / "runs.sbatch";
  write_executable(s.run_script, array_script(plan, job_name(plan, "runs"), s.run_tasks, "--run-task"));
  std::string submit = "#!/bin/bash\n# Submits the bench: the runs start when the sequences are made.\nset -eu\n";
  if (s.make_tasks > 0) {
    submit += fmt::format("make=$(sbatch --parsable {})\n", quoted(s.make_script.string()));
    submit += fmt::format("sbatch --parsable --dependency=afterany:${{make%%;*}} {}\n", quoted(s.run_script.string()));
  } else {
    submit += fmt::format("sbatch --parsable {}\n", quoted(s.run_script.string()));
  }
  s.submit_script = dir / "submit.sh";
  write_executable(s.submit_script, submit);
  return s;
}

std::vector<std::string> submit_slurm(const Plan& plan, const SlurmScripts& s) {
  const fs::path log = fs::path(plan.out) / "slurm" / "sbatch.log";
  auto sbatch = [&](std::vector<std::string> args) {
    std::string out;
    args.insert(args.begin(), {"sbatch", "--parsable"});
    const ChildResult r = run_child_capture(args, log, out);
    if (!r.ok()) throw InputError("sbatch", 0, "failed (" + r.describe() + "): " + last_line(log));
    const std::string id = out.substr(0, out.find_first_of(";\n"));
    if (id.empty()) throw InputError("sbatch", 0, "printed no job id");
    return id;
  };
  std::vector<std::string> ids;
  if (s.make_tasks > 0) ids.push_back(sbatch({s.make_script.string()}));
  if (ids.empty()) {
    ids.push_back(sbatch({s.run_script.string()}));
  } else {
    ids.push_back(sbatch({"--dependency=afterany:" + ids.front(), s.run_script.string()}));
  }
  return ids;
}

}  // namespace pgdvio::suite
