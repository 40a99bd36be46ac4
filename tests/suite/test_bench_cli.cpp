// `pgdvio bench` end to end on bench/suites/smoke.yaml: stopped with SIGTERM after its first
// finished run and resumed; every run's result is recomputed here with `pgdvio eval` and the
// paper's rule, the Markdown table is rebuilt from those and must match tables.md line by line
// (the forced failure row as "/"); then a second bench keeps every finished run, an unfinished
// run (a folder without result.json) is redone, and --collect writes the same tables.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "suite_test_util.hpp"

namespace pgdvio::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& p) { return json::parse(read_text(p)); }

/// Path length of a TUM file and its first/last stamp.
struct TumFacts {
  double length = 0, t0 = 0, t1 = 0;
};
TumFacts tum_facts(const fs::path& p) {
  std::istringstream in(read_text(p));
  TumFacts f;
  std::vector<double> prev;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v(8);
    for (double& x : v) ss >> x;
    if (prev.empty()) f.t0 = v[0];
    else f.length += std::hypot(v[1] - prev[1], v[2] - prev[2], v[3] - prev[3]);
    f.t1 = v[0];
    prev = v;
  }
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

struct Expected {
  std::map<std::string, std::vector<double>> lengths;                    // row -> per seed
  std::map<std::string, std::map<std::string, std::vector<double>>> ok;  // row -> mode -> rmse
  std::map<std::string, std::map<std::string, int>> failed;
};

/// Recomputes one run from its folder: eval's RMSE and largest error, the estimate's coverage
/// of the sequence, and from those the verdict; checks them against the run's result.json.
void check_run(const json& res, const std::string& gt, const fs::path& dir, Expected& e) {
  const std::string id = res["id"], row = res["row"], mode = res["mode"];
  SCOPED_TRACE(id);
  e.lengths[row].push_back(tum_facts(gt).length);
  ASSERT_TRUE(fs::exists(dir / "trajectory.tum")) << read_text(dir / "run.log");
  const ShellResult ev = run_pgdvio("eval --json --gt " + gt + " --est " + (dir / "trajectory.tum").string());
  ASSERT_EQ(ev.code, 0);
  const json eval = json::parse(ev.out);
  const json summary = read_json(dir / "summary.json");
  const TumFacts est = tum_facts(dir / "trajectory.tum");
  const double completeness = (est.t1 - est.t0) / summary["data_duration_s"].get<double>();
  const bool fails = completeness < 0.5 || eval["max"].get<double>() > 10.0;
  EXPECT_EQ(res["status"], fails ? "failed" : "ok") << res.dump();
  EXPECT_NEAR(res["completeness"].get<double>(), completeness, 1e-9);
  EXPECT_NEAR(res["ate"]["rmse_m"].get<double>(), eval["rmse"].get<double>(), 1e-12);
  if (fails) {
    ++e.failed[row][mode];
  } else {
    e.ok[row][mode].push_back(eval["rmse"]);
  }
}

/// The table's lines as they must read, from the recomputed runs.
std::vector<std::string> expected_rows(Expected e, const std::vector<std::string>& rows,
                                       const std::vector<std::string>& modes) {
  std::vector<std::string> lines;
  for (const std::string& row : rows) {
    std::vector<std::string> cells;
    double best = INFINITY;
    for (const std::string& mode : modes) {
      const auto it = e.ok[row].find(mode);
      cells.push_back(it == e.ok[row].end() ? "/" : fixed(median(it->second), 3));
      if (cells.back() != "/") best = std::min(best, std::stod(cells.back()));
    }
    std::string line = "| " + row + " | " + fixed(median(e.lengths.at(row)), 2) + " |";
    for (const std::string& c : cells)
      line += " " + (c != "/" && std::stod(c) == best ? "**" + c + "**" : c) + " |";
    lines.push_back(line);
  }
  return lines;
}

std::string accuracy_of(const fs::path& out) { return table_starting(read_text(out / "tables.md"), "| Sequence"); }

std::size_t results_in(const fs::path& out) {
  std::size_t n = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(out / "runs", ec), end; !ec && it != end; it.increment(ec))
    n += it->path().filename() == "result.json";
  return n;
}

/// True while the process exists and is not a zombie.
bool alive(pid_t pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t p = stat.rfind(')');
  return p != std::string::npos && p + 2 < stat.size() && stat[p + 2] != 'Z';
}

/// Starts `pgdvio bench ...` as a process-group leader (as a shell's job is), waits for its
/// first finished run, then stops the whole group with SIGTERM (a background job of a
/// non-interactive shell ignores SIGINT, so Ctrl-C's signal cannot be used here). Returns how
/// many runs had finished.
std::size_t interrupt_after_first_run(const std::string& args, const fs::path& out, const std::string& err) {
  const ShellResult r = shell("setsid " + pgdvio_binary() + " " + args + " >/dev/null 2>" + err + " & echo $!");
  const pid_t pid = std::atoi(r.out.c_str());
  EXPECT_GT(pid, 1);
  for (int i = 0; i < 1200 && results_in(out) == 0 && alive(pid); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  ::kill(-pid, SIGTERM);
  for (int i = 0; i < 200 && alive(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(alive(pid));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // its children end with it
  return results_in(out);
}

TEST(BenchCli, SmokeSuiteTableMatchesTheRunsAndResumes) {
  const TempDir tmp;
  const fs::path out = tmp.path() / "bench";
  const std::string suite = std::string(PGDVIO_SOURCE_DIR) + "/bench/suites/smoke.yaml";
  const std::string cmd = "bench --suite " + suite + " --out " + out.string() + " --jobs 2";
  const std::string err = (tmp.path() / "err.txt").string();
  // Interrupted after its first finished run, then resumed: the finished runs are kept.
  const std::size_t kept = interrupt_after_first_run(cmd, out, err);
  ASSERT_GE(kept, 1u) << read_text(err);
  ASSERT_LT(kept, 12u) << "the bench finished before it was interrupted";
  ASSERT_EQ(run_pgdvio(cmd, err).code, 0) << read_text(err);
  EXPECT_NE(read_text(err).find(std::to_string(kept) + " of 12 runs finished before: kept"), std::string::npos)
      << read_text(err);
  for (const char* f : {"results.json", "tables.md", "ate.png", "ate.svg", "plan.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  const json plan = read_json(out / "plan.json");
  const json results = read_json(out / "results.json");
  ASSERT_EQ(plan["runs"].size(), 12u);  // 2 rows x 2 modes x 3 seeds
  ASSERT_EQ(results["runs"].size(), 12u);
  Expected e;
  for (std::size_t i = 0; i < plan["runs"].size(); ++i) {
    const json& run = plan["runs"][i];
    const json res = read_json(fs::path(run["dir"].get<std::string>()) / "result.json");
    EXPECT_EQ(res, results["runs"][i]);
    check_run(res, plan["sequences"][run["sequence"].get<std::size_t>()]["groundtruth"], run["dir"].get<std::string>(), e);
  }
  // The forced failure: every run of the late-start row covers under half of its sequence.
  EXPECT_EQ(e.failed["office-late-init"]["points"], 3);
  EXPECT_EQ(e.failed["office-late-init"]["planes"], 3);
  EXPECT_EQ(e.ok["office"]["points"].size(), 3u);
  EXPECT_EQ(e.ok["office"]["planes"].size(), 3u);

  const std::vector<std::string> lines = expected_rows(e, {"office", "office-late-init"}, {"points", "planes"});
  const std::string table = accuracy_of(out);
  EXPECT_EQ(table, "| Sequence | Length [m] | points | planes |\n|---|---:|---:|---:|\n" + lines[0] + "\n" + lines[1] +
                       "\n");
  EXPECT_NE(lines[1].find("| / | / |"), std::string::npos);
  std::printf("%s", table.c_str());

  // Resume: nothing to do; then an interrupted run (no result.json) is redone, the rest kept.
  ASSERT_EQ(run_pgdvio(cmd, err).code, 0) << read_text(err);
  EXPECT_NE(read_text(err).find("12 of 12 runs finished before: kept"), std::string::npos) << read_text(err);
  const fs::path redo = out / "runs/office/planes/s2";
  fs::remove(redo / "result.json");
  ASSERT_EQ(run_pgdvio(cmd, err).code, 0) << read_text(err);
  EXPECT_NE(read_text(err).find("11 of 12 runs finished before: kept"), std::string::npos) << read_text(err);
  EXPECT_TRUE(fs::exists(redo / "result.json"));
  EXPECT_EQ(accuracy_of(out), table);  // same input, same (deterministic) result

  // --collect rebuilds the same tables from the run folders.
  const std::string before = read_text(out / "tables.md");
  fs::remove(out / "tables.md");
  ASSERT_EQ(run_pgdvio("bench --collect " + out.string(), err).code, 0) << read_text(err);
  EXPECT_EQ(read_text(out / "tables.md"), before);
}

TEST(BenchCli, BadUsageExitsWithTwo) {
  const TempDir tmp;
  EXPECT_EQ(run_pgdvio("bench --out " + tmp.path().string() + "/x").code, 2);  // no --suite
  const auto bad = tmp.write("bad.yaml", "modes: [points]\nsequences:\n  - scene: nowhere.yaml\n");
  EXPECT_EQ(run_pgdvio("bench --suite " + bad.string() + " --out " + tmp.path().string() + "/y").code, 2);
  EXPECT_FALSE(fs::exists(tmp.path() / "y" / "runs"));
  tmp.write("used/file.txt", "mine");
  const std::string smoke = std::string(PGDVIO_SOURCE_DIR) + "/bench/suites/smoke.yaml";
  EXPECT_EQ(run_pgdvio("bench --suite " + smoke + " --out " + tmp.path().string() + "/used").code, 2);
  EXPECT_EQ(run_pgdvio("bench --collect " + tmp.path().string()).code, 2);  // no plan.json
}

}  // namespace
}  // namespace pgdvio::test
