#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/points/reference_patch.hpp"
#include "plain_tracker.hpp"

namespace pgdvio {
namespace {

// Random blobs, smoothed: corners for FAST, gradients for the alignment.
cv::Mat blobs(int seed, int width, int height) {
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(128));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(0, width - 1), uy(0, height - 1), ur(3, 12), ug(0, 255);
  for (int i = 0; i < width * height / 200; ++i)
    cv::rectangle(img, cv::Rect(ux(rng), uy(rng), ur(rng), ur(rng)), cv::Scalar(ug(rng)), cv::FILLED);
  cv::GaussianBlur(img, img, cv::Size(9, 9), 2.0);
  return img;
}

/// `img` moved by `shift` pixels (content at x appears at x + shift), times `gain` plus `offset`.
cv::Mat moved(const cv::Mat& img, const Eigen::Vector2d& shift, double gain = 1.0, double offset = 0.0) {
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, shift.x(), 0, 1, shift.y());
  cv::Mat out;
  cv::warpAffine(img, out, M, img.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  out.convertTo(out, CV_8UC1, gain, offset);
  return out;
}

/// A pinhole 400 x 300 camera, f = 300 px, for the tracker tests.
CameraModel camera_400x300() {
  CameraModel cam;
  cam.fx = cam.fy = 300;
  cam.cx = 199.5;
  cam.cy = 149.5;
  cam.width = 400;
  cam.height = 300;
  return cam;
}

TEST(ReferencePatch, FindsASubPixelShiftUnderAGainAndOffsetChange) {
  const cv::Mat a = blobs(3, 320, 240);
  const Eigen::Vector2d shift(2.3, -1.7);
  const cv::Mat b = moved(a, shift, 0.8, 25.0);  // darker and lifted: an exposure change
  int checked = 0;
  double sum2 = 0.0;
  // At corners, as the tracker uses it (a weakly textured window is pulled around by the
  // interpolation's own error).
  std::vector<cv::KeyPoint> corners;
  cv::FAST(a, corners, 20, true);
  for (const cv::KeyPoint& c : corners) {
    const Eigen::Vector2d p(std::round(c.pt.x), std::round(c.pt.y));
    if (p.x() < 30 || p.y() < 30 || p.x() > a.cols - 30 || p.y() > a.rows - 30) continue;
    const ReferencePatch ref(a, p, 7);
    if (!ref.valid()) continue;
    // Started 0.8 px off, as frame-to-frame KLT would leave it after a few frames of drift.
    const auto r = ref.align(b, p + shift + Eigen::Vector2d(0.6, -0.5));
    ASSERT_TRUE(r);
    // Bilinear interpolation of the new image (the template sits on whole pixels) leaves a few
    // hundredths of a pixel, as in KLT.
    EXPECT_LT((r->pixel - (p + shift)).norm(), 0.15) << p.transpose();
    EXPECT_GT(r->ncc, 0.98);
    sum2 += (r->pixel - (p + shift)).squaredNorm();
    ++checked;
  }
  EXPECT_GT(checked, 50);
  EXPECT_LT(std::sqrt(sum2 / checked), 0.08);
}

TEST(ReferencePatch, RefusesAFlatWindowAndOneAtTheBorder) {
  const cv::Mat flat(100, 100, CV_8UC1, cv::Scalar(90));
  EXPECT_FALSE(ReferencePatch(flat, {50, 50}, 7).valid());
  cv::Mat stripes(100, 100, CV_8UC1);
  for (int x = 0; x < 100; ++x) stripes.col(x).setTo(cv::Scalar(x % 8 < 4 ? 40 : 200));
  cv::GaussianBlur(stripes, stripes, cv::Size(5, 5), 1.0);
  EXPECT_FALSE(ReferencePatch(stripes, {50, 50}, 7).valid());  // one direction only: aperture problem
  const cv::Mat tex = blobs(5, 100, 100);
  EXPECT_FALSE(ReferencePatch(tex, {4, 50}, 7).valid());
  const ReferencePatch ok(tex, {50, 50}, 7);
  ASSERT_TRUE(ok.valid());
  EXPECT_FALSE(ok.align(tex, {95, 50}));  // the window would leave the image
}

// Frame-to-frame KLT adds its per-frame error up along a track; aligning against the first
// window does not. The scene slides by a sub-pixel step per frame with fresh noise each frame;
// the true pixel of every track is known.
TEST(PointTracker, ReferenceAlignmentKeepsTheErrorOfLongTracksBounded) {
  const cv::Mat texture = blobs(11, 480, 360);
  const CameraModel cam = camera_400x300();
  const Eigen::Vector2d step(0.37, 0.23);
  constexpr int kFrames = 60;
  const auto run = [&](bool reference) {
    TrackerOptions o = testing::plain_tracker();
    o.reference_align = reference;
    o.use_ransac = false;  // a pure translation: every match fits, and RANSAC needs no testing here
    PointTracker tracker(cam, o);
    std::map<FeatureId, Eigen::Vector2d> first;
    std::mt19937 rng(1);
    std::normal_distribution<float> noise(0.0f, 6.0f);
    double sum2 = 0.0;
    int n = 0;
    for (int k = 0; k < kFrames; ++k) {
      const Eigen::Vector2d shift = k * step;
      cv::Mat img = moved(texture, shift)(cv::Rect(40, 30, cam.width, cam.height)).clone();
      cv::Mat nz(img.size(), CV_32FC1);
      for (int i = 0; i < nz.rows * nz.cols; ++i) nz.at<float>(i) = noise(rng);
      img.convertTo(img, CV_32FC1);
      img += nz;
      img.convertTo(img, CV_8UC1);
      RgbdFrame f;
      f.t = k * 33'333'333LL;
      f.color = img;
      const FrameObservations obs = tracker.track(f);
      for (const PointObservation& p : obs.points) {
        if (k == 0) first[p.id] = p.pixel;  // where the content under it sits at zero shift
        if (k != kFrames - 1) continue;
        const auto it = first.find(p.id);
        if (it == first.end()) continue;  // tracks alive since the first frame only
        sum2 += (p.pixel - shift - it->second).squaredNorm();
        ++n;
      }
    }
    EXPECT_GT(n, 100);
    return std::sqrt(sum2 / n);
  };
  const double klt = run(false), ref = run(true);
  std::printf("pixel error after %d frames, RMS: frame to frame %.3f px, against the first window %.3f px\n",
              kFrames - 1, klt, ref);
  EXPECT_LT(ref, 0.25);
  EXPECT_LT(ref, 0.5 * klt);
}

/// `img` (8 bit) plus a draw of `noise` per pixel, in row-major order.
void add_noise(cv::Mat& img, std::mt19937& rng, std::normal_distribution<float>& noise) {
  cv::Mat f;
  img.convertTo(f, CV_32FC1);
  for (int i = 0; i < f.rows * f.cols; ++i) f.at<float>(i) += noise(rng);
  f.convertTo(img, CV_8UC1);
}

/// The turning image's map at frame k: 1.5 deg of roll a frame about the 400 x 300 image's centre.
cv::Mat roll(int k) { return cv::getRotationMatrix2D(cv::Point2f(199.5f, 149.5f), 1.5 * k, 1.0); }

/// Frame k (30 Hz) of the turning image: `texture` moved by M, plus a draw of `noise` per pixel
/// when given.
RgbdFrame rolled_frame(const cv::Mat& texture, const cv::Mat& M, int k, std::mt19937* rng = nullptr,
                       std::normal_distribution<float>* noise = nullptr) {
  cv::Mat img;
  cv::warpAffine(texture, img, M, texture.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  if (rng && noise) add_noise(img, *rng, *noise);
  RgbdFrame f;
  f.t = k * 33'333'333LL;
  f.color = img;
  return f;
}

/// `p` moved by the 2 x 3 affine map M (as cv::warpAffine moves image content).
Eigen::Vector2d affine(const cv::Mat& M, const Eigen::Vector2d& p) {
  return {M.at<double>(0, 0) * p.x() + M.at<double>(0, 1) * p.y() + M.at<double>(0, 2),
          M.at<double>(1, 0) * p.x() + M.at<double>(1, 1) * p.y() + M.at<double>(1, 2)};
}

/// A FAST corner p of an image within `radius` of `centre`, and q = M p, where the warp M puts it
/// in the second image: only those whose q lies 30 px inside that image.
struct WarpedCorner {
  Eigen::Vector2d p, q;
};
std::vector<WarpedCorner> warped_corners(const cv::Mat& a, const cv::Mat& M, const Eigen::Vector2d& centre,
                                         double radius) {
  std::vector<cv::KeyPoint> corners;
  cv::FAST(a, corners, 20, true);
  std::vector<WarpedCorner> out;
  for (const cv::KeyPoint& c : corners) {
    const Eigen::Vector2d p(std::round(c.pt.x), std::round(c.pt.y));
    const Eigen::Vector2d q = affine(M, p);
    if ((p - centre).norm() > radius || q.x() < 30 || q.y() < 30 || q.x() > a.cols - 30 || q.y() > a.rows - 30)
      continue;
    out.push_back({p, q});
  }
  return out;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The similarity warp: ∂W/∂p against central differences at a general p, and the group
// operations the inverse-compositional update relies on.
TEST(SimilarityWarp, JacobianMatchesNumericalDifferentiation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector4d p(5 * u(rng), 5 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    const Eigen::Vector2d x(7 * u(rng), 7 * u(rng));
    const Eigen::Matrix<double, 2, 4> J = SimilarityWarp::jacobian(x);
    constexpr double h = 1e-6;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d dp = Eigen::Vector4d::Zero();
      dp(k) = h;
      const Eigen::Vector2d numeric =
          (SimilarityWarp::from_params(p + dp)(x) - SimilarityWarp::from_params(p - dp)(x)) / (2 * h);
      EXPECT_LT((J.col(k) - numeric).norm(), 1e-8) << "parameter " << k;
    }
    const SimilarityWarp W = SimilarityWarp::from_params(p);
    EXPECT_LT((W.compose(W.inverse())(x) - x).norm(), 1e-12);
    EXPECT_LT((W.inverse().compose(W)(x) - x).norm(), 1e-12);
    EXPECT_LT((SimilarityWarp::from_params(W.params()).A - W.A).norm(), 1e-15);
  }
  const SimilarityWarp r = SimilarityWarp::from({3.0, -2.0}, 0.26, 1.25);
  EXPECT_NEAR(r.angle(), 0.26, 1e-12);
  EXPECT_NEAR(r.scale(), 1.25, 1e-12);
  EXPECT_LT((r(Eigen::Vector2d(1.0, 0.0)) - Eigen::Vector2d(3.0 + 1.25 * std::cos(0.26), -2.0 + 1.25 * std::sin(0.26))).norm(),
            1e-12);
}

// A camera that rolls by 15° and approaches the surface by a fifth turns and enlarges the
// patch against its first look. The second image is the first rotated by 15° and scaled by 1.25
// about a point off the image centre, under an exposure change; at FAST corners the similarity
// alignment, started 0.8 px off with no rotation or scale, finds the true pixel, where the
// translational one cannot. With the scale held (estimate_scale false) on a turn alone, the
// same.
TEST(ReferencePatch, SimilarityAlignsAPatchRotated15DegAndScaled125) {
  for (const bool estimate_scale : {true, false}) {
    SCOPED_TRACE(estimate_scale ? "rotation and scale" : "rotation alone");
    const cv::Mat a = blobs(3, 320, 240);
    const double angle_deg = 15.0, scale = estimate_scale ? 1.25 : 1.0;
    ReferenceAlignOptions options;
    options.estimate_scale = estimate_scale;
    // OpenCV's positive angle turns the image counter-clockwise on screen (y down): the template's
    // offset x appears at M x, whose angle in pixel coordinates is −15°.
    const cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(150.0f, 110.0f), angle_deg, scale);
    cv::Mat b;
    cv::warpAffine(a, b, M, a.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    b.convertTo(b, CV_8UC1, 0.8, 25.0);
    int checked = 0, translational_ok = 0;
    double sum2 = 0.0, sum2_translational = 0.0, worst = 0.0;
    std::vector<double> angles, scales;
    for (const auto& [p, q] : warped_corners(a, M, Eigen::Vector2d(150, 110), 70)) {
      const ReferencePatch ref(a, p, 7);
      if (!ref.valid() || !ref.similarity_valid()) continue;
      const Eigen::Vector2d start = q + Eigen::Vector2d(0.6, -0.5);
      const auto r = ref.align_similarity(b, {start, Eigen::Matrix2d::Identity()}, options);
      ASSERT_TRUE(r) << p.transpose();
      const double e = (r->pixel - q).norm();
      sum2 += e * e;
      worst = std::max(worst, e);
      angles.push_back(std::atan2(r->A(1, 0), r->A(0, 0)) * 180.0 / M_PI);
      scales.push_back(std::hypot(r->A(0, 0), r->A(1, 0)));
      EXPECT_GT(r->ncc, 0.98);
      // The tracker's translational check: within 1 px of the start and correlating by 0.7.
      const auto t = ref.align(b, start);
      if (t && t->ncc >= 0.7 && (t->pixel - start).norm() <= 1.0) ++translational_ok;
      sum2_translational += t ? (t->pixel - q).squaredNorm() : 100.0;
      ++checked;
    }
    const double rms = std::sqrt(sum2 / checked), rms_t = std::sqrt(sum2_translational / checked);
    const double angle = median(angles), found_scale = median(scales);
    std::printf("15 deg, x%.2f: %d corners, similarity RMS %.4f px (worst %.4f), median angle %.2f deg, scale %.4f; "
                "translational RMS %.3f px, %d of them pass its checks\n",
                scale, checked, rms, worst, angle, found_scale, rms_t, translational_ok);
    EXPECT_GT(checked, 30);
    EXPECT_LT(rms, 0.05);
    // Rotation and scale rest on the window's outer pixels: a corner whose texture is all near
    // the centre pins them loosely (up to 0.08 in scale here) while its centre is still right.
    EXPECT_NEAR(angle, -angle_deg, 0.3);
    EXPECT_NEAR(found_scale, scale, 0.005);
    EXPECT_GT(rms_t, 0.2);  // far off where it converges at all
  }
}

// Nothing to rotate or scale: the similarity alignment finds no rotation or scale and the pixel
// the translational alignment finds (the shifted, re-exposed image of the first test).
TEST(ReferencePatch, SimilarityWithoutRotationOrScaleGivesTheTranslationalResult) {
  const cv::Mat a = blobs(3, 320, 240);
  const Eigen::Vector2d shift(2.3, -1.7);
  const cv::Mat b = moved(a, shift, 0.8, 25.0);
  std::vector<cv::KeyPoint> corners;
  cv::FAST(a, corners, 20, true);
  int checked = 0;
  double worst = 0.0;
  std::vector<double> angles, scales;
  for (const cv::KeyPoint& c : corners) {
    const Eigen::Vector2d p(std::round(c.pt.x), std::round(c.pt.y));
    if (p.x() < 30 || p.y() < 30 || p.x() > a.cols - 30 || p.y() > a.rows - 30) continue;
    const ReferencePatch ref(a, p, 7);
    if (!ref.valid() || !ref.similarity_valid()) continue;
    const Eigen::Vector2d start = p + shift + Eigen::Vector2d(0.6, -0.5);
    const auto t = ref.align(b, start);
    const auto s = ref.align_similarity(b, {start, Eigen::Matrix2d::Identity()});
    ASSERT_TRUE(t && s);
    angles.push_back(std::atan2(s->A(1, 0), s->A(0, 0)) * 180.0 / M_PI);
    scales.push_back(std::hypot(s->A(0, 0), s->A(1, 0)));
    worst = std::max(worst, (s->pixel - t->pixel).norm());
    EXPECT_LT((s->pixel - t->pixel).norm(), 0.05) << p.transpose();
    EXPECT_NEAR(s->ncc, t->ncc, 0.01);
    ++checked;
  }
  const double angle = median(angles), scale = median(scales);
  std::printf("pure shift: %d corners, similarity against translation at most %.4f px apart, median angle %.3f deg, "
              "scale %.4f\n", checked, worst, angle, scale);
  EXPECT_GT(checked, 50);
  EXPECT_LT(std::abs(angle), 0.1);
  // 1.0021 measured: the bilinear samples of the new image blur it a little, and a blurred blob
  // looks a little larger (0.015 px at the window's edge).
  EXPECT_NEAR(scale, 1.0, 0.005);
  // Started at identity, the warp has no rotation or scale to find: the very same pixel.
  const ReferencePatch ref(a, {160, 120}, 7);
  ASSERT_TRUE(ref.valid() && ref.similarity_valid());
  const auto self = ref.align_similarity(a, {{160, 120}, Eigen::Matrix2d::Identity()});
  ASSERT_TRUE(self);
  EXPECT_LT((self->pixel - Eigen::Vector2d(160, 120)).norm(), 1e-6);
  EXPECT_LT((self->A - Eigen::Matrix2d::Identity()).norm(), 1e-6);
}

// reference_anchor: the same alignment, but a track it loses goes on with KLT's pixel, marked
// anchor_lost, where reference_align ends it. The image turns 1.5° a frame about its centre:
// frame-to-frame KLT follows that, the translational first window does not once it has turned
// far enough.
TEST(PointTracker, ReferenceAnchorKeepsTheTracksItLosesAndMarksThem) {
  const cv::Mat texture = blobs(13, 400, 300);
  const CameraModel cam = camera_400x300();
  constexpr int kFrames = 25;
  struct Count {
    int first_alive = 0, first_lost = 0;  // tracks from frame 0 in the last frame
    int early_lost = 0, early = 0;        // their observations in frames 1-3
  };
  const auto run = [&](bool anchor) {
    TrackerOptions o = testing::plain_tracker();
    (anchor ? o.reference_anchor : o.reference_align) = true;
    o.use_ransac = false;  // the rotation is no rigid 3D motion RANSAC would need to check here
    PointTracker tracker(cam, o);
    std::map<FeatureId, bool> first;
    Count c;
    for (int k = 0; k < kFrames; ++k) {
      const RgbdFrame f = rolled_frame(texture, roll(k), k);
      const FrameObservations obs = tracker.track(f);
      for (const PointObservation& p : obs.points) {
        if (k == 0) first[p.id] = true;
        if (!first.count(p.id)) continue;
        if (k >= 1 && k <= 3) {
          ++c.early;
          c.early_lost += p.anchor_lost;
        }
        if (k == kFrames - 1) {
          ++c.first_alive;
          c.first_lost += p.anchor_lost;
        }
      }
    }
    return c;
  };
  const Count anchor = run(true), align = run(false);
  std::printf("after %d frames (36 deg): reference_anchor keeps %d of the first frame's tracks (%d of them "
              "unanchored), reference_align %d; unanchored in frames 1-3: %d of %d\n",
              kFrames - 1, anchor.first_alive, anchor.first_lost, align.first_alive, anchor.early_lost, anchor.early);
  // Measured: 149 kept, 30 of them unanchored; reference_align 119; 12 of 517 in frames 1-3.
  // While anchored a track has the same pixel in both modes, so the anchored ones are exactly
  // those reference_align keeps; the unanchored ones are those it ends.
  EXPECT_EQ(anchor.first_alive - anchor.first_lost, align.first_alive);
  EXPECT_GE(anchor.first_lost, 20);                      // the turned windows lost them
  EXPECT_LT(anchor.early_lost, anchor.early / 10 + 1);  // barely turned: still anchored
  EXPECT_EQ(align.first_lost, 0);                       // reference_align never marks: it ends tracks
}

// reference_similarity on the same turning image: the window turns with the track (started
// each frame from its last warp), so the tracks the translational alignment ends at 36° live
// on, each at its true pixel, where frame-to-frame KLT's pixel has wandered.
TEST(PointTracker, ReferenceSimilarityKeepsTracksThroughARoll) {
  const cv::Mat texture = blobs(13, 400, 300);
  const CameraModel cam = camera_400x300();
  constexpr int kFrames = 25;
  struct Result {
    int alive = 0;       // tracks from frame 0 in the last frame (within 130 px of the centre)
    double rms = 0.0;    // their pixel error there, px
  };
  const auto run = [&](bool align, bool similarity) {
    TrackerOptions o;
    o.reference_align = align;
    o.reference_similarity = similarity;
    o.use_ransac = false;
    PointTracker tracker(cam, o);
    std::map<FeatureId, Eigen::Vector2d> first;
    Result r;
    double sum2 = 0.0;
    std::mt19937 rng(2);
    std::normal_distribution<float> noise(0.0f, 2.0f);
    for (int k = 0; k < kFrames; ++k) {
      const cv::Mat M = roll(k);
      const RgbdFrame fr = rolled_frame(texture, M, k, &rng, &noise);
      for (const PointObservation& p : tracker.track(fr).points) {
        if (k == 0) first[p.id] = p.pixel;
        if (k != kFrames - 1) continue;
        const auto it = first.find(p.id);
        if (it == first.end()) continue;
        const Eigen::Vector2d& q0 = it->second;
        // Within the disc that stays in the texture as it turns: outside it the reflected
        // border, which does not turn with the rest, enters the window.
        if ((q0 - Eigen::Vector2d(199.5, 149.5)).norm() > 130.0) continue;
        const Eigen::Vector2d q = affine(M, q0);
        sum2 += (p.pixel - q).squaredNorm();
        ++r.alive;
      }
    }
    r.rms = std::sqrt(sum2 / std::max(1, r.alive));
    return r;
  };
  const Result klt = run(false, false), translation = run(true, false), similarity = run(true, true);
  std::printf("after %d frames (36 deg) the first frame's tracks: KLT %d (RMS %.3f px), translational alignment "
              "%d (%.3f px), similarity %d (%.3f px)\n",
              kFrames - 1, klt.alive, klt.rms, translation.alive, translation.rms, similarity.alive, similarity.rms);
  // Measured: KLT 95 (1.79 px), translational 84 (2.24 px), similarity 95 (0.064 px).
  EXPECT_GE(similarity.alive, klt.alive * 95 / 100);
  EXPECT_GE(similarity.alive, translation.alive + 8);
  EXPECT_LT(similarity.rms, 0.15);
  EXPECT_LT(similarity.rms, 0.1 * klt.rms);
}

// anchor_klt_pixel: the same alignment carried apart from KLT's pixel. On the turning image the
// tracker keeps exactly KLT's tracks at KLT's very pixels (what the MSCKF sees), and each
// anchored track's anchor pixel sits at the true pixel of its first window; a translational
// anchor the roll loses is taken anew (reanchor) on the same track.
TEST(PointTracker, AnchorKeptApartFromKltsPixel) {
  const cv::Mat texture = blobs(13, 400, 300);
  const CameraModel cam = camera_400x300();
  constexpr int kFrames = 25;
  struct Result {
    std::map<FeatureId, Eigen::Vector2d> last;  // KLT's pixel in the last frame, by id
    int anchored = 0;                           // first-frame tracks anchored there (within the disc)
    double anchor_rms = 0.0, klt_rms = 0.0;     // their anchor's and KLT's pixel error, px
    int reanchored = 0;                         // first-frame tracks on a later anchor at the end
    int lost_events = 0;
  };
  const auto run = [&](bool anchor, bool similarity, bool reanchor) {
    TrackerOptions o = testing::plain_tracker();
    o.reference_anchor = o.anchor_klt_pixel = anchor;
    o.reference_similarity = similarity;
    o.reanchor = reanchor;
    o.use_ransac = false;
    PointTracker tracker(cam, o);
    std::map<FeatureId, Eigen::Vector2d> first;
    Result r;
    double a2 = 0.0, k2 = 0.0;
    std::mt19937 rng(2);
    std::normal_distribution<float> noise(0.0f, 2.0f);
    for (int k = 0; k < kFrames; ++k) {
      const cv::Mat M = roll(k);
      const RgbdFrame fr = rolled_frame(texture, M, k, &rng, &noise);
      const FrameObservations obs = tracker.track(fr);
      r.lost_events += obs.stats.anchor_lost;
      for (const PointObservation& p : obs.points) {
        EXPECT_EQ(p.anchor.has_value(), anchor);
        if (k == 0) first[p.id] = p.pixel;
        if (k != kFrames - 1) continue;
        r.last[p.id] = p.pixel;
        const auto it = first.find(p.id);
        if (it == first.end() || !p.anchor) continue;
        if (p.anchor->epoch > 0) ++r.reanchored;
        if (!p.anchor->valid || p.anchor->epoch > 0) continue;
        if ((it->second - Eigen::Vector2d(199.5, 149.5)).norm() > 130.0) continue;  // see above
        const Eigen::Vector2d q = affine(M, it->second);
        a2 += (p.anchor->pixel - q).squaredNorm();
        k2 += (p.pixel - q).squaredNorm();
        ++r.anchored;
      }
    }
    r.anchor_rms = std::sqrt(a2 / std::max(1, r.anchored));
    r.klt_rms = std::sqrt(k2 / std::max(1, r.anchored));
    return r;
  };
  const Result klt = run(false, true, false), similarity = run(true, true, false), translation = run(true, false, true);
  std::printf("after %d frames (36 deg): KLT %zu tracks; similarity anchors: %zu tracks, %d anchored from frame 0 "
              "(anchor %.3f px, KLT %.3f px off); translational with reanchor: %zu tracks, %d anchors lost, %d of the "
              "first frame's tracks on a new anchor\n",
              kFrames - 1, klt.last.size(), similarity.last.size(), similarity.anchored, similarity.anchor_rms,
              similarity.klt_rms, translation.last.size(), translation.lost_events, translation.reanchored);
  // Every track and pixel as without any alignment.
  EXPECT_EQ(similarity.last, klt.last);
  EXPECT_EQ(translation.last, klt.last);
  EXPECT_GE(similarity.anchored, 80);
  EXPECT_LT(similarity.anchor_rms, 0.15);
  EXPECT_LT(similarity.anchor_rms, 0.1 * similarity.klt_rms);
  EXPECT_GE(translation.lost_events, 20);
  EXPECT_GE(translation.reanchored, 20);
}

// reference_anchor's own mode with reanchor and anchor_misses on the same turning image: the
// anchor is the track's pixel while it holds; a track whose anchor the roll loses takes a new one
// (the next epoch), and letting the alignment miss 3 frames in a row loses fewer anchors.
TEST(PointTracker, ReferenceAnchorTakesANewAnchorAndToleratesMisses) {
  const cv::Mat texture = blobs(13, 400, 300);
  const CameraModel cam = camera_400x300();
  constexpr int kFrames = 25;
  struct Result {
    int lost = 0, missed = 0, reanchored = 0, later_epoch = 0, valid = 0;
  };
  const auto run = [&](bool reanchor, int misses) {
    TrackerOptions o = testing::plain_tracker();
    o.reference_anchor = true;
    o.reanchor = reanchor;
    o.anchor_misses = misses;
    o.use_ransac = false;
    PointTracker tracker(cam, o);
    Result r;
    std::mt19937 rng(2);
    std::normal_distribution<float> noise(0.0f, 2.0f);
    for (int k = 0; k < kFrames; ++k) {
      const FrameObservations obs = tracker.track(rolled_frame(texture, roll(k), k, &rng, &noise));
      r.lost += obs.stats.anchor_lost;
      r.missed += obs.stats.anchor_missed;
      r.reanchored += obs.stats.reanchored;
      for (const PointObservation& p : obs.points) {
        EXPECT_TRUE(p.anchor.has_value());
        if (!p.anchor) continue;
        EXPECT_EQ(p.anchor->valid && !p.anchor_lost, p.anchor->valid);
        if (p.anchor->valid) {
          ++r.valid;
          EXPECT_EQ(p.anchor->pixel, p.pixel);  // the track's own pixel in this mode
        }
        r.later_epoch += k == kFrames - 1 && p.anchor->epoch > 0;
      }
    }
    return r;
  };
  const Result plain = run(false, 0), again = run(true, 0), tolerant = run(false, 3);
  std::printf("anchors lost: %d (%d re-taken with reanchor, %d tracks on a later anchor at the end); with 3 misses "
              "allowed %d lost, %d missed frames\n",
              plain.lost, again.reanchored, again.later_epoch, tolerant.lost, tolerant.missed);
  EXPECT_EQ(plain.reanchored, 0);
  EXPECT_GE(again.reanchored, 20);
  EXPECT_GE(again.later_epoch, 20);
  EXPECT_GT(tolerant.missed, 0);
  EXPECT_LT(tolerant.lost, plain.lost);
}

// ScalePrior: the second image is the first scaled by 1.15 about a point, under heavy noise
// (σ 25 grey levels), and the alignment starts at scale 1 (the last frame's). From the image alone
// the noise lets the windows' scale wander; with a prior at the true scale (σ 0.02, what
// scale_prior predicts from the depth and the motion) it holds, the centre as well.
TEST(ReferencePatch, ScalePriorHoldsTheScaleOfANoisyWindow) {
  const cv::Mat a = blobs(3, 320, 240);
  const double scale = 1.15;
  const cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(160.0f, 120.0f), 0.0, scale);
  cv::Mat b;
  cv::warpAffine(a, b, M, a.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0f, 25.0f);
  add_noise(b, rng, noise);
  const ScalePrior prior{std::log(scale), 0.02};
  std::vector<double> err_with, err_without;
  double sum2_with = 0.0, sum2_without = 0.0;
  for (const auto& [p, q] : warped_corners(a, M, Eigen::Vector2d(160, 120), 80)) {
    const ReferencePatch ref(a, p, 7);
    if (!ref.valid() || !ref.similarity_valid()) continue;
    const SimilarityWarp start{q + Eigen::Vector2d(0.4, -0.3), Eigen::Matrix2d::Identity()};
    const auto with = ref.align_similarity(b, start, {}, &prior);
    const auto without = ref.align_similarity(b, start);
    if (!with || !without) continue;
    err_with.push_back(std::abs(std::log(std::hypot(with->A(0, 0), with->A(1, 0)) / scale)));
    err_without.push_back(std::abs(std::log(std::hypot(without->A(0, 0), without->A(1, 0)) / scale)));
    sum2_with += (with->pixel - q).squaredNorm();
    sum2_without += (without->pixel - q).squaredNorm();
  }
  const int n = static_cast<int>(err_with.size());
  ASSERT_GT(n, 30);
  const double with_med = median(err_with), without_med = median(err_without);
  std::sort(err_with.begin(), err_with.end());
  std::sort(err_without.begin(), err_without.end());
  const double with_p90 = err_with[n * 9 / 10], without_p90 = err_without[n * 9 / 10];
  std::printf("x%.2f under noise, %d windows: |log scale error| median / p90 with the prior %.4f / %.4f, without "
              "%.4f / %.4f; pixel RMS %.3f / %.3f px\n",
              scale, n, with_med, with_p90, without_med, without_p90, std::sqrt(sum2_with / n),
              std::sqrt(sum2_without / n));
  // Measured: with 0.0108 / 0.0219, without 0.0333 / 0.1147. With the prior the error is no wider
  // than the prior's own σ (its 90th percentile within 1.645 σ); without, four times that.
  EXPECT_LT(with_p90, 1.645 * prior.sigma);
  EXPECT_GT(without_p90, 3.0 * with_p90);
  EXPECT_LT(std::sqrt(sum2_with / n), std::sqrt(sum2_without / n));
}


// KLT's frame-to-frame step on a pure sub-pixel translation: no shortfall. On rendered images
// the mean step error is -0.018 px against 0.55 px of motion (`bench_nees_rendered
// --depth-check 1`); this shows that it is not KLT's step falling short, by the attenuation of a
// gradient-based estimate under image noise (a share of every step, growing with the noise) or
// by pixel locking: the images here are a camera's view of a sharp-edged scene (each pixel the
// mean over its area of an 8x finer image), moved by exact multiples of 1/8 px.
constexpr int kSuper = 8;  // the scene's resolution over the camera's

// Random sharp-edged rectangles, `width` x `height` camera pixels large, at kSuper x resolution.
cv::Mat sharp_scene(int seed, int width, int height) {
  cv::Mat img(height * kSuper, width * kSuper, CV_8UC1, cv::Scalar(128));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(0, width * kSuper - 1), uy(0, height * kSuper - 1),
      ur(3 * kSuper, 12 * kSuper), ug(0, 255);
  for (int i = 0; i < width * height / 200; ++i)
    cv::rectangle(img, cv::Rect(ux(rng), uy(rng), ur(rng), ur(rng)), cv::Scalar(ug(rng)), cv::FILLED);
  return img;
}

struct MeanStep {
  Eigen::Vector2d error = Eigen::Vector2d::Zero();  ///< mean of tracked step − true step, px
  int steps = 0;
};

/// Tracks 30 frames of the scene moving by `step_8ths` / 8 px a frame, with white noise of
/// `noise_sigma` grey levels; the mean step error over every track and frame.
MeanStep track_translation(const cv::Mat& scene, const Eigen::Vector2i& step_8ths, double noise_sigma) {
  const CameraModel cam = camera_400x300();
  TrackerOptions o;
  o.use_ransac = false;  // a pure translation: every match fits
  PointTracker tracker(cam, o);
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(noise_sigma));
  const Eigen::Vector2d step = step_8ths.cast<double>() / kSuper;
  std::map<FeatureId, Eigen::Vector2d> last;
  MeanStep m;
  for (int k = 0; k < 30; ++k) {
    // The content moves by +step: the crop moves by −step.
    const cv::Rect crop(70 * kSuper - k * step_8ths.x(), 50 * kSuper - k * step_8ths.y(), cam.width * kSuper,
                        cam.height * kSuper);
    cv::Mat img;
    cv::resize(scene(crop), img, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
    if (noise_sigma > 0.0) {
      add_noise(img, rng, noise);
    }
    RgbdFrame frame;
    frame.t = k * 33'333'333LL;
    frame.color = img;
    std::map<FeatureId, Eigen::Vector2d> now;
    for (const PointObservation& p : tracker.track(frame).points) {
      now[p.id] = p.pixel;
      if (const auto it = last.find(p.id); it != last.end()) {
        m.error += p.pixel - it->second - step;
        ++m.steps;
      }
    }
    last = std::move(now);
  }
  m.error /= m.steps;
  return m;
}

TEST(PointTracker, StepHasNoShortfallOnASubPixelTranslation) {
  const cv::Mat scene = sharp_scene(3, 500, 380);
  for (const double noise : {0.0, 2.0, 6.0})  // 2: the simulator's pixel noise, grey levels
    for (const Eigen::Vector2i& step8 : {Eigen::Vector2i(2, 0), Eigen::Vector2i(3, 0), Eigen::Vector2i(4, 0),
                                        Eigen::Vector2i(6, 0), Eigen::Vector2i(12, 0), Eigen::Vector2i(6, 3)}) {
      const MeanStep m = track_translation(scene, step8, noise);
      const Eigen::Vector2d step = step8.cast<double>() / kSuper;
      std::printf("noise %.0f grey levels, step (%.3f, %.3f) px: %d steps, mean step error (%.4f, %.4f) px\n", noise,
                  step.x(), step.y(), m.steps, m.error.x(), m.error.y());
      EXPECT_GT(m.steps, 4000);
      // Under 0.005 px: a tenth of the shortfall measured on rendered images, 1 % of a 0.5 px step.
      EXPECT_LT(m.error.norm(), 0.005) << "noise " << noise << ", step " << step.transpose();
    }
}

// crease_end_px in reference_anchor's own mode: the texture slides 0.5 px a frame to the right
// over a depth image that stays put, two planes meeting in a vertical crease at x = 200 (inverse
// depth 0.5 + 0.01 |x - 200| per m: a window centred on it has a misfit of 0.069, times the
// 300 px focal 21 px). Ending tracks at the crease (crease_end_px 0) loses every track that
// comes to it; with a bound of 25 px, above 21 px, they all go on, the crease missing and then
// losing their anchors instead. The bound is on the misfit times the focal length: at twice the
// focal (41 px) 25 px ends the same tracks as no bound, 50 px none. max_window_crease_px bounds
// the misfit times the focal length alike.
TEST(PointTracker, CreaseEndsTheTrackOnlyAboveItsBoundInPixels) {
  const cv::Mat texture = blobs(17, 440, 300);
  cv::Mat depth(300, 400, CV_32FC1);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) depth.at<float>(y, x) = static_cast<float>(1.0 / (0.5 + 0.01 * std::abs(x - 200)));
  constexpr int kFrames = 40;
  struct Result {
    int lost_crease = 0, missed = 0, lost = 0, unanchored_at_crease = 0, at_crease = 0, near = 0;
  };
  const auto run = [&](double focal, double crease_end_px, double crease = 0.03, double crease_px = 0.0) {
    CameraModel cam = camera_400x300();
    cam.fx = cam.fy = focal;
    TrackerOptions o;
    o.reference_anchor = true;
    o.max_window_crease = crease;
    o.max_window_crease_px = crease_px;
    o.crease_end_px = crease_end_px;
    o.anchor_misses = 3;
    o.use_ransac = false;
    PointTracker tracker(cam, o);
    Result r;
    for (int k = 0; k < kFrames; ++k) {
      RgbdFrame f = rolled_frame(texture, (cv::Mat_<double>(2, 3) << 1, 0, 0.5 * k - 20, 0, 1, 0), k);
      f.color = f.color(cv::Rect(0, 0, 400, 300)).clone();
      f.depth = depth;
      const FrameObservations obs = tracker.track(f);
      r.lost_crease += obs.stats.lost_crease;
      r.missed += obs.stats.anchor_missed;
      r.lost += obs.stats.anchor_lost;
      for (const PointObservation& p : obs.points) {
        r.near += std::abs(p.pixel.x() - 200.0) <= 5.0;
        if (std::abs(p.pixel.x() - 200.0) > 1.5) continue;
        ++r.at_crease;
        r.unanchored_at_crease += p.anchor_lost;
      }
    }
    return r;
  };
  const Result ends = run(300, 0.0), goes_on = run(300, 25.0), twice = run(600, 25.0), twice_bound = run(600, 50.0);
  // max_window_crease_px alone: 18 px is 0.03 at a 600 px focal and 0.06 at 300 px.
  const Result px_600 = run(600, 0.0, 0.0, 18.0), px_300 = run(300, 0.0, 0.0, 18.0), loose = run(300, 0.0, 0.06);
  std::printf("lost at the crease / anchor misses / anchors lost / observations on the crease (unanchored): "
              "ending %d / %d / %d / %d (%d); bound 25 px %d / %d / %d / %d (%d); f 600, 25 px %d lost; 50 px %d lost\n",
              ends.lost_crease, ends.missed, ends.lost, ends.at_crease, ends.unanchored_at_crease, goes_on.lost_crease,
              goes_on.missed, goes_on.lost, goes_on.at_crease, goes_on.unanchored_at_crease, twice.lost_crease,
              twice_bound.lost_crease);
  EXPECT_GE(ends.lost_crease, 5);
  EXPECT_EQ(ends.at_crease, 0);  // refused as corners and ended as tracks
  EXPECT_EQ(goes_on.lost_crease, 0);
  EXPECT_GE(goes_on.missed, 3 * ends.lost_crease);
  EXPECT_GE(goes_on.lost, ends.lost_crease);
  EXPECT_GE(goes_on.at_crease, 20);
  EXPECT_GE(goes_on.unanchored_at_crease, goes_on.at_crease / 2);  // 3 misses, then lost
  EXPECT_EQ(twice.lost_crease, ends.lost_crease);
  EXPECT_EQ(twice_bound.lost_crease, 0);
  std::printf("observations within 5 px of the crease: 0.03 %d, 0.06 %d; 18 px at f 300 %d, at f 600 %d\n", ends.near,
              loose.near, px_300.near, px_600.near);
  EXPECT_EQ(px_600.near, ends.near);
  EXPECT_EQ(px_600.lost_crease, ends.lost_crease);
  EXPECT_EQ(px_300.near, loose.near);
  EXPECT_EQ(px_300.lost_crease, loose.lost_crease);
  EXPECT_GT(loose.near, ends.near);
}

}  // namespace
}  // namespace pgdvio
