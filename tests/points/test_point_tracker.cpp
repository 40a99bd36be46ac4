#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <sstream>

#include "pgdvio/points/feature_database.hpp"
#include "pgdvio/points/point_tracker.hpp"

namespace pgdvio {
namespace {

namespace fs = std::filesystem;

CameraModel fr1_camera() {
  CameraModel c;
  c.fx = 517.3;
  c.fy = 516.5;
  c.cx = 318.6;
  c.cy = 255.3;
  return c;
}

// A textured image: random blobs, smoothed, so that FAST finds corners and KLT converges.
cv::Mat random_texture(int seed, int width = 720, int height = 560) {
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(128));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(0, width - 1), uy(0, height - 1), ur(3, 12), ug(0, 255);
  for (int i = 0; i < 1500; ++i)
    cv::rectangle(img, cv::Rect(ux(rng), uy(rng), ur(rng), ur(rng)), cv::Scalar(ug(rng)),
                  cv::FILLED);
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

RgbdFrame crop_frame(const cv::Mat& texture, int dx, int dy, Timestamp t) {
  RgbdFrame f;
  f.t = t;
  f.color = texture(cv::Rect(40 + dx, 40 + dy, 640, 480)).clone();
  f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
  return f;
}

CameraModel tracker_camera() { return fr1_camera(); }

TEST(PointTracker, FollowsAKnownImageShift) {
  const cv::Mat texture = random_texture(7);
  PointTracker tracker(fr1_camera());
  const FrameObservations a = tracker.track(crop_frame(texture, 0, 0, 0));
  ASSERT_EQ(a.points.size(), 200u);
  EXPECT_EQ(a.stats.detected, static_cast<int>(a.points.size()));
  EXPECT_EQ(a.stats.depth_valid, static_cast<int>(a.points.size()));
  // The content moves by (-6, -4) pixels when the crop window moves by (+6, +4).
  const FrameObservations b = tracker.track(crop_frame(texture, 6, 4, 33'000'000));
  std::map<FeatureId, Eigen::Vector2d> before;
  for (const auto& o : a.points) before[o.id] = o.pixel;
  int matched = 0;
  for (const auto& o : b.points) {
    const auto it = before.find(o.id);
    if (it == before.end()) continue;
    ++matched;
    // Exact where the KLT window lies inside both images (half window 10 px + the shift).
    if (!tracker_camera().in_image(o.pixel, 11.0) || !tracker_camera().in_image(it->second, 11.0))
      continue;
    EXPECT_LT((o.pixel - it->second - Eigen::Vector2d(-6, -4)).norm(), 0.2)
        << o.id << " at " << it->second.transpose();
  }
  EXPECT_GT(matched, 0.9 * a.points.size());
  // Corners keep their minimum distance.
  for (size_t i = 0; i < b.points.size(); ++i)
    for (size_t j = i + 1; j < b.points.size(); ++j)
      EXPECT_GT((b.points[i].pixel - b.points[j].pixel).norm(), 3.0);
}

TEST(EpipolarInliers, RejectsMatchesOffTheirEpipolarLines) {
  // Generic 3D structure seen from two poses through a distorted lens; every fifth match is moved
  // 8 px off its true position.
  CameraModel cam = fr1_camera();
  cam.k1 = -0.2;
  cam.k2 = 0.05;
  cam.p1 = 0.001;
  cam.p2 = -0.002;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-2.0, 2.0), uz(2.0, 6.0), ua(0.0, 6.283);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 1.0, 0.1).normalized())
                                .toRotationMatrix();
  const Eigen::Vector3d t(0.3, 0.05, 0.1);
  std::vector<Eigen::Vector2d> a, b;
  std::vector<bool> outlier;
  while (a.size() < 100) {
    const Eigen::Vector3d p(ux(rng), 0.7 * ux(rng), uz(rng));
    const auto pa = cam.project(p), pb = cam.project(R * p + t);
    if (!pa || !pb || !cam.in_image(*pa) || !cam.in_image(*pb)) continue;
    const bool out = a.size() % 5 == 0;
    const double ang = ua(rng);
    a.push_back(*pa);
    b.push_back(*pb + (out ? 8.0 : 0.0) * Eigen::Vector2d(std::cos(ang), std::sin(ang)));
    outlier.push_back(out);
  }
  const std::vector<bool> inlier = epipolar_inliers(cam, a, b, 1.0, 0.99);
  int missed = 0, dropped_good = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    missed += outlier[i] && inlier[i];
    dropped_good += !outlier[i] && !inlier[i];
  }
  // An 8 px shift along the epipolar line itself is invisible: allow one or two such.
  EXPECT_LE(missed, 2);
  EXPECT_EQ(dropped_good, 0);
  // Too few matches: nothing is rejected.
  const std::vector<Eigen::Vector2d> few_a(a.begin(), a.begin() + 7), few_b(b.begin(), b.begin() + 7);
  for (bool in : epipolar_inliers(cam, few_a, few_b, 1.0, 0.99)) EXPECT_TRUE(in);
}

TEST(PointTracker, IsDeterministic) {
  const cv::Mat texture = random_texture(3);
  auto run = [&] {
    PointTracker tracker(fr1_camera());
    std::vector<std::pair<FeatureId, Eigen::Vector2d>> all;
    for (int k = 0; k < 4; ++k)
      for (const auto& o : tracker.track(crop_frame(texture, 2 * k, k, k)).points)
        all.emplace_back(o.id, o.pixel);
    return all;
  };
  EXPECT_EQ(run(), run());
}

// --- the real fr1/desk fixture ---------------------------------------------------------------

struct FixtureFrame {
  double t;
  fs::path rgb, depth;
};

// associate.txt pairs some frames; the rest are paired with the nearest depth stamp, the same
// rule that produced the listed pairs (checked below).
std::vector<FixtureFrame> load_fixture(const fs::path& dir) {
  auto stamps = [](const fs::path& d) {
    std::map<double, fs::path> m;
    for (const auto& e : fs::directory_iterator(d)) m[std::stod(e.path().stem().string())] = e.path();
    return m;
  };
  const auto rgb = stamps(dir / "rgb"), depth = stamps(dir / "depth");
  std::vector<FixtureFrame> frames;
  for (const auto& [t, path] : rgb) {
    auto best = depth.begin();
    for (auto it = depth.begin(); it != depth.end(); ++it)
      if (std::abs(it->first - t) < std::abs(best->first - t)) best = it;
    frames.push_back({t, path, best->second});
  }
  std::ifstream assoc(dir / "associate.txt");
  std::string line;
  while (std::getline(assoc, line)) {
    std::istringstream ss(line);
    double tr, td;
    std::string r, d;
    ss >> tr >> r >> td >> d;
    for (const auto& f : frames)
      if (f.rgb.filename() == fs::path(r).filename()) {
        EXPECT_EQ(f.depth.filename(), fs::path(d).filename());
      }
  }
  return frames;
}

TEST(PointTracker, TracksRealFr1DeskWithDepth) {
  const fs::path dir = fs::path(PGDVIO_SHARED_DATA) / "tum_fr1_desk_9frames";
  if (!fs::exists(dir)) GTEST_SKIP() << "fixture " << dir << " absent";
  const auto frames = load_fixture(dir);
  ASSERT_EQ(frames.size(), 9u);
  PointTracker tracker(fr1_camera());
  FeatureDatabase db;
  int observations = 0, with_depth = 0;
  std::set<FeatureId> first_ids;
  size_t survivors = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    RgbdFrame f;
    f.t = static_cast<Timestamp>(frames[k].t * 1e9);
    f.color = cv::imread(frames[k].rgb.string(), cv::IMREAD_COLOR);
    cv::Mat raw = cv::imread(frames[k].depth.string(), cv::IMREAD_ANYDEPTH);
    ASSERT_FALSE(f.color.empty());
    ASSERT_EQ(raw.type(), CV_16UC1);
    raw.convertTo(f.depth, CV_32FC1, 1.0 / 5000.0);
    const FrameObservations obs = tracker.track(f);
    db.add(obs);
    observations += static_cast<int>(obs.points.size());
    with_depth += obs.stats.depth_valid;
    EXPECT_GE(obs.points.size(), 190u) << "frame " << k;
    if (k == 0) {
      for (const auto& o : obs.points) first_ids.insert(o.id);
    } else {
      EXPECT_GT(obs.stats.tracked, 0.7 * obs.points.size()) << "frame " << k;
    }
    if (std::getenv("PGDVIO_VERBOSE")) std::printf("frame %zu: %zu features, tracked %d, lost klt %d fb %d ransac %d, depth %d "
                "missing %d range %d edge %d\n", k, obs.points.size(), obs.stats.tracked,
                obs.stats.lost_klt, obs.stats.lost_fb, obs.stats.lost_ransac, obs.stats.depth_valid,
                obs.stats.depth_missing, obs.stats.depth_out_of_range, obs.stats.depth_discontinuous);
    if (k + 1 == frames.size())
      for (const auto& o : obs.points) survivors += first_ids.count(o.id);
  }
  // fr1/desk moves fast (motion blur) yet a good share of the first corners survive all 9 frames.
  EXPECT_GT(survivors, 0.3 * first_ids.size());
  EXPECT_GT(with_depth, 0.7 * observations);
  size_t long_tracks = 0;
  for (const auto& [id, track] : db.tracks()) long_tracks += track.size() == frames.size();
  EXPECT_EQ(long_tracks, survivors);
}

TEST(FeatureDatabase, KeepsHistoryAndForgets) {
  FeatureDatabase db;
  auto frame = [](Timestamp t, std::vector<FeatureId> ids) {
    FrameObservations f;
    f.t = t;
    for (FeatureId id : ids) f.points.push_back({id, {1.0 * id, 2.0}, {0, 0}, 0.0});
    return f;
  };
  db.add(frame(10, {0, 1, 2}));
  db.add(frame(20, {0, 2, 3}));
  db.add(frame(30, {0, 3}));
  EXPECT_EQ(db.find(0)->size(), 3u);
  EXPECT_EQ(db.lost_at(30), (std::vector<FeatureId>{1, 2}));
  EXPECT_EQ(db.seen_at(30, 2), (std::vector<FeatureId>{0, 3}));
  EXPECT_EQ(db.seen_at(30, 3), (std::vector<FeatureId>{0}));
  db.erase_before(20);
  EXPECT_EQ(db.find(1), nullptr);
  EXPECT_EQ(db.find(0)->times.front(), 20);
  EXPECT_EQ(db.find(0)->observations.size(), 2u);
  db.erase(0);
  EXPECT_EQ(db.size(), 2u);
}

}  // namespace
}  // namespace pgdvio
