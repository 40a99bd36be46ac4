// AHC plane extraction on real Kinect depth: the TUM fr3/cabinet key frames (CC BY 4.0, Sturm
// et al. IROS 2012). The floor and the cabinet's faces are found, and a plane seen in two
// consecutive key frames agrees after moving it with the true relative pose.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/planes/plane_extractor_blocks.hpp"

namespace pgdvio {
namespace {

namespace fs = std::filesystem;
const fs::path kDir = fs::path(PGDVIO_SHARED_DATA) / "tum_fr3_cabinet_keyframes";

CameraModel tum3_camera() {
  CameraModel c;
  c.fx = 535.4, c.fy = 539.2, c.cx = 320.1, c.cy = 247.6;
  return c;
}

cv::Mat load_depth(int i) {
  char name[64];
  std::snprintf(name, sizeof name, "%04d_depth_raw.png", i);
  const cv::Mat raw = cv::imread((kDir / "depth" / name).string(), cv::IMREAD_UNCHANGED);
  cv::Mat z;
  if (raw.empty()) return z;
  raw.convertTo(z, CV_32FC1, 1.0 / 5000.0);  // metres × 5000
  return z;
}

struct Pose {
  Eigen::Matrix3d R_CtoW;
  Eigen::Vector3d p_CinW;
};

std::vector<Pose> load_poses() {
  std::ifstream in(kDir / "truth_cam_poses.txt");
  std::vector<Pose> poses;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(ss >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) continue;
    poses.push_back({Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix(), {x, y, z}});
  }
  return poses;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

/// Plane (n, d) of {C} in {W}: n_W = R n, d_W = d + n_W·p (n·x = d in both frames).
std::pair<Eigen::Vector3d, double> to_world(const PlaneObservation& o, const Pose& T) {
  const Eigen::Vector3d n = T.R_CtoW * o.n;
  return {n, o.d + n.dot(T.p_CinW)};
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

class PlaneExtractorTum : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {  // extract the key frames once for both tests
    if (!fs::exists(kDir / "truth_cam_poses.txt")) return;
    poses_ = load_poses();
    PlaneExtractor ex(tum3_camera(), PlaneExtractorOptions{});
    for (std::size_t i = 0; i < poses_.size(); ++i) planes_.push_back(ex.extract(load_depth(static_cast<int>(i))));
  }
  void SetUp() override {
    if (poses_.empty()) GTEST_SKIP() << "no " << kDir << ": real-data test skipped";
    for (std::size_t i = 0; i < poses_.size(); ++i)
      ASSERT_TRUE(fs::exists(kDir / "depth" / (std::string(4 - std::to_string(i).size(), '0') + std::to_string(i) + "_depth_raw.png")))
          << "key frame " << i;
  }
  static inline std::vector<Pose> poses_;
  static inline std::vector<std::vector<PlaneObservation>> planes_;
};

// In the mocap frame of fr3 z is up and the floor is z ≈ 0; the cabinet is a box about 0.55 m
// high with vertical faces. A plane's normal points away from the camera, so the floor and the
// cabinet top, seen from above, have n_W ≈ (0, 0, −1). Key frame 0 sees both 0.10 m lower than
// the others do (floor d_W −0.104, top −0.666; their separation the same 0.56 m): its true pose
// is off in height, hence the 0.15 m margin.
bool is_floor(const Eigen::Vector3d& nw, double dw) { return nw.z() < -0.985 && std::abs(dw) < 0.15; }
bool is_cabinet_top(const Eigen::Vector3d& nw, double dw) { return nw.z() < -0.985 && std::abs(dw + 0.55) < 0.15; }
bool is_vertical(const Eigen::Vector3d& nw) { return std::abs(nw.z()) < 0.1; }

TEST_F(PlaneExtractorTum, FloorAndCabinetFacesInEveryKeyFrame) {
  int floors = 0, tops = 0, faces = 0;
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    bool floor = false, top = false, face = false;
    std::ostringstream seen;
    for (const PlaneObservation& o : planes_[i]) {
      const auto [nw, dw] = to_world(o, poses_[i]);
      seen << " [" << o.num_points << " px, n_W " << nw.transpose() << ", d_W " << dw << "]";
      floor |= is_floor(nw, dw);
      top |= is_cabinet_top(nw, dw);
      face |= is_vertical(nw) && o.num_points > 5000;
    }
    EXPECT_TRUE(floor && face) << "key frame " << i << ": floor " << floor << " face " << face << ":" << seen.str();
    floors += floor, tops += top, faces += face;
  }
  std::printf("%zu key frames: floor in %d, cabinet top in %d, a cabinet face in %d\n", planes_.size(), floors,
              tops, faces);
  EXPECT_GE(tops, static_cast<int>(planes_.size()) - 3);
}

TEST_F(PlaneExtractorTum, ConsecutiveKeyFramesAgreeThroughTheTruePose) {
  // Each plane of ≥ 10000 px in key frame k, moved to {W} with the true pose, against the
  // nearest-normal plane of key frame k+1 moved likewise (same surface: within 10° and 10 cm).
  std::vector<double> angles, dists, sigma_n, sigma_d;
  int unmatched = 0;
  for (std::size_t k = 0; k + 1 < planes_.size(); ++k)
    for (const PlaneObservation& a : planes_[k]) {
      if (a.num_points < 10000) continue;
      const auto [na, da] = to_world(a, poses_[k]);
      double best_angle = 1e9, best_dist = 0.0;
      for (const PlaneObservation& b : planes_[k + 1]) {
        const auto [nb, db] = to_world(b, poses_[k + 1]);
        const double ang = angle_deg(na, nb), dist = std::abs(da - db);
        if (ang < 10.0 && dist < 0.1 && ang < best_angle) best_angle = ang, best_dist = dist;
      }
      if (best_angle > 1e8) {
        ++unmatched;
        continue;
      }
      angles.push_back(best_angle);
      dists.push_back(best_dist);
      // The fit's own uncertainty, for comparison: σ of the normal direction and of d.
      sigma_n.push_back(std::sqrt(a.cov_nd.topLeftCorner<3, 3>().trace()) * 180.0 / std::numbers::pi);
      sigma_d.push_back(std::sqrt(a.cov_nd(3, 3)));
    }
  std::printf("%zu pairs, %d unmatched: angle median %.2f p90 %.2f max %.2f deg; distance median %.4f p90 "
              "%.4f max %.4f m\n",
              angles.size(), unmatched, quantile(angles, 0.5), quantile(angles, 0.9), quantile(angles, 1.0),
              quantile(dists, 0.5), quantile(dists, 0.9), quantile(dists, 1.0));
  std::printf("fit sigma (cov_nd) of those planes: normal median %.3f deg, d median %.5f m\n", quantile(sigma_n, 0.5),
              quantile(sigma_d, 0.5));
  EXPECT_GT(angles.size(), 100u);
  EXPECT_LE(unmatched, 5);
  EXPECT_LT(quantile(angles, 0.5), 1.0);
  EXPECT_LT(quantile(angles, 0.9), 2.0);
  EXPECT_LT(quantile(dists, 0.5), 0.01);
  EXPECT_LT(quantile(dists, 0.9), 0.03);
}

TEST_F(PlaneExtractorTum, BlockSweepGivesTheSameBitsAtEveryVectorWidth) {
  // The sweep sums a block row 8 columns at a time (one AVX2 register where the CPU has it, two
  // SSE registers in the baseline copy), then 4, then 1; a lane is one column, so neither the
  // width nor the instruction set may change a bit of any block's sums or step flag. Real depth (holes, steps, NaN-free zeros), the pinhole camera's separable rays and
  // a distorted camera's per-pixel rays, at the full width and cropped to 637 columns so that
  // every width has a remainder to finish (block 7: 91 whole blocks of 637).
  CameraModel distorted = tum3_camera();
  distorted.k1 = 0.26, distorted.k2 = -0.83, distorted.p1 = -0.004, distorted.k3 = 1.16;
  for (int frame : {0, 17, 40}) {
    const cv::Mat full = load_depth(frame);
    ASSERT_FALSE(full.empty());
    for (const bool crop : {false, true})
      for (const bool distort : {false, true}) {
        const cv::Mat depth = crop ? full.colRange(0, 637).clone() : full;
        CameraModel cam = distort ? distorted : tum3_camera();
        cam.width = depth.cols, cam.height = depth.rows;
        const RayTable rays(cam);
        ASSERT_EQ(rays.separable(), !distort);
        BlockSweepParams p;
        p.block = crop ? 7 : 10;
        p.slope_scale = 1.5f;
        constexpr int kRuns = 4;
        std::vector<BlockSums> by_width[kRuns];
        const int widths[kRuns] = {8, 8, 4, 1};
        const bool avx2[kRuns] = {true, false, false, false};
        for (int i = 0; i < kRuns; ++i) {
          BlockSweep sweep;
          sweep.set_vectors(widths[i], avx2[i]);
          sweep.run(depth, rays, p, by_width[i]);
        }
        long with_points = 0, with_step = 0;
        for (int i = 1; i < kRuns; ++i) {
          ASSERT_EQ(by_width[i].size(), by_width[0].size());
          for (std::size_t b = 0; b < by_width[0].size(); ++b) {
            const BlockSums &a = by_width[0][b], &c = by_width[i][b];
            ASSERT_EQ(std::memcmp(&a.sums, &c.sums, sizeof a.sums), 0)
                << "frame " << frame << ", block " << b << ", " << widths[i] << " lanes (AVX2 " << avx2[i]
                << ") against 8 (AVX2 where the CPU has it), crop " << crop
                << ", distorted " << distort;
            ASSERT_EQ(a.step, c.step) << "frame " << frame << ", block " << b;
            with_points += a.sums.n > 0, with_step += a.step;
          }
        }
        EXPECT_GT(with_points, static_cast<long>(by_width[0].size()));  // most blocks, three times
        EXPECT_GT(with_step, 10);
      }
  }
}

TEST_F(PlaneExtractorTum, AvxAndBaselineCopiesGiveTheSamePlanes) {
  // The extractor's element-wise loops (the block sweep, the refinement's gather of a border
  // block's points and the planes' claims of its pixels) have AVX2 copies chosen at run time;
  // with them or without, every plane (fit, sums, covariance, blocks, hull) and every pixel label
  // is the same to the bit. Real depth, the pinhole camera and a distorted one (per-pixel rays).
  CameraModel distorted = tum3_camera();
  distorted.k1 = 0.26, distorted.k2 = -0.83, distorted.p1 = -0.004, distorted.k3 = 1.16;
  for (const bool distort : {false, true}) {
    const CameraModel cam = distort ? distorted : tum3_camera();
    PlaneExtractor with(cam, PlaneExtractorOptions{}), without(cam, PlaneExtractorOptions{});
    without.set_avx2(false);
    long planes = 0, labelled_pixels = 0;
    for (int frame : {0, 17, 40}) {
      const cv::Mat depth = load_depth(frame);
      ASSERT_FALSE(depth.empty());
      cv::Mat la, lb;
      const std::vector<PlaneObservation> a = with.extract(depth, nullptr, &la);
      const std::vector<PlaneObservation> b = without.extract(depth, nullptr, &lb);
      ASSERT_EQ(a.size(), b.size()) << "frame " << frame << ", distorted " << distort;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const PlaneObservation &p = a[i], &q = b[i];
        const std::string at = "frame " + std::to_string(frame) + ", plane " + std::to_string(i);
        EXPECT_EQ(std::memcmp(&p.sums, &q.sums, sizeof p.sums), 0) << at;
        EXPECT_EQ(std::memcmp(p.n.data(), q.n.data(), sizeof(double) * 3), 0) << at;
        EXPECT_EQ(std::memcmp(&p.d, &q.d, sizeof p.d), 0) << at;
        EXPECT_EQ(std::memcmp(p.cov_nd.data(), q.cov_nd.data(), sizeof(double) * 16), 0) << at;
        EXPECT_EQ(p.blocks, q.blocks) << at;
        ASSERT_EQ(p.hull.size(), q.hull.size()) << at;
        for (std::size_t c = 0; c < p.hull.size(); ++c) EXPECT_EQ(p.hull[c], q.hull[c]) << at << ", corner " << c;
      }
      EXPECT_EQ(cv::countNonZero(la != lb), 0) << "frame " << frame;
      planes += static_cast<long>(a.size());
      labelled_pixels += cv::countNonZero(la >= 0);
    }
    EXPECT_GE(planes, 9) << "distorted " << distort;  // the floor and two cabinet faces, three times
    EXPECT_GT(labelled_pixels, 100000);
  }
}

}  // namespace
}  // namespace pgdvio
