// The same input and config give a bit-identical trajectory.tum, in every mode, whatever number
// of threads OpenCV's parallel loops use (OPENCV_FOR_THREADS_NUM: 1, 4 and the default, one per
// core). The input is a simulated sequence made once (docs/robustness.md, "Determinism").
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dataset_edit.hpp"

namespace pgdvio::robust {
namespace {

class Determinism : public SequenceTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(Determinism, TrajectoryIsBitIdenticalAcrossRunsAndThreadCounts) {
  const std::string mode = GetParam();
  std::string first;
  for (const char* env : {"", "OPENCV_FOR_THREADS_NUM=1", "OPENCV_FOR_THREADS_NUM=4", ""}) {
    const std::string o = tmp_.path() + "/run" + std::to_string(copies_++);
    const CliResult r = run_cli("run --quiet --mode " + mode + " --dataset " + base_ + " --out " + o, tmp_.path(),
                                "/dev/null", env);
    ASSERT_EQ(r.code, 0) << env << ": " << r.err;
    const std::string traj = read_text(o + "/trajectory.tum");
    ASSERT_GT(traj.size(), 1000u);
    if (first.empty()) {
      first = traj;
      continue;
    }
    EXPECT_TRUE(traj == first) << mode << " with '" << env << "' differs from the first run";
    if (mode != "points") {
      EXPECT_EQ(read_text(o + "/planes.json"), read_text(tmp_.path() + "/run0/planes.json")) << env;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, Determinism, ::testing::Values("points", "full"));

}  // namespace
}  // namespace pgdvio::robust
