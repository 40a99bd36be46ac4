// Runs the built `pgdvio info`: the stream summary of a folder it writes, and bad input as one
// line naming the file and line with exit code 2. Also `pgdvio config`, which prints the options
// `run` would use.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>

#include "folder_writer.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

RunResult run_cli(const std::string& subcommand, const std::string& args) {
  const TempDir tmp;
  const std::string err_file = tmp.path() + "/err.txt";
  const std::string cmd = std::string(PGDVIO_BINARY_DIR) + "/src/app/pgdvio " + subcommand + " " +
                          args + " 2>" + err_file;
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

RunResult run_info(const std::string& args) { return run_cli("info", args); }

TEST(CliInfo, SummarizesACidSimsFolder) {
  const TempDir dir;
  testing::write_cid_sims(dir.path(), 6);
  const RunResult r = run_info("--dataset " + dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(CID-SIMS folder)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames        6  8x6 colour  1000.000 .. 1000.167 s  30.00 Hz"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("imu samples   41"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("time offset   0.002000 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ground truth  " + dir.path() + "/groundtruth.txt"), std::string::npos);
}

TEST(CliInfo, BadInputIsOneLineAndExitCode2) {
  const TempDir dir;
  testing::write_cid_sims(dir.path(), 3);
  std::ofstream(dir.path() + "/imu.txt", std::ios::app) << "2000 1 2\n";
  RunResult r = run_info("--dataset " + dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "pgdvio info: error: " + dir.path() + "/imu.txt:23: expected 7 columns, found 3\n");

  const std::string cfg = dir.file("c.yaml", "sensors:\n  camera:\n    fxx: 3\n");
  r = run_info("--dataset " + dir.path() + " --config " + cfg);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("pgdvio info: error: " + cfg + ":3: unknown key 'sensors.camera.fxx'", 0),
            0u)
      << r.err;

  r = run_info("--dataset " + dir.path() + " --frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// With no file: the defaults, every section and the estimator's options resolved.
TEST(CliConfig, PrintsTheDefaultsOfEverySection) {
  const RunResult r = run_cli("config", "");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* key : {"\ndataset:\n", "\nsensors:\n", "\nbag:\n", "\nestimator:\n  mode: \"points\"",
                          "\n  points:\n", "\n    pixel_sigma: 1.0  # ", "\n    slam_max_relative_sigma: 0.05  # "})
    EXPECT_NE(("\n" + r.out).find(key), std::string::npos) << key << " not in\n" << r.out;
}

// A file's values appear, and the printed configuration reads back to itself.
TEST(CliConfig, ShowsAFilesValuesAndReadsBack) {
  const TempDir dir;
  const std::string in = dir.file("in.yaml", "estimator:\n  points:\n    pixel_sigma: 2.5\n");
  const RunResult a = run_cli("config", "--config " + in);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.out.find("\n    pixel_sigma: 2.5  # "), std::string::npos) << a.out;
  const RunResult b = run_cli("config", "--config " + dir.file("out.yaml", a.out));
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(b.out, a.out);
}

TEST(CliConfig, UnknownEstimatorKeyIsOneLineAndExitCode2) {
  const TempDir dir;
  const std::string in = dir.file("in.yaml", "estimator:\n  points:\n    pixel_sigmaa: 2.5\n");
  const RunResult r = run_cli("config", "--config " + in);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("estimator.points.pixel_sigmaa"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace pgdvio
