#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/points/reference_patch.hpp"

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
    TrackerOptions o;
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
    TrackerOptions o;
    (anchor ? o.reference_anchor : o.reference_align) = true;
    o.use_ransac = false;  // the rotation is no rigid 3D motion RANSAC would need to check here
    PointTracker tracker(cam, o);
    std::map<FeatureId, bool> first;
    Count c;
    for (int k = 0; k < kFrames; ++k) {
      const cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(199.5f, 149.5f), 1.5 * k, 1.0);
      cv::Mat img;
      cv::warpAffine(texture, img, M, texture.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
      RgbdFrame f;
      f.t = k * 33'333'333LL;
      f.color = img;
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
      cv::Mat f;
      img.convertTo(f, CV_32FC1);
      for (int i = 0; i < f.rows * f.cols; ++i) f.at<float>(i) += noise(rng);
      f.convertTo(img, CV_8UC1);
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

}  // namespace
}  // namespace pgdvio
