// Every case of ../shared/data/expected_ate.json (numbers computed by evo's own code) reproduced.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "pgdvio/eval/trajectory_eval.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

void expect_relative(double got, double want, const std::string& what) {
  EXPECT_LE(std::abs(got - want), 1e-6 * std::abs(want)) << what << ": got " << got << " want " << want;
}

TEST(ExpectedAte, EveryCaseMatchesEvo) {
  const auto root = test::shared_data();
  const auto file = root / "expected_ate.json";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "shared data absent: " << file;
  const nlohmann::json cases = nlohmann::json::parse(std::ifstream(file));
  ASSERT_GE(cases.size(), 10u);
  // Ground truth as `pgdvio eval` reads it: a repeated mocap stamp keeps its first pose.
  TrajectoryReadOptions gt_read;
  gt_read.keep_first_duplicate = true;
  for (const auto& c : cases) {
    const std::string name = c.at("name");
    SCOPED_TRACE(name);
    const Trajectory gt = read_trajectory(root / c.at("gt").get<std::string>(), gt_read);
    const Trajectory est = read_trajectory(root / c.at("est").get<std::string>());
    const auto& o = c.at("options");
    const auto& want = c.at("result");
    TrajectoryEvalOptions opt;
    if (c.at("metric") == "rpe") {
      opt.align = "none";
      opt.rpe_delta = o.at("delta");
      const auto out = evaluate_trajectory(gt, est, opt);
      ASSERT_TRUE(out.result) << out.failure;
      expect_relative(out.result->rpe_translation.rmse, want.at("rmse"), "rpe rmse");
      continue;
    }
    opt.align = o.at("align");
    opt.align_first = o.value("n", 0);
    opt.segments = o.value("seg", false);
    const auto out = evaluate_trajectory(gt, est, opt);
    ASSERT_TRUE(out.result) << out.failure;
    const auto& r = *out.result;
    EXPECT_EQ(r.pairs, want.at("pairs").get<std::size_t>());
    EXPECT_EQ(r.evaluated, want.at("evaluated").get<std::size_t>());
    expect_relative(r.translation.rmse, want.at("rmse"), "rmse");
    expect_relative(r.translation.mean, want.at("mean"), "mean");
    expect_relative(r.translation.max, want.at("max"), "max");
  }
}

}  // namespace
}  // namespace pgdvio
