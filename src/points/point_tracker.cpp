#include "pgdvio/points/point_tracker.hpp"

#include "pgdvio/core/so3.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/points/stage_clock.hpp"

namespace pgdvio {

namespace {

cv::Mat to_gray(const cv::Mat& color) {
  PGDVIO_ASSERT(!color.empty());
  if (color.channels() == 1) return color;
  cv::Mat gray;
  cv::cvtColor(color, gray, color.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

Eigen::Vector2d to_eigen(const cv::Point2f& p) { return {p.x, p.y}; }

std::vector<cv::KeyPoint> fast_corners(const cv::Mat& gray, int threshold) {
  std::vector<cv::KeyPoint> corners;
  cv::FAST(gray, corners, threshold, true);
  // Strongest first (ties broken by position so the result is deterministic).
  std::sort(corners.begin(), corners.end(), [](const cv::KeyPoint& x, const cv::KeyPoint& y) {
    if (x.response != y.response) return x.response > y.response;
    if (x.pt.y != y.pt.y) return x.pt.y < y.pt.y;
    return x.pt.x < y.pt.x;
  });
  return corners;
}

std::vector<cv::Mat> klt_pyramid(const cv::Mat& gray, const TrackerOptions& options) {
  std::vector<cv::Mat> pyramid;
  const cv::Size window(options.klt_window, options.klt_window);
  cv::buildOpticalFlowPyramid(gray, pyramid, window, options.klt_levels, true);
  return pyramid;
}

}  // namespace

PointTracker::PointTracker(const CameraModel& camera, const TrackerOptions& options)
    : camera_(camera), options_(options) {
  PGDVIO_ASSERT(options_.grid_cols > 0 && options_.grid_rows > 0 && options_.max_features > 0);
  PGDVIO_ASSERT(options_.klt_window >= 3 && options_.klt_levels >= 0);
}

std::size_t TrackerImage::bytes() const {
  std::size_t n = gray.total() * gray.elemSize() + corners.size() * sizeof(cv::KeyPoint);
  for (const cv::Mat& m : pyramid) n += m.total() * m.elemSize();
  return n;
}

TrackerImage PointTracker::prepare_image(const cv::Mat& color, const TrackerOptions& options) {
  TrackerImage im;
  im.gray = to_gray(color);
  im.pyramid = klt_pyramid(im.gray, options);
  im.corners = fast_corners(im.gray, options.fast_threshold);
  return im;
}

FrameObservations PointTracker::track(const RgbdFrame& frame, const FrameMotion* motion, const TrackerImage* image) {
  FrameObservations out;
  out.t = frame.t;
  double t0 = thread_cpu_ms();
  const cv::Mat gray = image ? image->gray : to_gray(frame.color);
  std::vector<cv::Mat> pyramid = image ? image->pyramid : klt_pyramid(gray, options_);
  out.stats.pyramid_ms = thread_cpu_ms() - t0;
  const double dt = prev_t_ ? ns_to_seconds(frame.t - *prev_t_) : 0.0;
  if (!prev_pyramid_.empty() && !live_.empty()) track_existing(gray, pyramid, frame.depth, motion, dt, out.stats);
  out.stats.tracked = static_cast<int>(live_.size());
  t0 = thread_cpu_ms();
  detect_new(gray, image ? &image->corners : nullptr, frame.depth, out.stats);
  out.stats.detection_ms = thread_cpu_ms() - t0;
  t0 = thread_cpu_ms();
  read_depth(frame, motion, out);
  out.stats.depth_ms = thread_cpu_ms() - t0;
  prev_pyramid_ = std::move(pyramid);
  prev_t_ = frame.t;
  prev_motion_ = motion ? std::optional<FrameMotion>(*motion) : std::nullopt;
  return out;
}

void PointTracker::track_existing(const cv::Mat& gray, const std::vector<cv::Mat>& pyramid, const cv::Mat& depth,
                                  const FrameMotion* motion, double dt, TrackerStats& stats) {
  std::vector<cv::Point2f> prev_pts, cur_pts;
  prev_pts.reserve(live_.size());
  for (const Live& l : live_) prev_pts.push_back(l.pixel);
  const cv::Size window(options_.klt_window, options_.klt_window);
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                              options_.klt_iterations, options_.klt_epsilon);
  double t0 = thread_cpu_ms();
  std::vector<uchar> fwd_ok, bwd_ok;
  // No per-point patch error: nothing uses it, and OpenCV then skips computing it.
  cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid, prev_pts, cur_pts, fwd_ok, cv::noArray(), window,
                           options_.klt_levels, term);
  // Backward pass from the forward result, started there (no prior): a correct track returns to
  // where it started; a wrong one usually does not.
  std::vector<cv::Point2f> back_pts;
  cv::calcOpticalFlowPyrLK(pyramid, prev_pyramid_, cur_pts, back_pts, bwd_ok, cv::noArray(), window,
                           options_.klt_levels, term);
  stats.klt_ms = thread_cpu_ms() - t0;
  std::vector<cv::Point2f> kept_prev;
  std::vector<Live> kept;
  for (size_t i = 0; i < live_.size(); ++i) {
    if (!fwd_ok[i] || !camera_.in_image(to_eigen(cur_pts[i]))) {
      ++stats.lost_klt;
      continue;
    }
    const double dx = back_pts[i].x - prev_pts[i].x, dy = back_pts[i].y - prev_pts[i].y;
    if (!bwd_ok[i] || std::hypot(dx, dy) > options_.fb_threshold) {
      ++stats.lost_fb;
      continue;
    }
    const double crease = window_crease(depth, cur_pts[i]);
    const bool on_crease = is_crease(crease);
    if (on_crease && crease_ends_track(crease)) {
      ++stats.lost_crease;
      continue;
    }
    if (separate_anchor()) {  // every track goes on; only its anchor is checked
      Live l = std::move(live_[i]);
      l.pixel = cur_pts[i];
      follow_anchor(gray, depth, l, cur_pts[i] - prev_pts[i], stats);
      kept_prev.push_back(prev_pts[i]);
      kept.push_back(std::move(l));
      continue;
    }
    const bool was_lost = live_[i].anchor_lost;
    if (options_.scale_prior && !was_lost) advance_scale_track(depth, live_[i], cur_pts[i], motion, dt);
    bool anchor_lost = was_lost, missed = false;
    // crease_end_px: a window across a crease that goes on is a miss of the anchor.
    const bool anchor_on_crease = options_.reference_anchor && !anchor_lost && on_crease;
    if ((options_.reference_align || (options_.reference_anchor && !anchor_lost)) &&
        (anchor_on_crease || !align_to_reference(gray, live_[i], cur_pts[i]))) {
      if (options_.reference_align) {
        ++stats.lost_reference;
        continue;
      }
      if (++live_[i].anchor_misses <= options_.anchor_misses) {
        missed = true;  // KLT's pixel this frame, and no SLAM observation
        ++stats.anchor_missed;
      } else {
        anchor_lost = true;  // KLT's pixel from here on
        ++stats.anchor_lost;
      }
    } else if (options_.reference_anchor && !anchor_lost) {
      live_[i].anchor_misses = 0;
    }
    kept_prev.push_back(prev_pts[i]);
    Live l = std::move(live_[i]);
    l.pixel = l.anchor_pixel = cur_pts[i];
    l.anchor_lost = anchor_lost;
    l.anchor_aligned = !anchor_lost && !missed;
    // reanchor: one lost before this frame (the updater has seen it without) takes a new window.
    if (options_.reference_anchor && was_lost) take_new_anchor(gray, depth, l, stats);
    kept.push_back(std::move(l));
  }
  if (options_.use_ransac) {
    const ScopedCpuTimer timer(stats.ransac_ms);
    std::vector<Eigen::Vector2d> a, b;
    a.reserve(kept.size());
    b.reserve(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      a.push_back(to_eigen(kept_prev[i]));
      b.push_back(to_eigen(kept[i].pixel));
    }
    const std::vector<bool> inlier = epipolar_inliers(camera_, a, b, options_.ransac_threshold,
                                                      options_.ransac_confidence);
    std::vector<Live> survivors;
    survivors.reserve(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      if (inlier[i]) survivors.push_back(kept[i]);
      else ++stats.lost_ransac;
    }
    kept = std::move(survivors);
  }
  live_ = std::move(kept);
}

void PointTracker::follow_anchor(const cv::Mat& gray, const cv::Mat& depth, Live& l, const cv::Point2f& step,
                                 TrackerStats& stats) const {
  l.anchor_aligned = false;
  if (!l.anchor_lost) {
    cv::Point2f a = l.anchor_pixel + step;  // where KLT's step puts the anchor
    ++l.anchor_age;
    const bool usable = camera_.in_image(to_eigen(a)) &&
                        (options_.anchor_max_age <= 0 || l.anchor_age < options_.anchor_max_age);
    if (usable && !window_spans_a_crease(depth, a) && align_to_reference(gray, l, a)) {
      l.anchor_aligned = true;
      l.anchor_misses = 0;
    } else if (usable && ++l.anchor_misses <= options_.anchor_misses) {
      ++stats.anchor_missed;
    } else {
      // Lost. A new anchor waits for the next frame, so the updater sees this one without any
      // and ends the SLAM point held to the old one.
      l.anchor_lost = true;
      ++stats.anchor_lost;
      return;
    }
    l.anchor_pixel = a;
    return;
  }
  take_new_anchor(gray, depth, l, stats);
}

void PointTracker::take_new_anchor(const cv::Mat& gray, const cv::Mat& depth, Live& l, TrackerStats& stats) const {
  if (!options_.reanchor || window_spans_a_crease(depth, l.pixel)) return;
  ReferencePatch reference(gray, to_eigen(l.pixel), options_.klt_window / 2);
  if (!reference.valid()) return;
  l.reference = std::move(reference);
  l.anchor_lost = false;
  l.anchor_pixel = l.pixel;
  l.anchor_aligned = true;  // the new window's own sighting
  l.anchor_misses = 0;
  l.anchor_age = 0;
  l.warp = Eigen::Matrix2d::Identity();
  if (options_.scale_prior) start_scale_track(depth, l, l.pixel);
  ++l.anchor_epoch;
  ++stats.reanchored;
}

bool PointTracker::align_to_reference(const cv::Mat& gray, Live& live, cv::Point2f& pixel) const {
  if (!live.reference.valid()) return true;  // no texture to align on: KLT's pixel as it is
  const ReferenceAlignOptions o{options_.klt_iterations, options_.klt_epsilon, options_.reference_scale};
  const bool similarity = options_.reference_similarity && live.reference.similarity_valid();
  // scale_prior: the predicted scale is the start (the last warp's turn kept) and the prior.
  const std::optional<ScalePrior> prior =
      similarity && options_.scale_prior && options_.reference_scale ? predicted_scale(live) : std::nullopt;
  SimilarityWarp guess{to_eigen(pixel), live.warp};
  if (prior) guess.A *= std::exp(prior->log_scale) / guess.scale();
  const std::optional<ReferenceAlignment> a =
      similarity ? live.reference.align_similarity(gray, guess, o, prior ? &*prior : nullptr)
                 : live.reference.align(gray, to_eigen(pixel), o);
  if (!a || a->ncc < options_.reference_min_ncc || (a->pixel - to_eigen(pixel)).norm() > options_.reference_max_shift ||
      !camera_.in_image(a->pixel))
    return false;
  pixel = cv::Point2f(static_cast<float>(a->pixel.x()), static_cast<float>(a->pixel.y()));
  live.warp = a->A;
  return true;
}

void PointTracker::start_scale_track(const cv::Mat& depth, Live& l, const cv::Point2f& pixel) const {
  Live::ScaleTrack& st = l.scale_track;
  st = Live::ScaleTrack{};
  const std::optional<Eigen::Vector2d> n = camera_.try_undistort(to_eigen(pixel));
  if (!n) return;
  st.valid = true;
  st.ray = Eigen::Vector3d(n->x(), n->y(), 1.0);
  if (depth.empty()) return;
  const DepthSample d = lookup_depth(depth, to_eigen(pixel), options_.depth);
  if (d.status == DepthStatus::kValid) st.inverse_depth = 1.0 / d.depth;
  st.depth_edge = d.status == DepthStatus::kDiscontinuous;
}

void PointTracker::advance_scale_track(const cv::Mat& depth, Live& l, const cv::Point2f& pixel, const FrameMotion* m,
                                       double dt) const {
  Live::ScaleTrack& st = l.scale_track;
  if (!st.valid) return;
  if (!m || !m->has_velocity || !(dt > 0.0)) {
    st.valid = false;  // the motion since the anchor is not known: no prior until the next anchor
    return;
  }
  // A static point seen from a camera moving at v_C, turning at ω_C (both in {C}):
  // X_k = Exp(ω dt)ᵀ (X_{k−1} − v dt). ω the mean of the two frames' rates; v the filter's
  // latest velocity (the last frame's).
  const Eigen::Vector3d w = prev_motion_ ? 0.5 * (prev_motion_->omega_C + m->omega_C) : m->omega_C;
  const Eigen::Matrix3d E = m->R_CtoClast ? Eigen::Matrix3d(m->R_CtoClast->transpose()) : exp_so3(w * dt).transpose();
  st.R = E * st.R;
  st.t = E * (st.t - m->v_C * dt);
  st.age += dt;
  // Depth at the point in this frame, z_k = (R ray z_a + t)_z: the anchor's depth z_a from it.
  if (depth.empty()) return;
  const DepthSample d = lookup_depth(depth, to_eigen(pixel), options_.depth);
  const double along = (st.R * st.ray).z();
  if (d.status == DepthStatus::kValid && along > 1e-3 && d.depth - st.t.z() > 1e-3)
    st.inverse_depth = along / (d.depth - st.t.z());
  st.depth_edge = st.depth_edge || d.status == DepthStatus::kDiscontinuous;
}

std::optional<ScalePrior> PointTracker::predicted_scale(const Live& l) const {
  const Live::ScaleTrack& st = l.scale_track;
  if (!st.valid) return std::nullopt;
  // The window is taken as the plane through the point facing the anchor's camera, qᵀX = 1 with
  // q = (0, 0, 1 / z_a). Its homography H = R + t qᵀ takes the anchor's normalized coordinates to
  // this frame's; its Jacobian at the anchor's ray, in pixels, is the window's linear warp, and
  // the similarity nearest to it (the mean of its rotation-like part) gives the scale: z_a / z_k
  // for a motion along the axis, the turn's perspective scaling as well. (The plane fitted to the
  // window's depth, tilted, predicts 0.06 more log(scale) than the image alignment and the depth
  // ratio agree on; README, "Consistency".)
  auto log_scale = [&](const Eigen::Vector3d& t, const Eigen::Vector3d& q) -> std::optional<double> {
    const Eigen::Matrix3d H = st.R + t * q.transpose();
    const Eigen::Vector3d y = H * st.ray;
    if (!(y.z() > 1e-6)) return std::nullopt;
    Eigen::Matrix<double, 2, 3> P;
    P << 1.0, 0.0, -y.x() / y.z(), 0.0, 1.0, -y.y() / y.z();
    Eigen::Matrix2d J = (P * H.leftCols<2>()) / y.z();
    J(0, 1) *= camera_.fx / camera_.fy;  // diag(fx, fy) J diag(1/fx, 1/fy)
    J(1, 0) *= camera_.fy / camera_.fx;
    const double a = 0.5 * (J(0, 0) + J(1, 1)), b = 0.5 * (J(1, 0) - J(0, 1));
    const double s = std::hypot(a, b);
    if (!(s > 0.0)) return std::nullopt;
    return std::log(s);
  };
  // Without depth yet: a fronto-parallel surface of inverse depth uniform in [0, 1 / max_depth].
  const double rho_far = options_.depth.max_depth > 0.0 ? 1.0 / options_.depth.max_depth : 0.0;
  const bool known = st.inverse_depth > 0.0;
  // On a depth edge with no depth of its own the point may be on the near surface: not far.
  if (!known && (st.depth_edge || !options_.scale_prior_far)) return std::nullopt;
  const Eigen::Vector3d q(0.0, 0.0, known ? st.inverse_depth : 0.5 * rho_far);
  const std::optional<double> mu = log_scale(st.t, q);
  if (!mu) return std::nullopt;
  double var = options_.scale_prior_sigma * options_.scale_prior_sigma;
  // The velocity's error, σ_v per axis over the anchor's age, and the surface's.
  const double sigma_t = options_.scale_prior_velocity_sigma * st.age;
  for (int k = 0; k < 3; ++k) {
    const std::optional<double> d = log_scale(st.t + sigma_t * Eigen::Vector3d::Unit(k), q);
    if (!d) return std::nullopt;
    var += (*d - *mu) * (*d - *mu);
  }
  if (known) {
    constexpr double kDepthRelativeError = 0.05;  // the anchor's depth, relative
    const std::optional<double> d = log_scale(st.t, (1.0 + kDepthRelativeError) * q);
    if (!d) return std::nullopt;
    var += (*d - *mu) * (*d - *mu);
  } else {
    const std::optional<double> near = log_scale(st.t, Eigen::Vector3d(0.0, 0.0, rho_far));
    const std::optional<double> far = log_scale(st.t, Eigen::Vector3d::Zero());
    if (!near || !far) return std::nullopt;
    var += (*near - *far) * (*near - *far) / 12.0;  // a uniform's variance
  }
  return ScalePrior{*mu, std::sqrt(var)};
}

std::vector<bool> epipolar_inliers(const CameraModel& camera, const std::vector<Eigen::Vector2d>& prev,
                                   const std::vector<Eigen::Vector2d>& cur, double threshold_px,
                                   double confidence) {
  PGDVIO_ASSERT(prev.size() == cur.size());
  constexpr size_t kMinPoints = 8;  // the 8-point fundamental matrix needs at least this many
  std::vector<bool> inlier(prev.size(), true);
  if (prev.size() < kMinPoints) return inlier;
  std::vector<cv::Point2f> a, b;
  std::vector<size_t> index;  // a pixel the lens model cannot undistort (online intrinsics, or
  a.reserve(prev.size());     // a track beyond the image) is an outlier, not an assert
  b.reserve(cur.size());
  for (size_t i = 0; i < prev.size(); ++i) {
    const std::optional<Eigen::Vector2d> na = camera.try_undistort(prev[i]);
    const std::optional<Eigen::Vector2d> nb = camera.try_undistort(cur[i]);
    if (!na || !nb) {
      inlier[i] = false;
      continue;
    }
    a.emplace_back(static_cast<float>(na->x()), static_cast<float>(na->y()));
    b.emplace_back(static_cast<float>(nb->x()), static_cast<float>(nb->y()));
    index.push_back(i);
  }
  if (a.size() < kMinPoints) return inlier;
  const double focal = std::max(camera.fx, camera.fy);
  cv::Mat mask;
  const cv::Mat F =
      cv::findFundamentalMat(a, b, cv::FM_RANSAC, threshold_px / focal, confidence, mask);
  if (F.empty() || mask.empty()) return inlier;
  for (size_t k = 0; k < index.size(); ++k) inlier[index[k]] = mask.at<uchar>(static_cast<int>(k)) != 0;
  return inlier;
}

// A plane n·X = d seen by a pinhole has 1/z = (n·(x, y, 1))/d, affine in the pixel: a line along
// any image row or column. A window across a crease (a floor meeting a blank wall) or a depth
// edge breaks it; KLT there follows the crease, which moves unlike the point.
double PointTracker::window_crease(const cv::Mat& depth, const cv::Point2f& pixel) const {
  if ((options_.max_window_crease <= 0.0 && options_.max_window_crease_px <= 0.0) || depth.empty()) return 0.0;
  PGDVIO_ASSERT(depth.type() == CV_32FC1);
  const int r = options_.klt_window / 2;
  const int u = static_cast<int>(std::lround(pixel.x)), v = static_cast<int>(std::lround(pixel.y));
  // The inverse depth at step k of the window's middle row (or column); false: none there.
  auto inverse_depth = [&](bool along_column, int k, double& w) {
    const int x = along_column ? u : u + k, y = along_column ? v + k : v;
    if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) return false;
    const float z = depth.at<float>(y, x);
    if (!(z > 0.0f) || !std::isfinite(z)) return false;
    w = 1.0 / z;
    return true;
  };
  double largest = 0.0;
  for (int along_column = 0; along_column < 2; ++along_column) {
    // Least-squares line w = offset + slope · k, then its largest misfit.
    int count = 0;
    double st = 0.0, sw = 0.0, stt = 0.0, stw = 0.0, w = 0.0;
    for (int k = -r; k <= r; ++k) {
      if (!inverse_depth(along_column, k, w)) continue;
      ++count;
      st += k;
      sw += w;
      stt += static_cast<double>(k) * k;
      stw += k * w;
    }
    if (count < 5) continue;  // too little depth to tell
    const double n = count;
    const double slope = (n * stw - st * sw) / (n * stt - st * st), offset = (sw - slope * st) / n;
    const double mean = sw / n;
    for (int k = -r; k <= r; ++k)
      if (inverse_depth(along_column, k, w)) largest = std::max(largest, std::abs(w - offset - slope * k) / mean);
  }
  return largest;
}

bool PointTracker::crease_ends_track(double misfit) const {
  if (separate_anchor()) return !options_.crease_anchor_only;
  if (options_.reference_anchor && options_.crease_end_px > 0.0) return misfit * camera_.fx > options_.crease_end_px;
  return true;
}

void PointTracker::detect_new(const cv::Mat& gray, const std::vector<cv::KeyPoint>* ahead, const cv::Mat& depth,
                              TrackerStats& stats) {
  const int wanted = options_.max_features - static_cast<int>(live_.size());
  if (wanted <= 0) return;
  // Occupancy mask: existing tracks block a disc of min_distance, the border is never used.
  cv::Mat free(gray.size(), CV_8UC1, cv::Scalar(0));
  const int b = options_.border;
  if (gray.cols > 2 * b && gray.rows > 2 * b)
    free(cv::Rect(b, b, gray.cols - 2 * b, gray.rows - 2 * b)).setTo(255);
  const int radius = static_cast<int>(std::ceil(options_.min_distance));
  const int cols = options_.grid_cols, rows = options_.grid_rows;
  std::vector<int> per_cell(static_cast<size_t>(cols * rows), 0);
  auto cell_of = [&](const cv::Point2f& p) {
    const int cx = std::clamp(static_cast<int>(p.x * cols / gray.cols), 0, cols - 1);
    const int cy = std::clamp(static_cast<int>(p.y * rows / gray.rows), 0, rows - 1);
    return cy * cols + cx;
  };
  for (const Live& l : live_) {
    cv::circle(free, l.pixel, radius, cv::Scalar(0), cv::FILLED);
    ++per_cell[static_cast<size_t>(cell_of(l.pixel))];
  }
  const std::vector<cv::KeyPoint> found = ahead ? std::vector<cv::KeyPoint>{} : fast_corners(gray, options_.fast_threshold);
  const std::vector<cv::KeyPoint>& corners = ahead ? *ahead : found;
  // Pass 0 gives each cell at most its share, which spreads the features over the image; pass 1
  // fills what is left from the strongest remaining corners (textureless cells give nothing).
  const int cap = (options_.max_features + cols * rows - 1) / (cols * rows);
  int added = 0;
  for (int pass = 0; pass < 2 && added < wanted; ++pass) {
    for (const cv::KeyPoint& k : corners) {
      if (added >= wanted) break;
      const int u = static_cast<int>(k.pt.x), v = static_cast<int>(k.pt.y);
      if (free.at<uchar>(v, u) == 0) continue;
      // With anchor_klt_pixel such a corner is taken, unanchored: the MSCKF may use it.
      const double misfit = window_crease(depth, k.pt);
      const bool crease = is_crease(misfit);
      if (crease && crease_ends_track(misfit)) continue;
      int& in_cell = per_cell[static_cast<size_t>(cell_of(k.pt))];
      if (pass == 0 && in_cell >= cap) continue;
      ++in_cell;
      ++added;
      const bool aligned = options_.reference_align || options_.reference_anchor;
      ReferencePatch reference = aligned ? ReferencePatch(gray, to_eigen(k.pt), options_.klt_window / 2) : ReferencePatch();
      // A window without texture to align on cannot hold the track (reference_anchor).
      const bool anchor_lost = options_.reference_anchor && (!reference.valid() || crease);
      Live l;
      l.id = next_id_++;
      l.pixel = l.anchor_pixel = k.pt;
      l.reference = std::move(reference);
      l.anchor_lost = anchor_lost;
      l.anchor_aligned = !anchor_lost;
      if (options_.scale_prior && !anchor_lost) start_scale_track(depth, l, k.pt);
      live_.push_back(std::move(l));
      cv::circle(free, k.pt, radius, cv::Scalar(0), cv::FILLED);
    }
  }
  stats.detected = added;
}

Eigen::Vector2d PointTracker::to_reference_time(const Eigen::Vector2d& pixel, const FrameMotion& m) const {
  // Row y is exposed at t + δt, δt = readout (y / (H − 1) − ½). With R_CtoG(t + δt) = R_CtoG(t)
  // Exp(ω δt), a bearing seen then is Exp(ω δt) b at the reference time t.
  const double dt = options_.rolling_shutter_readout * (pixel.y() / (camera_.height - 1) - 0.5);
  const std::optional<Eigen::Vector2d> n = camera_.try_undistort(pixel);
  if (!n) return pixel;  // read_depth drops it
  const Eigen::Vector3d b = exp_so3(m.omega_C * dt) * Eigen::Vector3d(n->x(), n->y(), 1.0);
  const auto p = camera_.project(b);
  return p ? *p : pixel;
}

DepthSample PointTracker::depth_at(const cv::Mat& depth, const Eigen::Vector2d& pixel,
                                   const Eigen::Vector2d& n, const FrameMotion* m, double dt) const {
  if (depth.empty()) return {DepthStatus::kMissing, 0.0};
  if (!m || dt == 0.0 || !options_.compensate_depth_time) return lookup_depth(depth, pixel, options_.depth);
  // The depth camera at t + dt: R_CdtoCc = Exp(ω dt), its centre v dt in {C_c}. The feature's
  // bearing there is Exp(−ω dt) b; the depth read at that pixel is a point in {C_d}, moved back
  // to {C_c} as P_c = Exp(ω dt) P_d + v dt.
  const Mat3 R_DtoC = exp_so3(m->omega_C * dt);
  const auto pd = camera_.project(R_DtoC.transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0));
  if (!pd) return {DepthStatus::kOutsideImage, 0.0};
  DepthSample d = lookup_depth(depth, *pd, options_.depth);
  if (d.status != DepthStatus::kValid) return d;
  const Eigen::Vector3d P_c = R_DtoC * camera_.unproject(*pd, d.depth) + m->v_C * dt;
  d.depth = P_c.z();
  return d;
}

void PointTracker::read_depth(const RgbdFrame& frame, const FrameMotion* motion, FrameObservations& out) {
  out.points.reserve(live_.size());
  const double depth_dt = frame.t_depth != 0 ? ns_to_seconds(frame.t_depth - frame.t) : 0.0;
  const bool rolling = motion && options_.rolling_shutter_readout > 0.0;
  for (const Live& l : live_) {
    PointObservation o;
    o.id = l.id;
    o.anchor_lost = l.anchor_lost;
    o.pixel = rolling ? to_reference_time(to_eigen(l.pixel), *motion) : to_eigen(l.pixel);
    const std::optional<Eigen::Vector2d> uv = camera_.try_undistort(o.pixel);
    if (!uv) continue;  // no ray for this pixel under the current intrinsics: not observed
    o.uv_norm = *uv;
    const DepthSample d = depth_at(frame.depth, o.pixel, o.uv_norm, motion, depth_dt);
    switch (d.status) {
      case DepthStatus::kValid:
        o.depth = d.depth;
        ++out.stats.depth_valid;
        break;
      case DepthStatus::kOutOfRange: ++out.stats.depth_out_of_range; break;
      case DepthStatus::kDiscontinuous: ++out.stats.depth_discontinuous; break;
      default: ++out.stats.depth_missing; break;
    }
    if (options_.reference_anchor && !separate_anchor()) {
      // The anchor is the track's pixel while it holds (what the SLAM point is seen at).
      PointObservation::Anchor a;
      a.epoch = l.anchor_epoch;
      a.valid = !l.anchor_lost && l.anchor_aligned;
      a.pixel = o.pixel;
      a.uv_norm = o.uv_norm;
      a.depth = o.depth;
      o.anchor = a;
    } else if (separate_anchor()) {
      PointObservation::Anchor a;
      a.epoch = l.anchor_epoch;
      if (!l.anchor_lost && l.anchor_aligned) {
        a.pixel = rolling ? to_reference_time(to_eigen(l.anchor_pixel), *motion) : to_eigen(l.anchor_pixel);
        if (const std::optional<Eigen::Vector2d> an = camera_.try_undistort(a.pixel)) {
          a.valid = true;
          a.uv_norm = *an;
          const DepthSample ad = depth_at(frame.depth, a.pixel, a.uv_norm, motion, depth_dt);
          if (ad.status == DepthStatus::kValid) a.depth = ad.depth;
        }
      }
      o.anchor = a;
    }
    out.points.push_back(o);
  }
}

}  // namespace pgdvio
