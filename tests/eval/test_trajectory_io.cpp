#include <gtest/gtest.h>

#include <random>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

using test::TempDir;

/// The InputError message of reading `text` as `reader` would, or "" when it reads fine.
template <class Reader>
std::string error_of(const std::string& name, const std::string& text, Reader reader) {
  TempDir dir;
  const auto file = dir.write(name, text);
  try {
    reader(file);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    // Every message starts with the file's path.
    EXPECT_EQ(msg.rfind(file.string(), 0), 0u) << msg;
    return msg.substr(file.string().size());
  }
  return "";
}

std::string tum_error(const std::string& text) {
  return error_of("t.txt", text, [](const auto& f) { read_tum_trajectory(f); });
}
std::string euroc_error(const std::string& text) {
  return error_of("t.csv", text, [](const auto& f) { read_euroc_trajectory(f); });
}

TEST(TrajectoryIo, ReadsTumWithCommentsAndExactStamps) {
  TempDir dir;
  const auto f = dir.write("a.txt",
                           "# header\n\n1305031102.160407 1 2 3 0 0 0 1\n"
                           "  # indented comment\n1305031102.194330\t1.5 2 3 0 0 1 0\n");
  const Trajectory t = read_tum_trajectory(f);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.stamps[0], 1305031102160407000LL);
  EXPECT_EQ(t.stamps[1], 1305031102194330000LL);
  EXPECT_EQ(t.p_BinW[1].x(), 1.5);
  // TUM's quaternion order is x y z w: "0 0 1 0" is a half turn about z.
  EXPECT_DOUBLE_EQ(t.q_BtoW[1].z(), 1.0);
  EXPECT_DOUBLE_EQ(t.q_BtoW[1].w(), 0.0);
}

TEST(TrajectoryIo, ParsesSecondsExactly) {
  const auto ns = [](const std::string& s) {
    Timestamp t = -1;
    EXPECT_TRUE(parse_seconds_ns(s.data(), s.data() + s.size(), t)) << s;
    return t;
  };
  EXPECT_EQ(ns("1429.843360791"), 1429843360791LL);
  EXPECT_EQ(ns("12"), 12000000000LL);
  EXPECT_EQ(ns("0.0000000015"), 2);  // rounds the tenth decimal
  EXPECT_EQ(ns("-1.5"), -1500000000LL);
  EXPECT_EQ(ns("1.5e3"), 1500000000000LL);
  Timestamp t = 0;
  for (std::string bad : {"", ".", "1.2.3", "abc", "1,5", "12345678901234.0"}) {
    EXPECT_FALSE(parse_seconds_ns(bad.data(), bad.data() + bad.size(), t)) << bad;
  }
}

TEST(TrajectoryIo, RejectsMalformedTumWithFileAndLine) {
  EXPECT_EQ(tum_error("# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n"),
            ":3: expected 8 columns 't tx ty tz qx qy qz qw', found 7");
  EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1 9\n"), ":1: expected 8 columns 't tx ty tz qx qy qz qw', found 9");
  EXPECT_EQ(tum_error("1 0 0 x 0 0 0 1\n"), ":1: bad number 'x' in column 4");
  EXPECT_EQ(tum_error("1 0 0 nan 0 0 0 1\n"), ":1: bad number 'nan' in column 4");
  EXPECT_EQ(tum_error("t 0 0 0 0 0 0 1\n"), ":1: bad timestamp 't' (decimal seconds expected)");
  // Nanoseconds in a TUM file would read as 1.4e18 s: refused rather than misread.
  EXPECT_EQ(tum_error("1403715524922140000 0 0 0 0 0 0 1\n"),
            ":1: bad timestamp '1403715524922140000' (decimal seconds expected)");
  EXPECT_EQ(tum_error("1 0 0 0 0 0 0 0\n"), ":1: quaternion has zero norm");
  EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 0 1\n"), ":3: duplicate timestamp");
  EXPECT_EQ(tum_error("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"), ":2: timestamp earlier than the previous line");
  EXPECT_EQ(tum_error("1,0,0,0,0,0,0,1\n"), ":1: expected 8 columns 't tx ty tz qx qy qz qw', found 1");
  EXPECT_EQ(tum_error("# only a comment\n"), ": no poses in trajectory file");
  EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n"), "");
}

TEST(TrajectoryIo, MissingFileIsInputError) {
  EXPECT_THROW(read_tum_trajectory("/nonexistent/traj.txt"), InputError);
  EXPECT_THROW(read_trajectory("/nonexistent/traj.txt"), InputError);
}

TEST(TrajectoryIo, DuplicateStampsCanKeepTheFirstPose) {
  TempDir dir;
  const auto f = dir.write("d.txt", "1 0 0 0 0 0 0 1\n1 5 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n");
  TrajectoryReadOptions opt;
  opt.keep_first_duplicate = true;
  TrajectoryReadReport report;
  const Trajectory t = read_tum_trajectory(f, opt, &report);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.p_BinW[0].x(), 0.0);
  EXPECT_EQ(report.duplicates_dropped, 1u);
  // Going backwards in time is still an error.
  const auto g = dir.write("g.txt", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  EXPECT_THROW(read_tum_trajectory(g, opt), InputError);
}

TEST(TrajectoryIo, ReadsEurocGroundTruth) {
  const auto f = test::shared_data() / "euroc_mh01_imu_gt" / "groundtruth.csv";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared data absent: " << f;
  const Trajectory t = read_trajectory(f);  // detected as csv
  ASSERT_GT(t.size(), 100u);
  EXPECT_EQ(t.stamps[0], 1403715524922140000LL);
  EXPECT_DOUBLE_EQ(t.p_BinW[0].x(), 0.515292);
  // The csv stores w first: 0.161869, 0.790012, -0.205215, 0.554587 (normalised on read).
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.161869, 0.790012, -0.205215, 0.554587).normalized();
  EXPECT_NEAR(t.q_BtoW[0].w(), q.w(), 1e-15);
  EXPECT_NEAR(t.q_BtoW[0].x(), q.x(), 1e-15);
}

TEST(TrajectoryIo, RejectsMalformedEurocWithFileAndLine) {
  EXPECT_EQ(euroc_error("#t,px\n1,0,0,0,1,0,0\n"), ":2: expected at least 8 columns 't[ns], p xyz, q wxyz', found 7");
  EXPECT_EQ(euroc_error("1.5,0,0,0,1,0,0,0\n"), ":1: bad nanosecond timestamp '1.5'");
  EXPECT_EQ(euroc_error("1,0,0,0,1,0,0,0\n2, 0, y, 0, 1, 0, 0, 0\n"), ":2: bad number 'y' in column 3");
  EXPECT_EQ(euroc_error("5,0,0,0,1,0,0,0\n5,0,0,0,1,0,0,0\n"), ":2: duplicate timestamp");
  EXPECT_EQ(euroc_error("5,0,0,0,1,0,0,0\n4,0,0,0,1,0,0,0\n"), ":2: timestamp earlier than the previous line");
  EXPECT_EQ(euroc_error("5,0,0,0,0,0,0,0\n"), ":1: quaternion has zero norm");
  EXPECT_EQ(euroc_error("5, 0, 0, 0, 1, 0, 0, 0, 9, 9\n"), "");
}

TEST(TrajectoryIo, TumRoundTripIsExact) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 50);
  Trajectory t;
  Timestamp stamp = 1305031102160407123LL;
  for (int i = 0; i < 200; ++i) {
    stamp += 1 + static_cast<Timestamp>(rng() % 40'000'000);
    t.push_back(stamp, {u(rng), u(rng), u(rng)}, Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized());
  }
  TempDir dir;
  const auto f = dir.path() / "rt.tum";
  write_tum_trajectory(f, t);
  const Trajectory r = read_tum_trajectory(f);
  ASSERT_EQ(r.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(r.stamps[i], t.stamps[i]);
    EXPECT_EQ(r.p_BinW[i], t.p_BinW[i]);  // shortest round-trip text: bit-exact
    // Re-normalising a unit quaternion may move its last bit.
    EXPECT_LT((r.q_BtoW[i].coeffs() - t.q_BtoW[i].coeffs()).cwiseAbs().maxCoeff(), 1e-15);
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "temporary file left";
}

TEST(TrajectoryIo, FailedWriteLeavesNoFile) {
  Trajectory t;
  t.push_back(1, {0, 0, 0}, Eigen::Quaterniond::Identity());
  EXPECT_THROW(write_tum_trajectory("/nonexistent/dir/out.tum", t), InputError);
  TempDir dir;
  // A directory in the target's place: rename fails, the temporary must not remain.
  std::filesystem::create_directories(dir.path() / "out.tum" / "x");
  EXPECT_THROW(write_tum_trajectory(dir.path() / "out.tum", t), InputError);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

}  // namespace
}  // namespace pgdvio
