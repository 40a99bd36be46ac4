// AHC plane extraction on rendered depth of a known room: planes, parameters and pixel labels
// against the simulator's truth (planes_gt / plane_id).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <numbers>

#include "pgdvio/core/options.hpp"
#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/trajectory.hpp"

namespace pgdvio {
namespace {

/// A 5 m x 4 m room with one box; the camera sees two walls, the floor and two box faces.
sim::Scene room(bool noise, bool distortion = false) {
  const std::string yaml =
      "name: planes_room\n"
      "seed: 3\n"
      "floor_z: 0.0\n"
      "ceiling_z: 2.6\n"
      "walls:\n"
      "  - {from: [0, 0], to: [5, 0], texture: brick}\n"
      "  - {from: [5, 0], to: [5, 4], texture: poster}\n"
      "  - {from: [5, 4], to: [0, 4], texture: wood}\n"
      "  - {from: [0, 4], to: [0, 0], texture: plain}\n"
      "boxes:\n"
      "  - {min: [3.0, 1.2, 0.0], max: [3.8, 2.2, 0.9], texture: wood}\n"
      "trajectory:\n"
      "  kind: wheeled\n"
      "  waypoints: [[1, 1], [2, 1], [2, 3], [1, 3], [1, 1]]\n"
      "  speed: 0.5\n"
      "sensors: {depth: {noise: " + std::string(noise ? "true" : "false") + "}, camera: {distortion: " +
      (distortion ? "true" : "false") + "}}\n";
  return sim::parse_scene(yaml, "planes_room.yaml");
}

struct View {
  Eigen::Matrix3d R_CtoG;
  Eigen::Vector3d p_CinG;
};

/// Camera at (x, y, z) in the scene with yaw (about z) and pitch (positive looks down), degrees.
View view(double x, double y, double z, double yaw_deg, double pitch_deg) {
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d R_BtoG = (Eigen::AngleAxisd(yaw_deg * k, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(pitch_deg * k, Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
  return {R_BtoG * sim::R_CtoB(), Eigen::Vector3d(x, y, z)};
}

struct Truth {
  Eigen::Vector3d n;  // in {C}, n·x = d, d ≥ 0
  double d;
};

Truth plane_in_camera(const sim::PlaneGt& p, const View& v) {
  Truth t{v.R_CtoG.transpose() * p.n, p.d - p.n.dot(v.p_CinG)};
  if (t.d < 0) t.n = -t.n, t.d = -t.d;
  return t;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

struct Result {
  double worst_angle_deg = 0.0, worst_d = 0.0;  // of the largest plane found for each truth plane
  double precision = 1.0;        // pixel-weighted over the planes matched to big truth planes
  double worst_precision = 1.0;  // over those planes with at least `min_pixels` pixels
  double worst_recall = 1.0;     // over the big truth planes
  int big_planes = 0, fragments = 0;  // fragments: further planes matched to a truth plane
  double hull_ratio_min = 1e9;  // hull area / pixel footprint area
  int outside_hull = 0;         // member pixels whose ray meets the plane > 1 cm outside its hull
};

/// Shoelace area of a polygon.
double polygon_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& q = p[(i + 1) % p.size()];
    a += p[i].x() * q.y() - q.x() * p[i].y();
  }
  return 0.5 * a;  // positive when counter-clockwise
}

/// Member pixels of plane k whose ray meets the plane over 1 cm outside its hull.
int pixels_outside_hull(const PlaneObservation& o, int k, const cv::Mat& labels, const cv::Mat& depth,
                        const CameraModel& cam) {
  std::vector<cv::Point2f> hull;
  for (std::size_t i = 0; i < o.hull.size(); ++i) {
    EXPECT_NEAR(o.n.dot(o.hull_point(i)), o.d, 1e-9);  // hull corners lie in the plane
    hull.emplace_back(static_cast<float>(o.hull[i].x()), static_cast<float>(o.hull[i].y()));
  }
  int outside = 0;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      if (labels.at<int>(y, x) != k) continue;
      const Eigen::Vector3d r = cam.unproject(Eigen::Vector2d(x, y), 1.0);  // ray at z = 1
      const Eigen::Vector3d q = r * (o.d / o.n.dot(r)) - o.Pi_C;              // meets the plane
      const cv::Point2f uv(static_cast<float>(q.dot(o.axis_u)), static_cast<float>(q.dot(o.axis_v)));
      outside += cv::pointPolygonTest(hull, uv, true) < -0.01;
    }
  return outside;
}

/// Extracts planes from one view and scores them against the truth. A truth plane with at least
/// `min_pixels` measured pixels is big and must be found: some extracted plane has most of its
/// labelled pixels on it (matched). Precision: share of a matched plane's pixels that lie on its
/// truth plane; recall: share of a truth plane's measured pixels labelled with a plane matched to it.
Result score_view(const sim::Scene& scene, const View& v, bool use_true_depth, int min_pixels,
                  const PlaneExtractorOptions& opt = {}) {
  const sim::SceneGeometry geo(scene, Eigen::Vector3d::Zero());
  const CameraModel cam = sim::cid_sims_calibration(scene.sensors).camera;
  const sim::Renderer renderer(geo, cam, scene.sensors, 11);
  const sim::RenderedFrame f = renderer.render(v.R_CtoG, v.p_CinG, 0, true);
  const cv::Mat& depth = use_true_depth ? f.depth_true : f.depth;
  PlaneExtractor ex(cam, opt);
  cv::Mat labels;
  PlaneExtractorStats st;
  const std::vector<PlaneObservation> planes = ex.extract(depth, &st, &labels);
  // Pixel counts per (label, truth id) over pixels with measured depth.
  std::map<int, int> truth_px;
  std::vector<std::map<int, int>> votes(planes.size());
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      if (!(z >= opt.min_depth && z <= opt.max_depth)) continue;
      const int id = f.plane_id.at<int>(y, x);
      ++truth_px[id];
      const int l = labels.at<int>(y, x);
      if (l >= 0) ++votes[l][id];
    }
  std::vector<int> match(planes.size(), -2);
  std::vector<int> labelled(planes.size(), 0);
  for (std::size_t k = 0; k < planes.size(); ++k) {
    int best = 0;
    for (auto [id, c] : votes[k]) {
      labelled[k] += c;
      if (c > best) best = c, match[k] = id;
    }
    EXPECT_EQ(labelled[k], planes[k].num_points) << "plane " << k;
  }
  Result r;
  long correct = 0, total = 0;
  for (auto [id, px] : truth_px) {
    if (id < 0 || px < min_pixels) continue;
    ++r.big_planes;
    const Truth t = plane_in_camera(geo.planes()[id], v);
    int found = 0, recalled = 0;
    for (std::size_t k = 0; k < planes.size(); ++k) {  // planes come largest first
      if (match[k] != id) continue;
      if (found++ == 0) {
        r.hull_ratio_min = std::min(r.hull_ratio_min, polygon_area(planes[k].hull) / planes[k].area);
        r.outside_hull += pixels_outside_hull(planes[k], static_cast<int>(k), labels, depth, cam);
        r.worst_angle_deg = std::max(r.worst_angle_deg, angle_deg(planes[k].n, t.n));
        r.worst_d = std::max(r.worst_d, std::abs(planes[k].d - t.d));
      } else {
        ++r.fragments;
      }
      recalled += votes[k][id];
      correct += votes[k][id];
      total += labelled[k];
      if (labelled[k] >= min_pixels)
        r.worst_precision = std::min(r.worst_precision, double(votes[k][id]) / labelled[k]);
    }
    EXPECT_GE(found, 1) << "truth plane " << id << " (" << geo.planes()[id].kind << ", " << px
                        << " px) not found";
    r.worst_recall = std::min(r.worst_recall, double(recalled) / px);
  }
  r.precision = total ? double(correct) / total : 0.0;
  return r;
}

const View kViews[] = {
    view(0.8, 2.0, 1.4, 0.0, 20.0),    // box front face at 2.2 m, far wall at 4.2 m, floor
    view(1.0, 0.8, 1.3, 35.0, 15.0),   // box front and side faces, two walls, floor
    view(4.2, 3.4, 1.6, -120.0, 35.0), // looking down onto the box top, floor, a wall
};

void print(const char* what, const Result& r) {
  std::printf("%s: planes %d fragments %d  angle %.4f deg  d %.5f m  precision %.4f (worst %.4f)  recall %.4f"
              "  hull/area >= %.3f, %d px outside\n",
              what, r.big_planes, r.fragments, r.worst_angle_deg, r.worst_d, r.precision, r.worst_precision,
              r.worst_recall, r.hull_ratio_min, r.outside_hull);
}

TEST(PlaneExtractorSim, ExactDepthFindsEveryBigPlane) {
  // Exact depth: each plane in one piece with its exact parameters. Pixels that miss are the
  // band along a crease within the refinement distance 2·√T_MSE(z) (≈ 2 cm at 2 m) of both
  // planes, and the image border the block grid leaves out.
  for (const View& v : kViews) {
    const Result r = score_view(room(false), v, /*use_true_depth=*/true, 3000);
    print("exact", r);
    EXPECT_GE(r.big_planes, 5);
    EXPECT_EQ(r.fragments, 0);
    EXPECT_LT(r.worst_angle_deg, 0.5);
    EXPECT_LT(r.worst_d, 0.005);
    EXPECT_GT(r.precision, 0.995);
    EXPECT_GT(r.worst_precision, 0.97);
    EXPECT_GT(r.worst_recall, 0.92);  // the smallest big plane (a 3200 px box top) loses its rim
    // The hull holds every member (occluded parts make it larger than the footprint, never
    // smaller but for the half-pixel rim the footprint adds around the pixel centres).
    EXPECT_EQ(r.outside_hull, 0);
    EXPECT_GT(r.hull_ratio_min, 0.95);
  }
}

TEST(PlaneExtractorSim, NoisyDepthFindsEveryBigPlane) {
  // The simulated sensor (Nguyen 2012: σ_z = 1.2 mm + 1.9 mm·(z − 0.4)² plus the incidence term
  // and lateral jitter) is noisier than the Kinect of Feng's tolerance (1.6 mm·z²), so the
  // tolerance follows it. Planes seen at grazing incidence (a 6000 px box side at ~75°) lose most
  // of their depth to the grazing holes and noise: "big" here is 8000 measured pixels. Walls at
  // 4-6 m (σ_z 2.6-5.6 cm) may leave small extra fragments near the 6 m range cut, whose
  // truncated noise tilts them; the bounds hold for the main plane of each surface. The worst d
  // is a side wall at 2 m seen at ~80° incidence (incidence noise term and lateral jitter).
  // Precision loses the crease bands: 2·√T_MSE(z) is ≈ 6 cm at 3 m with this tolerance.
  PlaneExtractorOptions opt;
  opt.mse_sigma = 2.5e-3;
  for (const View& v : kViews) {
    const Result r = score_view(room(true), v, /*use_true_depth=*/false, 8000, opt);
    print("noisy", r);
    EXPECT_GE(r.big_planes, 4);
    EXPECT_LE(r.fragments, 3);
    EXPECT_LT(r.worst_angle_deg, 1.0);
    EXPECT_LT(r.worst_d, 0.03);
    EXPECT_GT(r.precision, 0.975);
    EXPECT_GT(r.worst_precision, 0.94);
    EXPECT_GT(r.worst_recall, 0.85);
    EXPECT_EQ(r.outside_hull, 0);
  }
}

TEST(PlaneExtractorSim, ExactDepthWith20PixelBlocks) {
  // Coarser blocks need whole 20 px squares inside a face: "big" is 8000 px here (a 3500 px box
  // top is two or three such squares wide).
  PlaneExtractorOptions opt;
  opt.block_size = 20;
  for (const View& v : kViews) {
    const Result r = score_view(room(false), v, /*use_true_depth=*/true, 8000, opt);
    print("exact, 20 px", r);
    EXPECT_GE(r.big_planes, 4);
    EXPECT_LT(r.worst_angle_deg, 0.5);
    EXPECT_LT(r.worst_d, 0.006);
    EXPECT_GT(r.precision, 0.99);
    EXPECT_GT(r.worst_recall, 0.85);
    EXPECT_EQ(r.outside_hull, 0);
  }
}

TEST(PlaneExtractorSim, ExactDepthWithoutRefinement) {
  // Without the pixel refinement a block across a convex crease (no depth step) that fits within
  // the tolerance (≈ 1 cm RMS at 2 m) stays in the plane and tilts the final fit: d is off by up
  // to 2 cm, and recall is that of whole blocks.
  PlaneExtractorOptions opt;
  opt.refine = false;
  for (const View& v : kViews) {
    const Result r = score_view(room(false), v, /*use_true_depth=*/true, 3000, opt);
    print("exact, no refinement", r);
    EXPECT_GE(r.big_planes, 5);
    EXPECT_LT(r.worst_angle_deg, 0.6);
    EXPECT_LT(r.worst_d, 0.025);
    EXPECT_GT(r.precision, 0.985);
    EXPECT_GT(r.worst_recall, 0.65);
    EXPECT_EQ(r.outside_hull, 0);
  }
}

TEST(PlaneExtractorSim, ExactDepthThroughRadtanDistortion) {
  // The rays of a distorted camera are undistorted once in the ray table: same accuracy.
  for (const View& v : kViews) {
    const Result r = score_view(room(false, /*distortion=*/true), v, /*use_true_depth=*/true, 3000);
    print("exact, radtan", r);
    EXPECT_GE(r.big_planes, 5);
    EXPECT_EQ(r.fragments, 0);
    EXPECT_LT(r.worst_angle_deg, 0.5);
    EXPECT_LT(r.worst_d, 0.005);
    EXPECT_GT(r.precision, 0.995);
    EXPECT_GT(r.worst_recall, 0.92);
    EXPECT_EQ(r.outside_hull, 0);
  }
}

TEST(PlaneExtractorSim, OptionsListEveryFieldWithADoc) {
  const std::vector<OptionField> fields = list_options(PlaneExtractorOptions{});
  EXPECT_EQ(fields.size(), 16u);
  for (const OptionField& f : fields) EXPECT_FALSE(f.doc.empty()) << f.path;
}

TEST(PlaneExtractorSim, EmptyAndZeroDepthGiveNoPlanes) {
  const CameraModel cam = sim::cid_sims_calibration(room(false).sensors).camera;
  PlaneExtractor ex(cam, {});
  PlaneExtractorStats st;
  cv::Mat labels;
  EXPECT_TRUE(ex.extract(cv::Mat(), &st, &labels).empty());
  EXPECT_EQ(st.planes, 0);
  const cv::Mat zeros = cv::Mat::zeros(cam.height, cam.width, CV_32FC1);
  EXPECT_TRUE(ex.extract(zeros, &st, &labels).empty());
  EXPECT_EQ(st.blocks_missing, st.blocks_total);
  EXPECT_EQ(cv::countNonZero(labels >= 0), 0);
  const cv::Mat nans(cam.height, cam.width, CV_32FC1, cv::Scalar(std::nan("")));
  EXPECT_TRUE(extract_planes(nans, cam, {}).empty());
}

}  // namespace
}  // namespace pgdvio
