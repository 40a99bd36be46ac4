#include "pgdvio/estimator/options_check.hpp"

#include <cmath>
#include <string>

#include "pgdvio/core/error.hpp"
#include "pgdvio/estimator/estimator_options.hpp"

namespace pgdvio {
namespace {

/// The complaint, never returning: the caller's, else an InputError naming the key.
class Fail {
 public:
  explicit Fail(const OptionComplaint& complaint) : complaint_(complaint) {}
  [[noreturn]] void operator()(const std::string& path, const std::string& reason) const {
    if (complaint_) complaint_(path, reason);
    throw InputError("estimator." + path + ": " + reason);  // also if the complaint returned
  }

 private:
  const OptionComplaint& complaint_;
};

/// Every number finite; every σ positive; probabilities in (0, 1) (a gate's may be 1: no gate).
class GenericCheck {
 public:
  explicit GenericCheck(const Fail& fail) : fail_(fail) {}

  void operator()(const char* name, double& v, const char*) {
    const std::string path = prefix_ + name;
    const std::string key = name;
    if (!std::isfinite(v)) fail_(path, "must be a finite number");
    if ((key.rfind("sigma", 0) == 0 || key == "pixel_sigma") && !(v > 0)) fail_(path, "must be > 0");
    if (key.size() >= 10 && key.compare(key.size() - 10, 10, "confidence") == 0) {
      const bool may_be_one = key == "gate_confidence" || key == "correction_confidence";
      if (!(v > 0 && (v < 1 || (may_be_one && v == 1))))
        fail_(path, may_be_one ? "must be in (0, 1]" : "must be in (0, 1)");
    }
  }
  template <class T>
  void operator()(const char*, T&, const char*) {}
  template <class S>
  void section(const char* name, S& sub) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    sub.visit(*this);
    prefix_ = saved;
  }

 private:
  const Fail& fail_;
  std::string prefix_;
};

void at_least(const Fail& fail, const std::string& path, int v, int min) {
  if (v < min) fail(path, "must be at least " + std::to_string(min) + ", got " + std::to_string(v));
}

void below(const Fail& fail, const std::string& lo_path, double lo, const std::string& hi_path, double hi) {
  if (!(lo < hi)) fail(lo_path, "must be below estimator." + hi_path);
}

void check_points(const EstimatorOptions& o, const Fail& fail) {
  const TrackerOptions& t = o.tracker;
  at_least(fail, "tracker.max_features", t.max_features, 1);
  at_least(fail, "tracker.grid_cols", t.grid_cols, 1);
  at_least(fail, "tracker.grid_rows", t.grid_rows, 1);
  at_least(fail, "tracker.klt_window", t.klt_window, 3);
  at_least(fail, "tracker.klt_levels", t.klt_levels, 0);
  at_least(fail, "tracker.klt_iterations", t.klt_iterations, 1);
  at_least(fail, "tracker.border", t.border, 0);
  if (t.rolling_shutter_readout < 0) fail("tracker.rolling_shutter_readout", "must be >= 0 s");
  const PointUpdaterOptions& p = o.points;
  at_least(fail, "points.min_track_length", p.min_track_length, 2);
  at_least(fail, "points.max_msckf_features", p.max_msckf_features, 0);
  at_least(fail, "points.max_slam_points", p.max_slam_points, 0);
  at_least(fail, "points.noise.min_samples", p.noise.min_samples, 1);
  at_least(fail, "points.noise.window", p.noise.window, p.noise.min_samples);
  if (!(p.noise.max_scale >= 1)) fail("points.noise.max_scale", "must be >= 1");
  if (!(p.chi2_multiplier > 0)) fail("points.chi2_multiplier", "must be > 0");
  const TriangulationOptions& tri = p.triangulation;
  if (!(tri.min_distance > 0)) fail("points.triangulation.min_distance", "must be > 0 m");
  below(fail, "points.triangulation.min_distance", tri.min_distance, "points.triangulation.max_distance",
        tri.max_distance);
  at_least(fail, "points.triangulation.max_iterations", tri.max_iterations, 0);
}

void check_planes(const EstimatorOptions& o, const Fail& fail) {
  const PlaneExtractorOptions& e = o.plane_extractor;
  at_least(fail, "plane_extractor.block_size", e.block_size, 2);
  if (!(e.min_depth >= 0)) fail("plane_extractor.min_depth", "must be >= 0 m");
  below(fail, "plane_extractor.min_depth", e.min_depth, "plane_extractor.max_depth", e.max_depth);
  if (!(e.max_missing_ratio >= 0 && e.max_missing_ratio <= 1))
    fail("plane_extractor.max_missing_ratio", "must be in [0, 1]");
  const PlaneUpdaterOptions& u = o.planes;
  at_least(fail, "planes.min_observations", u.min_observations, 1);
  at_least(fail, "planes.max_planes", u.max_planes, 0);
  if (!(u.sigma_scale > 0)) fail("planes.sigma_scale", "must be > 0");
  const DriftSuppressionOptions& d = o.drift;
  at_least(fail, "drift.local_frames", d.local_frames, 1);
  at_least(fail, "drift.every_frames", d.every_frames, 1);
  at_least(fail, "drift.detector.min_matches", d.detector.min_matches, 1);
  at_least(fail, "drift.detector.min_local_planes", d.detector.min_local_planes, 1);
  if (!(d.update.correction_covariance_scale > 0)) fail("drift.update.correction_covariance_scale", "must be > 0");
  if (d.detector.matcher != "fgm" && d.detector.matcher != "spectral")
    fail("drift.detector.matcher", "expected fgm or spectral, got '" + d.detector.matcher + "'");
}

}  // namespace

void check_estimator_options(const EstimatorOptions& opts, const OptionComplaint& complaint) {
  const Fail fail(complaint);
  EstimatorOptions copy = opts;  // visit() takes a mutable struct
  GenericCheck generic(fail);
  copy.visit(generic);
  if (opts.mode != "points" && opts.mode != "planes" && opts.mode != "full" && opts.mode != "mono")
    fail("mode", "expected points, planes, full or mono, got '" + opts.mode + "'");
  at_least(fail, "max_clones", opts.max_clones, 2);
  if (!(opts.max_frame_wait >= 0)) fail("max_frame_wait", "must be >= 0 s");
  if (!(opts.init.window > 0)) fail("init.window", "must be > 0 s");
  at_least(fail, "init_dynamic.frames", opts.init_dynamic.frames, 2);
  check_points(opts, fail);
  check_planes(opts, fail);
}

}  // namespace pgdvio
