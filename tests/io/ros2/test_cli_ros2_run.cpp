// `pgdvio run` on ROS 2 bags end to end: a short simulated sequence (pgdvio simulate) is converted
// into a .db3, a zstd .mcap and a rosbag2 folder by the tests' writers, with the exact pixels and
// stamps the folder reader delivers (colour as bgr8, depth as 32FC1 metres, IMU as float64), and
// run on each with the sequence's calibration. The estimator is deterministic and gets the same
// events in the same order, so the trajectory, and hence the ATE, must be identical to the
// folder's, byte for byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pgdvio/io/dataset.hpp"
#include "ros2_bag_writer.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Every event of the folder dataset, written to `w` as a recorder would have received it.
void convert(const std::string& folder, testing::Ros2BagWriter& w) {
  w.add_topic("/cam0/color", "sensor_msgs/msg/Image");
  w.add_topic("/cam0/depth", "sensor_msgs/msg/Image");
  w.add_topic("/imu", "sensor_msgs/msg/Imu");
  auto src = open_dataset(folder, Config{});
  while (auto ev = src->next()) {
    if (const auto* f = std::get_if<RgbdFrame>(&*ev)) {
      ASSERT_EQ(f->color.type(), CV_8UC3);
      w.write("/cam0/color", f->t, testing::cdr_image(f->t, f->color, "bgr8"));
      const Timestamp td = f->t_depth != 0 ? f->t_depth : f->t;
      w.write("/cam0/depth", td, testing::cdr_image(td, f->depth, "32FC1"));
    } else {
      const ImuSample& s = std::get<ImuSample>(*ev);
      w.write("/imu", s.t, testing::cdr_imu(s.t, s.gyro, s.accel));
    }
  }
  w.close();
}

double ate_rmse(const std::string& gt, const std::string& est, const std::string& json_file) {
  EXPECT_EQ(run_pgdvio("eval --json --gt " + gt + " --est " + est, json_file), 0);
  return nlohmann::json::parse(read_text(json_file))["rmse"].get<double>();
}

TEST(CliRos2Run, BagsGiveTheFolderTrajectoryExactly) {
  const TempDir tmp;
  const std::string seq = tmp.path() + "/seq";
  ASSERT_EQ(run_pgdvio("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                       "/scenes/office.yaml --duration 5 --width 160 --height 120 --out " + seq),
            0);
  const std::string bags = tmp.path() + "/bags";
  fs::create_directories(bags + "/rosbag2_seq");
  convert(seq, *testing::make_db3_writer(bags + "/seq.db3"));
  convert(seq, *testing::make_mcap_writer(bags + "/seq.mcap", {"zstd", 1u << 20, true, true}));
  convert(seq, *testing::make_db3_writer(bags + "/rosbag2_seq/rosbag2_seq_0.db3"));
  testing::write_metadata_yaml(bags + "/rosbag2_seq", "sqlite3", {"rosbag2_seq_0.db3"});
  const std::string cfg = tmp.file("ros2.yaml", "sensors:\n  calibration: " + seq + "/calibration.yaml\n"
                                                "bag:\n  color_topic: /cam0/color\n  depth_topic: /cam0/depth\n"
                                                "  imu_topic: /imu\n");

  ASSERT_EQ(run_pgdvio("run --quiet --dataset " + seq + " --out " + tmp.path() + "/folder"), 0);
  const std::string folder_traj = read_text(tmp.path() + "/folder/trajectory.tum");
  ASSERT_GT(folder_traj.size(), 1000u);
  const std::string gt = seq + "/groundtruth.txt";
  const double folder_ate = ate_rmse(gt, tmp.path() + "/folder/trajectory.tum", tmp.path() + "/folder.json");
  EXPECT_LT(folder_ate, 0.2);  // the filter tracked the drive at all

  for (const char* bag : {"seq.db3", "seq.mcap", "rosbag2_seq"}) {
    const std::string out = tmp.path() + "/" + bag + ".run";
    ASSERT_EQ(run_pgdvio("run --quiet --dataset " + bags + "/" + bag + " --config " + cfg + " --out " + out), 0) << bag;
    const auto summary = nlohmann::json::parse(read_text(out + "/summary.json"));
    EXPECT_EQ(summary["dataset_kind"], "ROS 2 bag");
    EXPECT_EQ(summary["output_frame"], "camera");
    EXPECT_EQ(read_text(out + "/trajectory.tum"), folder_traj) << bag;
    EXPECT_EQ(ate_rmse(gt, out + "/trajectory.tum", out + ".json"), folder_ate) << bag;
  }
}

}  // namespace
}  // namespace pgdvio
