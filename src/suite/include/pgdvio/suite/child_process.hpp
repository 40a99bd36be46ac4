#pragma once
// Starting pgdvio (or sbatch) as a child process. Runs happen in their own processes: an assert
// or a crash in one run ends that run only, each has its own log, and the same command lines go
// into the Slurm script, so a cluster runs exactly what a local bench runs.
#include <filesystem>
#include <string>
#include <vector>

namespace pgdvio::suite {

struct ChildResult {
  int exit_code = -1;  ///< the child's exit code; -1 when it did not exit normally
  int signal = 0;      ///< the signal that ended it, 0 if none
  bool ok() const { return exit_code == 0; }
  std::string describe() const;  ///< "exit code 2", "signal 6"
};

/// Runs `argv` (argv[0] is the program path, not searched on PATH unless it has no '/'), with
/// stdout and stderr appended to `log` (created when absent) and stdin from /dev/null. Blocks
/// until it ends. Safe to call from several threads (posix_spawn).
ChildResult run_child(const std::vector<std::string>& argv, const std::filesystem::path& log);

/// Runs `argv` and returns its stdout; stderr goes to `log`.
ChildResult run_child_capture(const std::vector<std::string>& argv, const std::filesystem::path& log,
                              std::string& out);

/// The last non-empty line of a text file ("" if none): why a child failed, for the results.
std::string last_line(const std::filesystem::path& file);

}  // namespace pgdvio::suite
