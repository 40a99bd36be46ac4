#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/source.hpp"
#include "pgdvio/sim/writer.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

namespace fs = std::filesystem;

Scene exact_room() {
  return parse_scene(testing::room_yaml("wheeled", "sensors: {depth: {noise: false}, color: {pixel_noise: 0}}\n"), "room.yaml");
}

SimulationOverrides small(double duration = 4.0) {
  SimulationOverrides o;
  o.width = 160;
  o.height = 120;
  o.duration = duration;
  return o;
}

void check_ray_plane_depth(const Scene& scene) {
  const Simulation sim(scene, small());
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 1);
  const CameraModel& cam = sim.true_calibration().camera;
  int checked = 0;
  for (std::size_t k : {0ul, 60ul, 110ul}) {
    const CameraMotion m = sim.camera_at_frame(k);
    const RenderedFrame f = r.render(m.R_CtoG, m.p_CinG, k, true);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const int id = f.plane_id.at<int>(y, x);
        if (id < 0) continue;
        const PlaneGt& p = sim.geometry().planes()[id];
        const Eigen::Vector2d n = cam.undistort(Eigen::Vector2d(x, y));
        const Eigen::Vector3d dir = m.R_CtoG * Eigen::Vector3d(n.x(), n.y(), 1.0);
        const double z = (p.d - p.n.dot(m.p_CinG)) / p.n.dot(dir);  // ray-plane distance as z
        ASSERT_NEAR(f.depth_true.at<float>(y, x), z, 1e-5 * z) << x << "," << y;
        const float meas = f.depth.at<float>(y, x);
        if (z >= 0.3 && z <= 6.0) {
          ASSERT_NEAR(meas, z, 0.0005 + 1e-6 * z);  // 1 mm quantization
        } else {
          ASSERT_EQ(meas, 0.0f);
        }
        ++checked;
      }
  }
  EXPECT_GT(checked, 3 * 160 * 120 / 2);
}

TEST(Render, DepthEqualsRayPlaneDistance) { check_ray_plane_depth(exact_room()); }

TEST(Render, DepthEqualsRayPlaneDistanceWithRadtan) {
  Scene s = exact_room();
  s.sensors.camera.distortion = true;
  check_ray_plane_depth(s);
}

TEST(Render, MirrorReturnsTheReflectedDepth) {
  // A mirror covering the wall x = 0: looking at it, the sensor measures the reflection,
  // farther than the mirror itself.
  Scene s = exact_room();
  s.walls[3].mirror = true;
  const Simulation sim(s, small());
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 1);
  // Camera 1 m in front of the mirror at 1 m height, looking straight at it (−x in the scene).
  Eigen::Matrix3d R_BtoG;
  R_BtoG << -1, 0, 0, 0, -1, 0, 0, 0, 1;
  const Eigen::Matrix3d R_CtoG = R_BtoG * R_CtoB();
  const Eigen::Vector3d p = Eigen::Vector3d(1.0, 3.0, 1.0) - sim.origin_shift();
  const RenderedFrame f = r.render(R_CtoG, p, 0, true);
  const int cx = 80, cy = 60;
  EXPECT_NEAR(f.depth_true.at<float>(cy, cx), 1.0, 0.01);                   // the mirror
  EXPECT_NEAR(f.depth.at<float>(cy, cx), 1.0 + 4.0, 0.01);  // and on to the cabinet's face x = 4
}

TEST(Render, NoisyDepthHasHolesAndStaysOnThePlanes) {
  // Lateral jitter moves points along their surface and axial noise moves them off it: the
  // measured point must stay within the axial noise of the true plane away from edges.
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"), small());
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 1);
  const CameraModel& cam = sim.true_calibration().camera;
  const CameraMotion m = sim.camera_at_frame(30);
  const RenderedFrame f = r.render(m.R_CtoG, m.p_CinG, 30, true);
  int valid = 0, holes = 0, far_off = 0, n = 0;
  for (int y = 2; y < cam.height - 2; ++y)
    for (int x = 2; x < cam.width - 2; ++x) {
      const int id = f.plane_id.at<int>(y, x);
      const float zt = f.depth_true.at<float>(y, x), z = f.depth.at<float>(y, x);
      bool interior = id >= 0;
      for (int dy = -2; dy <= 2 && interior; ++dy)
        for (int dx = -2; dx <= 2; ++dx) interior = interior && f.plane_id.at<int>(y + dy, x + dx) == id;
      if (!interior || zt < 0.3f || zt > 5.5f) continue;
      ++n;
      if (z == 0.0f) {
        ++holes;
        continue;
      }
      ++valid;
      const PlaneGt& pl = sim.geometry().planes()[id];
      const Eigen::Vector3d p = m.p_CinG + m.R_CtoG * cam.unproject(Eigen::Vector2d(x, y), z);
      const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4) + 0.002;  // + incidence term bound
      if (std::abs(pl.n.dot(p) - pl.d) > 6.0 * sigma) ++far_off;
    }
  EXPECT_GT(valid, 0.7 * n);
  EXPECT_GT(holes, 0);
  EXPECT_LT(far_off, 0.01 * valid);
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(PGDVIO_BINARY_DIR) / "test_sim_out" / name;
  fs::remove_all(d);
  return d;
}

TEST(Writer, PlanesGtAgreesWithRenderedDepth) {
  const Simulation sim(exact_room(), small(1.0));
  const fs::path dir = temp_dir("planes");
  write_cid_sims(sim, dir.string());
  const auto j = nlohmann::json::parse(read_all(dir / "planes_gt.json"));
  std::vector<std::pair<Eigen::Vector3d, double>> planes;
  for (const auto& p : j["planes"]) planes.emplace_back(Eigen::Vector3d(p["normal"][0], p["normal"][1], p["normal"][2]), p["d"]);
  ASSERT_GE(planes.size(), 12u);
  std::ifstream gt(dir / "groundtruth.txt");
  std::string line;
  std::getline(gt, line);  // header
  std::getline(gt, line);
  std::istringstream ls(line);
  std::string stamp;
  double px, py, pz, qx, qy, qz, qw;
  ls >> stamp >> px >> py >> pz >> qx >> qy >> qz >> qw;
  const Eigen::Matrix3d R = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  const Eigen::Vector3d o(px, py, pz);
  const cv::Mat depth = cv::imread((dir / "depth" / (stamp + ".png")).string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16UC1);
  const CameraModel& cam = sim.written_calibration().camera;
  int on_plane = 0, valid = 0;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const int mm = depth.at<std::uint16_t>(y, x);
      if (mm == 0) continue;
      ++valid;
      const Eigen::Vector3d p = o + R * cam.unproject(Eigen::Vector2d(x, y), mm / 1000.0);
      for (const auto& [n, d] : planes)
        if (std::abs(n.dot(p) - d) < 0.002) {
          ++on_plane;
          break;
        }
    }
  EXPECT_GT(valid, depth.rows * depth.cols / 2);
  EXPECT_GT(on_plane, 0.9 * valid);  // the rest is the pillar's curved side
}

TEST(Writer, SameSeedGivesByteIdenticalOutput) {
  const fs::path a = temp_dir("seed_a"), b = temp_dir("seed_b");
  write_cid_sims(Simulation(parse_scene(testing::room_yaml(), "room.yaml"), small(0.4)), a.string());
  write_cid_sims(Simulation(parse_scene(testing::room_yaml(), "room.yaml"), small(0.4)), b.string());
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(read_all(e.path()), read_all(b / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 10);
  SimulationOverrides other = small(0.4);
  other.seed = 8;
  const fs::path c = temp_dir("seed_c");
  write_cid_sims(Simulation(parse_scene(testing::room_yaml(), "room.yaml"), other), c.string());
  EXPECT_NE(read_all(a / "imu.txt"), read_all(c / "imu.txt"));
}

// `pgdvio simulate` renders and encodes frames on several threads: the folder must be the same
// file for file, byte for byte, whatever the thread count.
/// Writes `sim` with 1, 2 and 5 threads and expects the same files, byte for byte.
void expect_same_files_for_any_thread_count(const Simulation& sim, const std::string& tag) {
  const fs::path one = temp_dir(tag + "_threads_1");
  write_cid_sims(sim, one.string(), {}, 1);
  int files = 0;
  for (const int threads : {2, 5}) {
    const fs::path many = temp_dir(tag + "_threads_" + std::to_string(threads));
    std::size_t last_done = 0, calls = 0;
    write_cid_sims(sim, many.string(), [&](std::size_t done, std::size_t total) {
      EXPECT_GT(done, last_done);  // progress only moves forward, up to the total
      EXPECT_EQ(total, sim.frame_count());
      last_done = done;
      ++calls;
    }, threads);
    EXPECT_EQ(last_done, sim.frame_count());
    EXPECT_GE(calls, 1u);
    files = 0;
    for (const auto& e : fs::recursive_directory_iterator(one)) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), one);
      ASSERT_TRUE(fs::exists(many / rel)) << rel;
      EXPECT_EQ(read_all(e.path()), read_all(many / rel)) << tag << ": " << rel << ", " << threads << " threads";
      ++files;
    }
    int files_many = 0;
    for (const auto& e : fs::recursive_directory_iterator(many)) files_many += e.is_regular_file() ? 1 : 0;
    EXPECT_EQ(files_many, files);
  }
  EXPECT_GT(files, 2 * static_cast<int>(sim.frame_count()));  // every colour and depth image
}

// `pgdvio simulate` renders and encodes frames on several threads: the folder must be the same
// file for file, whatever the thread count; also with motion blur, rolling shutter and the depth
// sensor's artefacts (the RealSense preset).
TEST(Writer, ThreadCountDoesNotChangeTheOutput) {
  expect_same_files_for_any_thread_count(Simulation(parse_scene(testing::room_yaml(), "room.yaml"), small(0.6)), "room");
  SimulationOverrides o = small(0.3);
  const Simulation office(load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml", "realsense_d455"), o);
  expect_same_files_for_any_thread_count(office, "office_d455");
}

TEST(Source, EventsAreTimeOrderedOnTheImuClock) {
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"), small(0.5));
  SimulatedSource src(sim);
  Timestamp last = 0;
  int frames = 0, imu = 0;
  while (auto e = src.next()) {
    Timestamp t;
    if (const auto* f = std::get_if<RgbdFrame>(&*e)) {
      t = f->t + sim.written_calibration().time_offset;
      EXPECT_EQ(f->depth.type(), CV_32FC1);
      EXPECT_EQ(f->color.cols, 160);
      ++frames;
    } else {
      t = std::get<ImuSample>(*e).t;
      ++imu;
    }
    EXPECT_GE(t, last);
    last = t;
  }
  EXPECT_EQ(frames, static_cast<int>(sim.frame_count()));
  EXPECT_EQ(imu, static_cast<int>(sim.imu().size()));
}

}  // namespace
}  // namespace pgdvio::sim
