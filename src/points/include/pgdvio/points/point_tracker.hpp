#pragma once
// Front end of Sec. III-B ("Feature Detection and Association"): FAST corners spread over a grid,
// tracked frame to frame with pyramidal KLT, filtered by a forward-backward check and a RANSAC
// epipolar test, each with the depth read from the registered depth image.
//
//   PointTracker tracker(calibration.camera, options);
//   FrameObservations obs = tracker.track(frame);   // one call per RGB-D frame, in time order
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <opencv2/core/types.hpp>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "pgdvio/core/camera.hpp"
#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/core/time.hpp"
#include "pgdvio/points/depth_lookup.hpp"
#include "pgdvio/points/reference_patch.hpp"

namespace pgdvio {

using FeatureId = std::uint64_t;

/// One feature seen in one frame.
struct PointObservation {
  FeatureId id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();    ///< measured (distorted) pixel
  Eigen::Vector2d uv_norm = Eigen::Vector2d::Zero();  ///< undistorted normalized coordinates
  double depth = 0.0;  ///< metres along the optical axis; 0 = no valid depth
  /// The tracker holds tracks to their first window (TrackerOptions::reference_anchor) and this
  /// one no longer matches it: its pixel follows frame-to-frame KLT, whose error adds up along
  /// the track, so it is not kept as a SLAM point (PointUpdater).
  bool anchor_lost = false;
  /// Where the track's first window (its anchor) is seen this frame (TrackerOptions::
  /// reference_anchor): the SLAM point is observed here. With anchor_klt_pixel it is apart from
  /// `pixel`, where the MSCKF sees the track; else it is `pixel` while the anchor holds.
  struct Anchor {
    bool valid = false;  ///< aligned this frame (false: a missed frame, or no anchor)
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
    Eigen::Vector2d uv_norm = Eigen::Vector2d::Zero();
    double depth = 0.0;      ///< read at the anchor's pixel; 0 = none
    std::uint32_t epoch = 0; ///< which anchor of the track (the next one after a re-anchoring)
  };
  /// Set with reference_anchor (with anchor_klt_pixel the anchor's own pixel, else the track's
  /// while it holds); `anchor_lost` then means the track has no anchor at this frame.
  std::optional<Anchor> anchor;
  bool has_depth() const { return depth > 0.0; }
};

/// What the tracker did on one frame (for counters in the summary).
struct TrackerStats {
  int tracked = 0;          ///< features carried over from the previous frame
  int lost_klt = 0;         ///< KLT failed or left the image
  int lost_fb = 0;          ///< rejected by the forward-backward check
  int lost_ransac = 0;      ///< rejected as epipolar outliers
  int lost_reference = 0;   ///< no longer matching the patch of their first sighting
  int anchor_lost = 0;      ///< tracks that stopped matching it this frame and go on unanchored (reference_anchor)
  int lost_crease = 0;      ///< their window came to span two surfaces (max_window_crease)
  int anchor_missed = 0;    ///< reference_anchor: anchored tracks the alignment (or crease check) missed this frame
  int reanchored = 0;       ///< reference_anchor: tracks that took a new anchor (reanchor)
  int detected = 0;         ///< new corners added
  int depth_valid = 0;      ///< observations with a valid depth
  int depth_missing = 0;    ///< no depth (0 / NaN / outside the image)
  int depth_out_of_range = 0;
  int depth_discontinuous = 0;
  // Thread CPU time of each step on this frame, ms (stage_clock.hpp).
  double pyramid_ms = 0.0;    ///< grey conversion and image pyramid
  double klt_ms = 0.0;        ///< forward and backward KLT
  double ransac_ms = 0.0;     ///< epipolar RANSAC
  double detection_ms = 0.0;  ///< FAST and the grid selection
  double depth_ms = 0.0;      ///< depth look-up of every feature
};

struct FrameObservations {
  Timestamp t = 0;                        ///< frame time, camera clock
  std::vector<PointObservation> points;   ///< every feature alive in this frame
  TrackerStats stats;
};

/// The camera's motion at a frame, from the IMU: what lets the front end place a measurement
/// taken at another time than the frame's (a rolling-shutter row, a depth image captured apart).
struct FrameMotion {
  Eigen::Vector3d omega_C = Eigen::Vector3d::Zero();  ///< angular rate of {C}, in {C}, rad/s
  /// The filter's velocity of {I}, turned into {C}, m/s: {C}'s origin moves by ω × p_CinI more,
  /// which is left out (2.7 cm of lever arm in the simulated rig: 2.7 mm/s at 0.1 rad/s).
  Eigen::Vector3d v_C = Eigen::Vector3d::Zero();
  /// v_C is an estimate (false before the filter is initialized: v_C is then zero, not known).
  bool has_velocity = false;
  /// The gyroscope integrated from the last frame's time to this one's (less the bias): the
  /// orientation of {C} now in {C} then (nullopt: not known, e.g. the first frame).
  std::optional<Eigen::Matrix3d> R_CtoClast;
};

struct TrackerOptions {
  int max_features = 200;        ///< features kept alive, count
  int grid_cols = 8;             ///< detection grid columns, count
  int grid_rows = 6;             ///< detection grid rows, count
  int fast_threshold = 15;       ///< FAST intensity threshold, grey levels
  double min_distance = 12.0;    ///< new corners keep this far from existing ones, pixels
  int border = 8;                ///< corners this close to the edge are ignored, pixels
  int klt_window = 15;           ///< KLT window side, pixels
  int klt_levels = 3;            ///< KLT pyramid levels above the base, count
  int klt_iterations = 30;       ///< KLT iterations per level, count
  double klt_epsilon = 0.01;     ///< KLT convergence threshold, pixels
  double fb_threshold = 1.0;     ///< forward-backward round-trip error allowed, pixels
  bool use_ransac = true;        ///< reject epipolar outliers with RANSAC
  double ransac_threshold = 1.0; ///< epipolar distance allowed, pixels
  double ransac_confidence = 0.99; ///< RANSAC confidence, probability
  /// Align each tracked pixel, after frame-to-frame KLT, against the window where the track was
  /// first seen (reference_patch.hpp): stops KLT's error from adding up along the track. Off:
  /// on rendered images it brings the NEES from 62 to 17, but on TUM fr1/rpy it costs ATE
  /// (0.0196 m against 0.0159 m; README, filter core "Consistency").
  bool reference_align = false;
  double reference_max_shift = 1.0;  ///< the alignment may move KLT's pixel this far, else the track ends, pixels
  double reference_min_ncc = 0.7;    ///< the windows' correlation needed there, else the track ends, [-1, 1]
  /// Align with the first window rotated and scaled as well (a similarity warp,
  /// ReferencePatch::align_similarity), started from the track's warp of the previous frame: a
  /// camera that rolls turns the patch against its first look, one that approaches scales it.
  /// Used by reference_align and reference_anchor; a window whose texture cannot pin the
  /// rotation down is aligned by translation. Off: with reference_align it brings the rendered
  /// NEES to 7.0 / 2.2 (17.0 / 6.2 translational), but on TUM fr1/rpy it costs ATE (0.0214 m
  /// against 0.0195 m translational, 0.0154 m without alignment) and on the kinect_v1 office
  /// too (README, filter core "Consistency").
  bool reference_similarity = false;
  /// With reference_similarity: estimate the window's scale as well (approach and retreat);
  /// false turns and shifts it only.
  bool reference_scale = true;
  /// The same alignment without ending tracks: a track it loses (the bounds above) goes on with
  /// KLT's pixel and is marked `anchor_lost` from then on, and only anchored tracks are SLAM
  /// points; the MSCKF keeps every track as long as KLT does (README, "Consistency").
  bool reference_anchor = false;
  /// With reference_anchor: every track goes on from KLT's own pixel, which is what the MSCKF
  /// sees, and the aligned pixel is carried apart (PointObservation::anchor) for the SLAM points:
  /// each frame it moves by KLT's step and is aligned to the first window there. A track may
  /// become a SLAM point only while anchored, is promoted from its aligned pixels, and its SLAM
  /// point is observed at them; with max_window_crease, a window across a crease loses the
  /// anchor instead of ending the track (and a corner there starts unanchored; see
  /// crease_anchor_only). Off: with reference_similarity, max_window_crease 0.03 ending tracks,
  /// reanchor and 3 misses TUM fr1/rpy holds (0.0171 m, IMU pose 0.97 deg, medians of IMU seeds
  /// 5-7) but the rendered NEES stays 11.0 / 2.1, the MSCKF's tracks drifting still (README,
  /// "Consistency").
  bool anchor_klt_pixel = false;
  /// With reference_anchor: frames in a row the alignment (or, with anchor_klt_pixel, the crease
  /// check) may miss before the anchor is lost; in a missed frame the anchor moves by KLT's step,
  /// unaligned, and its SLAM point is not updated. 0 = lost at the first miss. Count.
  int anchor_misses = 0;
  /// With reference_anchor: a track without an anchor takes a new one, the window at its KLT
  /// pixel (off a crease), the frame after it lost the last, so it may become a SLAM point again
  /// (from its sightings since; the unanchored ones keep no detection slot from SLAM points).
  bool reanchor = false;
  /// With anchor_klt_pixel: an anchor this many frames old is given up (its SLAM point
  /// marginalized; with reanchor a new one is taken). 0 = no limit. Frames.
  int anchor_max_age = 0;
  /// With anchor_klt_pixel and max_window_crease: true, a window across a crease loses the
  /// anchor only (the track goes on for the MSCKF, and such a corner is taken unanchored); false,
  /// it ends the track and refuses the corner as without anchor_klt_pixel.
  bool crease_anchor_only = true;
  /// With reference_anchor's own mode (no anchor_klt_pixel): a window across a crease
  /// (max_window_crease or max_window_crease_px) ends the track only when its misfit (the
  /// relative one of max_window_crease) times the focal length is above this; below, the crease is a miss of the anchor
  /// (anchor_misses; lost after too many), the track goes on with KLT's pixel for the MSCKF, and
  /// such a corner is taken unanchored. The two tests ask different things: whether the window is
  /// one surface, so that it may serve as the anchor's template, is a matter of geometry alone
  /// (max_window_crease, unitless); how far KLT slides along the crease, against the filter's
  /// pixel σ, grows with the misfit times the focal length (pixels). 0 = off: the crease ends
  /// the track. Pixels.
  double crease_end_px = 0.0;
  /// Refuse a corner, and end a track, whose KLT window spans two surfaces: along the window's
  /// middle row and column the inverse depth of one plane is a straight line (pinhole), and the
  /// largest departure from the line fitted to it, over the mean inverse depth, is above this
  /// (a crease such as a floor meeting a wall, or a depth edge). Unitless, 0 = off. Off: on the
  /// plain-wall fault's approach (docs/robustness.md) 0.03 removes every track that slides along
  /// the floor/wall corner, but on TUM fr1/rpy it costs ATE (0.0170 m against 0.0154 m).
  double max_window_crease = 0.0;
  /// max_window_crease in pixels: a window spans a crease when its misfit times the focal length
  /// is above this (0: the unitless max_window_crease decides). What a crease does to a track, KLT
  /// sliding along it or the anchor's template aligning off the point, is a shift in pixels that
  /// grows with the misfit times the focal length, against pixel-sized bounds (the filter's σ, the
  /// anchor's sub-pixel hold); a unitless bound that fits one focal length is too tight at a
  /// shorter one, where the fixed window takes in more of the scene (README, "Consistency").
  /// Pixels.
  double max_window_crease_px = 0.0;
  /// With reference_similarity (and the scale estimated): predict each anchored window's scale
  /// against its first look from the depth and the camera's motion, and align with it as the
  /// start and as a Gaussian prior on log(scale) (ScalePrior). The motion from the anchor's frame
  /// is integrated from FrameMotion (the gyroscope integrated between frames, R_CtoClast, else
  /// the rate at the frame times; the filter's velocity); the point's depth in the anchor's frame
  /// is read there or, moved back by that motion, at the latest frame with a depth at the point;
  /// the predicted warp is the homography of the plane through the point facing the anchor's
  /// camera, its scale the similarity's (the depth ratio z_anchor / z_now for a motion along the
  /// axis). A track with no depth seen yet is taken as a fronto-parallel surface beyond
  /// depth.max_depth (what a sensor that returns depth up to there says of it), its inverse depth
  /// uniform in [0, 1 / max_depth]; one whose look-up found a depth edge instead (it may lie on
  /// the near side) has no prior until it has a depth. Needs the motion (track() without it, or
  /// before the filter has a velocity: no prior). Off: with orm2's options all seven simulated
  /// scenes beat the default at 160x120 and 320x240, but on TUM fr1/rpy planes lose to points
  /// and the rendered NEES is 6.87 / 2.16 (README, "Consistency").
  bool scale_prior = false;
  /// scale_prior: the σ of log(scale) that remains with the surface and motion known (the
  /// similarity fitted to a perspective warp, depth noise), unitless; the prior's σ adds what the
  /// velocity's error and an unknown surface contribute.
  double scale_prior_sigma = 0.03;
  /// scale_prior: a track with no depth seen yet (and no depth edge) is taken as beyond
  /// depth.max_depth, as above; false: it has no prior until it has a depth.
  bool scale_prior_far = true;
  /// scale_prior: the error of the filter's velocity, per axis, m/s; the motion from the
  /// anchor's frame is then off by this times the anchor's age.
  double scale_prior_velocity_sigma = 0.05;
  DepthLookupOptions depth;      ///< per-feature depth look-up
  /// Rolling shutter: time from the first to the last image row, s (0: global shutter). Each
  /// feature is moved to where it would be seen at the middle row's time, by the rotation the
  /// gyroscope measured in between (the time offset absorbs which row the stamp belongs to).
  double rolling_shutter_readout = 0.0;
  /// Read a feature's depth where the depth image saw it (rotated and moved by the IMU motion
  /// between the colour and the depth stamp) and move the point back to the colour time.
  bool compensate_depth_time = true;

  template <class V>
  void visit(V& v) {
    v("max_features", max_features, "features kept alive, count");
    v("grid_cols", grid_cols, "detection grid columns, count");
    v("grid_rows", grid_rows, "detection grid rows, count");
    v("fast_threshold", fast_threshold, "FAST intensity threshold, grey levels");
    v("min_distance", min_distance, "min distance of a new corner to existing ones, pixels");
    v("border", border, "image border ignored by detection, pixels");
    v("klt_window", klt_window, "KLT window side, pixels");
    v("klt_levels", klt_levels, "KLT pyramid levels above the base, count");
    v("klt_iterations", klt_iterations, "KLT iterations per level, count");
    v("klt_epsilon", klt_epsilon, "KLT convergence threshold, pixels");
    v("fb_threshold", fb_threshold, "forward-backward round-trip error allowed, pixels");
    v("use_ransac", use_ransac, "reject epipolar outliers with RANSAC");
    v("ransac_threshold", ransac_threshold, "epipolar distance allowed, pixels");
    v("ransac_confidence", ransac_confidence, "RANSAC confidence, probability");
    v("reference_align", reference_align, "align tracks against the window of their first sighting");
    v("reference_max_shift", reference_max_shift, "largest move of KLT's pixel by that alignment, pixels");
    v("reference_min_ncc", reference_min_ncc, "correlation with the first window needed to keep a track, [-1, 1]");
    v("reference_similarity", reference_similarity, "align to the first window with its in-plane rotation and scale as well");
    v("reference_scale", reference_scale, "reference_similarity: estimate the window's scale too (false: rotation and shift)");
    v("reference_anchor", reference_anchor, "align tracks to their first window; one it loses goes on unanchored, no SLAM point");
    v("anchor_klt_pixel", anchor_klt_pixel, "reference_anchor: tracks keep KLT's pixel, the aligned pixel serves the SLAM points only");
    v("anchor_misses", anchor_misses, "reference_anchor: alignment misses in a row before the anchor is lost, count");
    v("reanchor", reanchor, "reference_anchor: a track without an anchor takes a new one at its pixel");
    v("anchor_max_age", anchor_max_age, "anchor_klt_pixel: an anchor this old is given up (0 = no limit), frames");
    v("crease_anchor_only", crease_anchor_only, "anchor_klt_pixel: a crease loses the anchor only (false: ends the track)");
    v("crease_end_px", crease_end_px, "reference_anchor's own mode: crease misfit times focal that ends a track, else an anchor miss (0 = off), pixels");
    v("max_window_crease", max_window_crease,
      "largest relative misfit of inverse depth to a line across the KLT window (0 = off), unitless");
    v("max_window_crease_px", max_window_crease_px,
      "max_window_crease as misfit times focal length (0 = the unitless bound decides), pixels");
    v("scale_prior", scale_prior, "reference_similarity: align with a prior on the scale predicted from depth and IMU motion");
    v("scale_prior_sigma", scale_prior_sigma, "scale_prior: sigma of log(scale) with surface and motion known, unitless");
    v("scale_prior_far", scale_prior_far, "scale_prior: a track without depth is taken as beyond depth.max_depth (false: no prior)");
    v("scale_prior_velocity_sigma", scale_prior_velocity_sigma, "scale_prior: error of the filter's velocity per axis, m/s");
    v.section("depth", depth);
    v("rolling_shutter_readout", rolling_shutter_readout, "first-to-last row time of a rolling shutter, s (0 = global)");
    v("compensate_depth_time", compensate_depth_time, "move depth captured apart from colour by the IMU motion");
  }
};

/// RANSAC on the fundamental matrix of undistorted normalized points (so radtan distortion does
/// not bend the epipolar lines): true for matches within `threshold_px` of their epipolar line.
/// Fewer than 8 matches, or no model found, keeps everything.
std::vector<bool> epipolar_inliers(const CameraModel& camera, const std::vector<Eigen::Vector2d>& prev,
                                   const std::vector<Eigen::Vector2d>& cur, double threshold_px,
                                   double confidence);

/// What the tracker computes from a frame's colour image alone: the grey image, its KLT pyramid
/// and its FAST corners, strongest first. PointTracker::prepare_image makes it, on any thread,
/// ahead of track(); track() computes the same itself when given none.
struct TrackerImage {
  cv::Mat gray;
  std::vector<cv::Mat> pyramid;
  std::vector<cv::KeyPoint> corners;
  std::size_t bytes() const;  ///< image data held, bytes
};

class PointTracker {
 public:
  explicit PointTracker(const CameraModel& camera, const TrackerOptions& options = {});

  /// Tracks the features of the previous frame into `frame`, drops outliers, tops the set up with
  /// new corners and reads their depth. Frames must come in time order. An empty depth image is
  /// allowed (every observation then has no depth).
  /// `motion` (optional) enables the rolling-shutter and depth-time compensation.
  /// `image` (optional): prepare_image(frame.color, options()) made ahead; the result is the same.
  FrameObservations track(const RgbdFrame& frame, const FrameMotion* motion = nullptr,
                          const TrackerImage* image = nullptr);

  /// The grey image, pyramid and corners track() would compute for `color` under `options`.
  static TrackerImage prepare_image(const cv::Mat& color, const TrackerOptions& options);

  /// The camera used to undistort (update it when intrinsics are estimated online).
  void set_camera(const CameraModel& camera) { camera_ = camera; }
  const TrackerOptions& options() const { return options_; }

 private:
  struct Live {
    FeatureId id = 0;
    cv::Point2f pixel;
    ReferencePatch reference;  ///< the window at its first sighting
    bool anchor_lost = false;  ///< reference_anchor: no longer held to that window
    Eigen::Matrix2d warp = Eigen::Matrix2d::Identity();  ///< reference_similarity: the window's last A
    // anchor_klt_pixel: the anchor's own pixel, whether it was aligned this frame, the misses in a
    // row, its age in frames, and which anchor of the track it is.
    cv::Point2f anchor_pixel;
    bool anchor_aligned = false;
    int anchor_misses = 0;
    int anchor_age = 0;
    std::uint32_t anchor_epoch = 0;
    /// scale_prior: the camera's motion from the anchor's frame, X_now = R X_anchor + t, and the
    /// anchor's surface.
    struct ScaleTrack {
      bool valid = false;       ///< the motion is known since the anchor (a velocity every frame)
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      Eigen::Vector3d t = Eigen::Vector3d::Zero();  ///< metres
      double age = 0.0;         ///< seconds since the anchor
      Eigen::Vector3d ray = Eigen::Vector3d::UnitZ();  ///< the anchor's bearing (x, y, 1), normalized coordinates
      double inverse_depth = 0.0;  ///< the point's in the anchor's frame, 1/m (0: no depth seen yet)
      bool depth_edge = false;     ///< its depth look-up found a depth edge (two surfaces) in some frame
    } scale_track;
  };
  /// scale_prior: starts the track's motion and surface at a new anchor seen at `pixel`.
  void start_scale_track(const cv::Mat& depth, Live& live, const cv::Point2f& pixel) const;
  /// scale_prior: moves the motion on by the frame's (m, dt s after the last frame) and re-seats
  /// the anchor's depth where the point, at `pixel`, has one.
  void advance_scale_track(const cv::Mat& depth, Live& live, const cv::Point2f& pixel, const FrameMotion* m,
                           double dt) const;
  /// scale_prior: the window's predicted log(scale) against its anchor and its σ; nullopt without
  /// a known motion.
  std::optional<ScalePrior> predicted_scale(const Live& live) const;

  bool separate_anchor() const { return options_.reference_anchor && options_.anchor_klt_pixel; }
  /// reanchor: gives a track without an anchor a new one, the window at its pixel (off a crease).
  void take_new_anchor(const cv::Mat& gray, const cv::Mat& depth, Live& live, TrackerStats& stats) const;
  /// Whether a window across a crease of relative misfit `misfit` ends the track (else its
  /// anchor: with separate_anchor, or crease_end_px in the own mode).
  bool crease_ends_track(double misfit) const;
  /// anchor_klt_pixel: moves the track's anchor by KLT's step `step`, aligns it, loses it after
  /// too many misses, or takes a new one (reanchor).
  void follow_anchor(const cv::Mat& gray, const cv::Mat& depth, Live& live, const cv::Point2f& step,
                     TrackerStats& stats) const;
  void track_existing(const cv::Mat& gray, const std::vector<cv::Mat>& pyramid, const cv::Mat& depth,
                      const FrameMotion* motion, double dt, TrackerStats& stats);
  /// The KLT window's largest misfit of inverse depth to a line at `pixel`, over the mean
  /// inverse depth (0 with the crease check off or too little depth); above max_window_crease (or
  /// max_window_crease_px) it spans two surfaces of `depth`.
  double window_crease(const cv::Mat& depth, const cv::Point2f& pixel) const;
  /// Whether the KLT window at `pixel` spans two surfaces of `depth` (max_window_crease).
  bool window_spans_a_crease(const cv::Mat& depth, const cv::Point2f& pixel) const {
    return is_crease(window_crease(depth, pixel));
  }
  bool is_crease(double misfit) const {
    if (options_.max_window_crease_px > 0.0) return misfit * camera_.fx > options_.max_window_crease_px;
    return options_.max_window_crease > 0.0 && misfit > options_.max_window_crease;
  }
  /// Moves `pixel` onto the best match of the track's first window (and `live.warp` to the
  /// window's new warp, started from the last one); false: the track ends.
  bool align_to_reference(const cv::Mat& gray, Live& live, cv::Point2f& pixel) const;
  /// `corners`: FAST's corners of `gray` sorted strongest first, or nullptr to find them here.
  void detect_new(const cv::Mat& gray, const std::vector<cv::KeyPoint>* corners, const cv::Mat& depth,
                  TrackerStats& stats);
  void read_depth(const RgbdFrame& frame, const FrameMotion* motion, FrameObservations& out);
  /// The pixel at the middle row's time of a feature seen at `pixel` (rolling shutter).
  Eigen::Vector2d to_reference_time(const Eigen::Vector2d& pixel, const FrameMotion& m) const;
  /// Depth of the feature at `pixel` (reference time; `uv_norm` its undistorted normalized
  /// coordinates) from a depth image taken `dt` s later.
  DepthSample depth_at(const cv::Mat& depth, const Eigen::Vector2d& pixel, const Eigen::Vector2d& uv_norm,
                       const FrameMotion* m, double dt) const;

  CameraModel camera_;
  TrackerOptions options_;
  std::vector<cv::Mat> prev_pyramid_;
  std::optional<Timestamp> prev_t_;         ///< the last frame's time (scale_prior)
  std::optional<FrameMotion> prev_motion_;  ///< its motion
  std::vector<Live> live_;
  FeatureId next_id_ = 0;
};

}  // namespace pgdvio
