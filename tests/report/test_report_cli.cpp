// The built `pgdvio report` and `pgdvio run --report`: the command writes the file, finds the
// dataset's ground truth, and fails with exit code 2 and no output on bad input. End to end, a
// short simulated drive run with --report leaves report.html, timings.txt with one row per
// pose, and a config.yaml that `--config` reads back.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "chromium.hpp"
#include "synthetic_run.hpp"

namespace pgdvio {
namespace {

using namespace pgdvio::test;

int pgdvio_cli(const std::string& args) {
  const std::string cmd = std::string(PGDVIO_BINARY_DIR) + "/src/app/pgdvio " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

long data_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  long n = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') ++n;
  return n;
}

TEST(ReportCli, WritesTheReportAndRejectsBadInput) {
  const ScratchDir dir;
  const SyntheticRun run = make_synthetic_run(dir.path());
  const std::string out = (dir.path() / "r.html").string();
  ASSERT_EQ(pgdvio_cli("report --run " + run.dir.string() + " --out " + out), 0);
  const std::string html = read_file(out);
  // The ground truth beside the dataset was found, and its planes: the summary has the ATE.
  EXPECT_NE(html.find("ATE RMSE translation"), std::string::npos);
  EXPECT_NE(html.find("true planes covered"), std::string::npos);
  EXPECT_EQ(pgdvio_cli("report --run " + run.dir.string() + " --no-gt --out " + out), 0);
  EXPECT_EQ(read_file(out).find("ATE RMSE translation"), std::string::npos);

  EXPECT_EQ(pgdvio_cli("report --run " + (dir.path() / "absent").string() + " --out " + out), 2);
  std::ofstream(run.dir / "summary.json") << "{ not json";
  const std::string bad = (dir.path() / "bad.html").string();
  EXPECT_EQ(pgdvio_cli("report --run " + run.dir.string() + " --out " + bad), 2);
  EXPECT_FALSE(std::filesystem::exists(bad));
}

TEST(ReportCli, RunWithReportEndToEnd) {
  const ScratchDir dir;
  const std::string seq = (dir.path() / "seq").string(), out = (dir.path() / "run").string();
  ASSERT_EQ(pgdvio_cli("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                       "/scenes/office.yaml --duration 5 --width 320 --height 240 --out " + seq),
            0);
  ASSERT_EQ(pgdvio_cli("run --quiet --mode full --report --dataset " + seq + " --out " + out), 0);
  const auto summary = nlohmann::json::parse(read_file(out + "/summary.json"));
  // One row per pose (no IMU gaps in the simulator's stream, so no frames released together).
  EXPECT_EQ(data_rows(out + "/timings.txt"), summary["poses"].get<long>());
  EXPECT_EQ(pgdvio_cli("config --config " + out + "/config.yaml"), 0);
  const std::string html = read_file(out + "/report.html");
  EXPECT_NE(html.find("ATE RMSE translation"), std::string::npos);  // the simulator's ground truth
  EXPECT_GT(html.size(), 100000u);
}

}  // namespace
}  // namespace pgdvio
