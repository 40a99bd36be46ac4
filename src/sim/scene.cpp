#include "pgdvio/sim/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "pgdvio/core/error.hpp"
#include "pgdvio/sim/sensor_presets.hpp"
#include "pgdvio/sim/simulation.hpp"

namespace pgdvio::sim {

const char* texture_name(Texture t) {
  switch (t) {
    case Texture::kPlain: return "plain";
    case Texture::kPoster: return "poster";
    case Texture::kBrick: return "brick";
    case Texture::kWood: return "wood";
    case Texture::kNoise: return "noise";
  }
  return "plain";
}

namespace {

using LineOf = std::function<long(const std::string&)>;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// Reads YAML nodes, remembering the line of every key path for later geometric checks.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& why) const {
    const long line = n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    throw InputError(file_, line, path + ": " + why);
  }
  [[noreturn]] void fail_at(const std::string& path, const std::string& why) const {
    throw InputError(file_, line_of(path), path + ": " + why);
  }
  long line_of(const std::string& path) const {
    auto it = lines_.find(path);
    return it == lines_.end() ? 0 : it->second;
  }
  void remember(const YAML::Node& n, const std::string& path) {
    if (n.IsDefined() && n.Mark().line >= 0) lines_[path] = n.Mark().line + 1;
  }

  void require_map(const YAML::Node& n, const std::string& path, const std::set<std::string>& keys) {
    if (!n.IsMap()) fail(n, path.empty() ? "(top level)" : path, "expected a mapping");
    remember(n, path);
    for (const auto& kv : n) {
      const std::string key = key_text(kv.first, path);
      if (!keys.count(key)) fail(kv.first, join(path, key), "unknown key");
    }
  }
  /// A mapping key as text; a list or mapping used as a key is an error, not a YAML exception.
  std::string key_text(const YAML::Node& key, const std::string& path) const {
    if (!key.IsScalar()) fail(key, path.empty() ? "(top level)" : path, "keys must be plain names");
    return key.Scalar();
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  template <class T>
  T scalar(const YAML::Node& n, const std::string& path, const char* what) {
    if (!n.IsScalar()) fail(n, path, std::string("expected ") + what);
    remember(n, path);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, path, std::string("expected ") + what + ", got '" + n.Scalar() + "'");
    }
  }
  /// A finite number (.nan or .inf would pass every later range check unnoticed).
  double number(const YAML::Node& n, const std::string& path) {
    const double v = scalar<double>(n, path, "a number");
    if (!std::isfinite(v)) fail(n, path, "expected a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vec(const YAML::Node& n, const std::string& path) {
    if (!n.IsSequence() || n.size() != N) fail(n, path, "expected a list of " + std::to_string(N) + " numbers");
    remember(n, path);
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v(i) = number(n[i], index(path, i));
    return v;
  }

  Texture texture(const YAML::Node& n, const std::string& path) {
    const std::string s = scalar<std::string>(n, path, "a texture name");
    for (Texture t : {Texture::kPlain, Texture::kPoster, Texture::kBrick, Texture::kWood, Texture::kNoise})
      if (s == texture_name(t)) return t;
    fail(n, path, "unknown texture '" + s + "' (plain, poster, brick, wood, noise)");
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, long> lines_;
};

/// Loads an options struct through its visit(): every key must name a field or a section.
class OptionsVisitor {
 public:
  OptionsVisitor(Reader& r, const YAML::Node& node, std::string path)
      : r_(r), node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) r_.fail(node_, path_, "expected a mapping");
  }
  template <class T>
  void operator()(const char* name, T& field, const char* /*doc*/) {
    known_.insert(name);
    const YAML::Node n = node_[name];
    if (!n.IsDefined()) return;
    const std::string p = Reader::join(path_, name);
    if constexpr (std::is_same_v<T, bool>) field = r_.scalar<bool>(n, p, "true or false");
    else if constexpr (std::is_same_v<T, int>) field = r_.scalar<int>(n, p, "an integer");
    else if constexpr (std::is_same_v<T, double>) field = r_.number(n, p);
    else field = r_.scalar<std::string>(n, p, "a string");
  }
  template <class S>
  void section(const char* name, S& sub) {
    known_.insert(name);
    const YAML::Node n = node_[name];
    if (!n.IsDefined()) return;
    const std::string p = Reader::join(path_, name);
    if constexpr (std::is_same_v<S, ImuOptions>) {
      // `imu: NAME` or `imu: {preset: NAME, ...}`: the preset, then the explicit keys.
      if (n.IsScalar()) {
        sub = imu_preset_or_fail(n, p);
        return;
      }
      if (n.IsMap() && n["preset"]) sub = imu_preset_or_fail(n["preset"], p + ".preset");
    }
    OptionsVisitor v(r_, n, p);
    if constexpr (std::is_same_v<S, ImuOptions>) v.known_.insert("preset");
    sub.visit(v);
    v.finish();
  }
  /// Accepts a `preset` key in this mapping (its value is read by the caller).
  void allow_preset() { known_.insert("preset"); }
  void finish() {
    for (const auto& kv : node_) {
      const std::string key = r_.key_text(kv.first, path_);
      if (!known_.count(key)) r_.fail(kv.first, Reader::join(path_, key), "unknown key");
    }
  }

 private:
  ImuOptions imu_preset_or_fail(const YAML::Node& n, const std::string& path) {
    const std::string name = r_.scalar<std::string>(n, path, "an IMU preset name");
    if (auto o = imu_preset(name)) return *o;
    r_.fail(n, path, "unknown IMU preset '" + name + "' (" + joined(imu_preset_names()) + ")");
  }

  Reader& r_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

/// The sensors a scene asks for: the preset (`sensors: NAME`, `sensors: {preset: NAME}`, or
/// `override_preset` when not empty, which wins over the file's), then the explicit keys.
SensorOptions parse_sensors(Reader& r, const YAML::Node& n, const std::string& override_preset) {
  std::string name = override_preset;
  const bool scalar = n.IsDefined() && n.IsScalar();
  const YAML::Node pn = scalar ? n : (n.IsDefined() && n.IsMap() ? n["preset"] : YAML::Node());
  const std::string path = scalar ? "sensors" : "sensors.preset";
  if (pn.IsDefined() && !pn.IsNull()) {
    const std::string in_file = r.scalar<std::string>(pn, path, "a sensor preset name");
    if (!sensor_preset(in_file)) r.fail(pn, path, "unknown sensor preset '" + in_file + "' (" + joined(sensor_preset_names()) + ")");
    if (name.empty()) name = in_file;
  }
  SensorOptions s;
  if (!name.empty()) {
    const auto preset = sensor_preset(name);
    if (!preset) throw InputError(r.file(), 0, "unknown sensor preset '" + name + "' (" + joined(sensor_preset_names()) + ")");
    s = *preset;
  }
  if (scalar || !n.IsDefined() || (n.IsMap() && n.size() == 0)) return s;
  OptionsVisitor v(r, n, "sensors");
  v.allow_preset();
  s.visit(v);
  v.finish();
  return s;
}

FaultOptions parse_faults(Reader& r, const YAML::Node& n) {
  FaultOptions f;
  OptionsVisitor v(r, n, "faults");
  f.visit(v);
  v.finish();
  return f;
}

void parse_walls(Reader& r, const YAML::Node& n, Scene& s) {
  if (!n.IsSequence()) r.fail(n, "walls", "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = Reader::index("walls", i);
    r.require_map(n[i], p, {"from", "to", "texture", "mirror", "pattern"});
    Wall w;
    if (!n[i]["from"] || !n[i]["to"]) r.fail(n[i], p, "needs 'from' and 'to'");
    w.from = r.vec<2>(n[i]["from"], p + ".from");
    w.to = r.vec<2>(n[i]["to"], p + ".to");
    if (n[i]["texture"]) w.texture = r.texture(n[i]["texture"], p + ".texture");
    if (n[i]["mirror"]) w.mirror = r.scalar<bool>(n[i]["mirror"], p + ".mirror", "true or false");
    if (n[i]["pattern"]) w.pattern = r.scalar<int>(n[i]["pattern"], p + ".pattern", "an integer");
    s.walls.push_back(w);
  }
}

/// `motion: {velocity: [vx, vy, vz], start: s, duration: s}`: a dynamic object.
void parse_box_motion(Reader& r, const YAML::Node& n, const std::string& p, Box& b) {
  r.require_map(n, p, {"velocity", "start", "duration"});
  if (!n["velocity"] || !n["duration"]) r.fail(n, p, "needs 'velocity' and 'duration'");
  b.velocity = r.vec<3>(n["velocity"], p + ".velocity");
  if (n["start"]) b.move_start = r.number(n["start"], p + ".start");
  b.move_duration = r.number(n["duration"], p + ".duration");
  if (!(b.move_start >= 0.0)) r.fail(n["start"], p + ".start", "must be >= 0");
  if (!(b.move_duration >= 0.0)) r.fail(n["duration"], p + ".duration", "must be >= 0");
  if (!b.velocity.allFinite() || !(b.velocity.norm() < 20.0)) r.fail(n["velocity"], p + ".velocity", "must be finite and below 20 m/s");
}

void parse_boxes(Reader& r, const YAML::Node& n, Scene& s) {
  if (!n.IsSequence()) r.fail(n, "boxes", "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = Reader::index("boxes", i);
    r.require_map(n[i], p, {"min", "max", "texture", "pattern", "motion"});
    if (!n[i]["min"] || !n[i]["max"]) r.fail(n[i], p, "needs 'min' and 'max'");
    Box b;
    b.min = r.vec<3>(n[i]["min"], p + ".min");
    b.max = r.vec<3>(n[i]["max"], p + ".max");
    if (n[i]["texture"]) b.texture = r.texture(n[i]["texture"], p + ".texture");
    if (n[i]["pattern"]) b.pattern = r.scalar<int>(n[i]["pattern"], p + ".pattern", "an integer");
    if (n[i]["motion"]) parse_box_motion(r, n[i]["motion"], p + ".motion", b);
    s.boxes.push_back(b);
  }
}

void parse_cylinders(Reader& r, const YAML::Node& n, Scene& s) {
  if (!n.IsSequence()) r.fail(n, "cylinders", "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = Reader::index("cylinders", i);
    r.require_map(n[i], p, {"center", "radius", "height", "texture", "pattern"});
    if (!n[i]["center"]) r.fail(n[i], p, "needs 'center'");
    Cylinder c;
    c.center = r.vec<2>(n[i]["center"], p + ".center");
    if (n[i]["radius"]) c.radius = r.number(n[i]["radius"], p + ".radius");
    if (n[i]["height"]) c.height = r.number(n[i]["height"], p + ".height");
    if (n[i]["texture"]) c.texture = r.texture(n[i]["texture"], p + ".texture");
    if (n[i]["pattern"]) c.pattern = r.scalar<int>(n[i]["pattern"], p + ".pattern", "an integer");
    s.cylinders.push_back(c);
  }
}

void parse_trajectory(Reader& r, const YAML::Node& n, Scene& s) {
  r.require_map(n, "trajectory",
                {"kind", "waypoints", "speed", "camera_height", "start_still", "end_still", "loops",
                 "corner_radius", "max_yaw_rate", "max_accel", "look_around_deg",
                 "look_around_period", "pitch_deg"});
  TrajectorySpec& t = s.trajectory;
  if (n["kind"]) {
    const std::string k = r.scalar<std::string>(n["kind"], "trajectory.kind", "wheeled or handheld");
    if (k == "wheeled") t.kind = TrajectoryKind::kWheeled;
    else if (k == "handheld") t.kind = TrajectoryKind::kHandheld;
    else r.fail(n["kind"], "trajectory.kind", "expected wheeled or handheld, got '" + k + "'");
  }
  if (t.kind == TrajectoryKind::kHandheld) t.camera_height = 1.4;
  struct Num { const char* key; double* field; };
  for (Num f : {Num{"speed", &t.speed}, Num{"camera_height", &t.camera_height},
                Num{"start_still", &t.start_still}, Num{"end_still", &t.end_still},
                Num{"corner_radius", &t.corner_radius}, Num{"max_yaw_rate", &t.max_yaw_rate},
                Num{"max_accel", &t.max_accel}, Num{"look_around_deg", &t.look_around_deg},
                Num{"look_around_period", &t.look_around_period}, Num{"pitch_deg", &t.pitch_deg}})
    if (n[f.key]) *f.field = r.number(n[f.key], std::string("trajectory.") + f.key);
  if (n["loops"]) t.loops = r.scalar<int>(n["loops"], "trajectory.loops", "an integer");
  const YAML::Node w = n["waypoints"];
  if (!w || !w.IsSequence() || w.size() < 2) r.fail(w ? w : n, "trajectory.waypoints", "expected a list of at least 2 points");
  r.remember(w, "trajectory.waypoints");
  for (std::size_t i = 0; i < w.size(); ++i) {
    const std::string p = Reader::index("trajectory.waypoints", i);
    const bool is3 = w[i].IsSequence() && w[i].size() == 3;
    if (is3 && t.kind == TrajectoryKind::kWheeled) r.fail(w[i], p, "wheeled waypoints are [x, y]");
    if (is3) t.waypoints.push_back(r.vec<3>(w[i], p));
    else {
      const Eigen::Vector2d xy = r.vec<2>(w[i], p);
      t.waypoints.emplace_back(xy.x(), xy.y(), std::numeric_limits<double>::quiet_NaN());
    }
  }
  for (auto& p : t.waypoints)
    if (std::isnan(p.z())) p.z() = s.floor_z + t.camera_height;
}

// ---- geometric validation ----------------------------------------------------------------

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool segments_cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return d1 * d2 < 0.0 && d3 * d4 < 0.0;
}

void validate_numbers(const Scene& s, const LineOf& line, const std::string& file) {
  auto bad = [&](const std::string& path, const std::string& why) { throw InputError(file, line(path), path + ": " + why); };
  if (!(s.ceiling_z > s.floor_z + 0.5)) bad("ceiling_z", "must be at least 0.5 m above floor_z");
  if (s.walls.empty()) bad("walls", "a scene needs at least one wall");
  const TrajectorySpec& t = s.trajectory;
  if (!(t.speed > 0.0 && t.speed < 10.0)) bad("trajectory.speed", "must be in (0, 10) m/s");
  if (!(t.start_still >= 0.0)) bad("trajectory.start_still", "must be >= 0");
  if (!(t.end_still >= 0.0)) bad("trajectory.end_still", "must be >= 0");
  if (t.loops < 1) bad("trajectory.loops", "must be >= 1");
  if (!(t.corner_radius > 0.0)) bad("trajectory.corner_radius", "must be > 0");
  if (!(t.max_yaw_rate > 0.0)) bad("trajectory.max_yaw_rate", "must be > 0");
  if (!(t.max_accel > 0.0)) bad("trajectory.max_accel", "must be > 0");
  if (!(t.look_around_period > 0.0)) bad("trajectory.look_around_period", "must be > 0");
  const auto& c = s.sensors.camera;
  if (c.width < 16 || c.height < 16) bad("sensors.camera.width", "image must be at least 16x16");
  if (!(c.rate_hz > 0.0)) bad("sensors.camera.rate_hz", "must be > 0");
  if (!(s.sensors.imu.rate_hz >= c.rate_hz)) bad("sensors.imu.rate_hz", "must be >= the camera rate");
  if (!(s.sensors.depth.max_range > s.sensors.depth.min_range)) bad("sensors.depth.max_range", "must exceed min_range");
}

void validate_sensor_effects(const Scene& s, const LineOf& line, const std::string& file) {
  auto bad = [&](const std::string& path, const std::string& why) { throw InputError(file, line(path), path + ": " + why); };
  const CameraOptions& c = s.sensors.camera;
  const DepthOptions& d = s.sensors.depth;
  const double period = 1.0 / c.rate_hz;
  if (c.distortion && c.explicit_distortion()) bad("sensors.camera.distortion", "give either distortion: true or k1..k4, not both");
  const auto model = parse_distortion_model(c.distortion_model);
  if (!model) bad("sensors.camera.distortion_model", "expected radtan or equidistant, got '" + c.distortion_model + "'");
  if (*model == DistortionModel::kRadtan && c.k4 != 0.0) bad("sensors.camera.k4", "k4 belongs to the equidistant model");
  if (*model == DistortionModel::kEquidistant && (c.p1 != 0.0 || c.p2 != 0.0))
    bad("sensors.camera.p1", "the equidistant model has no tangential terms");
  // Every pixel's ray comes from undistorting it: the lens must not fold back inside the image.
  if (!cid_sims_calibration(s.sensors).camera.invertible_over_image())
    bad("sensors.camera.k1", "the distortion folds back inside the image (no ray for some pixels)");
  if (!(c.readout_time >= 0.0 && c.readout_time <= period)) bad("sensors.camera.readout_time", "must be in [0, frame period]");
  if (c.rows_per_band < 1) bad("sensors.camera.rows_per_band", "must be >= 1");
  if (!(c.exposure_time >= 0.0 && c.exposure_time <= period)) bad("sensors.camera.exposure_time", "must be in [0, frame period]");
  if (c.blur_samples < 1 || c.blur_samples > 64) bad("sensors.camera.blur_samples", "must be in [1, 64]");
  if (const int k = static_cast<int>(std::lround(std::sqrt(std::max(c.area_samples, 0)))); c.area_samples < 1 || c.area_samples > 64 || k * k != c.area_samples)
    bad("sensors.camera.area_samples", "must be a square in [1, 64] (1, 4, 9, 16, 25, 36, 49, 64)");
  if (!(std::abs(d.time_offset) <= period)) bad("sensors.depth.time_offset", "must be within one frame period");
  if (!(d.readout_time >= 0.0 && d.readout_time <= period)) bad("sensors.depth.readout_time", "must be in [0, frame period]");
  if (d.edge_fattening_px < 0 || d.edge_fattening_px > 32) bad("sensors.depth.edge_fattening_px", "must be in [0, 32]");
  if (!(d.dark_threshold >= 0.0 && d.dark_threshold <= 255.0)) bad("sensors.depth.dark_threshold", "must be in [0, 255]");
  if (!(d.dark_hole_prob >= 0.0 && d.dark_hole_prob <= 1.0)) bad("sensors.depth.dark_hole_prob", "must be in [0, 1]");
  if (!(d.disparity_step >= 0.0 && d.disparity_step < 0.1)) bad("sensors.depth.disparity_step", "must be in [0, 0.1) 1/m");
  const ColorOptions& k = s.sensors.color;
  if (!(k.wb_red > 0.0 && k.wb_blue > 0.0)) bad("sensors.color.wb_red", "white balance gains must be > 0");
  if (!(k.gain_drift >= 0.0 && k.gain_drift < 1.0)) bad("sensors.color.gain_drift", "must be in [0, 1)");
  if (!(k.wb_drift >= 0.0 && k.wb_drift < 1.0)) bad("sensors.color.wb_drift", "must be in [0, 1)");
  const ImuOptions& i = s.sensors.imu;
  if (!(i.gyro_scale_sigma >= 0.0 && i.gyro_misalignment_sigma >= 0.0 && i.accel_scale_sigma >= 0.0 &&
        i.accel_misalignment_sigma >= 0.0))
    bad("sensors.imu.gyro_scale_sigma", "scale and misalignment sigmas must be >= 0");
}

void validate_faults(const Scene& s, const LineOf& line, const std::string& file) {
  auto bad = [&](const std::string& path, const std::string& why) { throw InputError(file, line(path), path + ": " + why); };
  const FaultOptions& f = s.faults;
  auto prob = [&](double p, const char* key) {
    if (!(p >= 0.0 && p <= 1.0)) bad(std::string("faults.") + key, "must be in [0, 1]");
  };
  prob(f.frame_drop_prob, "frame_drop_prob");
  prob(f.depth_drop_prob, "depth_drop_prob");
  if (!(f.drop_burst_duration >= 0.0)) bad("faults.drop_burst_duration", "must be >= 0");
  if (!(f.imu_gap_duration >= 0.0)) bad("faults.imu_gap_duration", "must be >= 0");
  if (!(f.blackout_duration >= 0.0)) bad("faults.blackout_duration", "must be >= 0");
  if (!(std::abs(f.depth_scale_error) < 0.5)) bad("faults.depth_scale_error", "must be within (-0.5, 0.5)");
  // Larger jitter than half a frame period would reorder the frames.
  if (!(f.timestamp_jitter >= 0.0 && f.timestamp_jitter < 0.5 / s.sensors.camera.rate_hz))
    bad("faults.timestamp_jitter", "must be in [0, half a frame period)");
  if (!(f.spin_rate_deg > 0.0 && f.spin_rate_deg <= 2000.0)) bad("faults.spin_rate_deg", "must be in (0, 2000] deg/s");
  if (!(std::abs(f.spin_angle_deg) <= 3600.0)) bad("faults.spin_angle_deg", "must be within +-3600 degrees");
  for (double t : {f.drop_burst_start, f.imu_gap_start, f.blackout_start, f.spin_start})
    if (!std::isfinite(t)) bad("faults", "start times must be finite");
}

void validate_solids(const Scene& s, const LineOf& line, const std::string& file) {
  auto bad = [&](const std::string& path, const std::string& why) { throw InputError(file, line(path), path + ": " + why); };
  for (std::size_t i = 0; i < s.walls.size(); ++i)
    if ((s.walls[i].to - s.walls[i].from).norm() < 1e-3)
      bad("walls[" + std::to_string(i) + "]", "wall of zero length");
  for (std::size_t i = 0; i < s.boxes.size(); ++i)
    if (!((s.boxes[i].max - s.boxes[i].min).minCoeff() > 1e-3))
      bad("boxes[" + std::to_string(i) + "]", "max must exceed min on every axis");
  for (std::size_t i = 0; i < s.cylinders.size(); ++i)
    if (!(s.cylinders[i].radius > 1e-3 && s.cylinders[i].height > 1e-3))
      bad("cylinders[" + std::to_string(i) + "]", "radius and height must be > 0");
}

void validate_waypoints(const Scene& s, const LineOf& line, const std::string& file) {
  auto bad = [&](const std::string& path, const std::string& why) { throw InputError(file, line(path), path + ": " + why); };
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const Wall& w : s.walls) {
    lo = lo.cwiseMin(w.from).cwiseMin(w.to);
    hi = hi.cwiseMax(w.from).cwiseMax(w.to);
  }
  const auto& wp = s.trajectory.waypoints;
  const double margin = 0.1;  // m: the camera body needs room
  for (std::size_t i = 0; i < wp.size(); ++i) {
    const std::string p = "trajectory.waypoints[" + std::to_string(i) + "]";
    const Eigen::Vector3d q = wp[i];
    if (q.x() <= lo.x() || q.y() <= lo.y() || q.x() >= hi.x() || q.y() >= hi.y() ||
        q.z() <= s.floor_z + 0.05 || q.z() >= s.ceiling_z - 0.05)
      bad(p, "camera outside the walls");
    for (std::size_t b = 0; b < s.boxes.size(); ++b) {
      const Box& box = s.boxes[b];
      if (((q.array() > box.min.array() - margin) && (q.array() < box.max.array() + margin)).all())
        bad(p, "waypoint inside boxes[" + std::to_string(b) + "]");
    }
    for (std::size_t c = 0; c < s.cylinders.size(); ++c) {
      const Cylinder& cy = s.cylinders[c];
      if ((q.head<2>() - cy.center).norm() < cy.radius + margin && q.z() < s.floor_z + cy.height + margin)
        bad(p, "waypoint inside cylinders[" + std::to_string(c) + "]");
    }
    if (i == 0) continue;
    for (std::size_t w = 0; w < s.walls.size(); ++w)
      if (segments_cross(wp[i - 1].head<2>(), q.head<2>(), s.walls[w].from, s.walls[w].to))
        bad(p, "the path from the previous waypoint passes through walls[" + std::to_string(w) + "]");
  }
}

void validate_with_lines(const Scene& s, const LineOf& line, const std::string& file) {
  validate_numbers(s, line, file);
  validate_sensor_effects(s, line, file);
  validate_faults(s, line, file);
  validate_solids(s, line, file);
  validate_waypoints(s, line, file);
}

}  // namespace

void validate_scene(const Scene& scene) {
  validate_with_lines(scene, [](const std::string&) { return 0L; }, scene.file.empty() ? scene.name : scene.file);
}

namespace {

Scene parse_scene_yaml(const std::string& yaml_text, const std::string& file, const std::string& sensors_preset) {
  Reader r(file);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, std::string("invalid YAML: ") + e.msg);
  }
  r.require_map(root, "", {"name", "seed", "floor_z", "ceiling_z", "walls", "boxes",
                                      "cylinders", "trajectory", "sensors", "faults"});
  Scene s;
  s.file = file;
  s.yaml_text = yaml_text;
  s.name = root["name"] ? r.scalar<std::string>(root["name"], "name", "a string") : "scene";
  if (root["seed"]) s.seed = r.scalar<std::uint64_t>(root["seed"], "seed", "a non-negative integer");
  if (root["floor_z"]) s.floor_z = r.number(root["floor_z"], "floor_z");
  if (root["ceiling_z"]) s.ceiling_z = r.number(root["ceiling_z"], "ceiling_z");
  if (!root["walls"]) r.fail(root, "walls", "missing (a scene needs walls)");
  parse_walls(r, root["walls"], s);
  if (root["boxes"]) parse_boxes(r, root["boxes"], s);
  if (root["cylinders"]) parse_cylinders(r, root["cylinders"], s);
  s.sensors = parse_sensors(r, root["sensors"], sensors_preset);
  if (root["faults"]) s.faults = parse_faults(r, root["faults"]);
  if (!root["trajectory"]) r.fail(root, "trajectory", "missing");
  parse_trajectory(r, root["trajectory"], s);
  validate_with_lines(s, [&r](const std::string& p) { return r.line_of(p); }, file);
  return s;
}

}  // namespace

Scene parse_scene(const std::string& yaml_text, const std::string& file, const std::string& sensors_preset) {
  try {
    return parse_scene_yaml(yaml_text, file, sensors_preset);
  } catch (const YAML::Exception& e) {  // any the reader does not turn into its own message
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, std::string("invalid YAML: ") + e.msg);
  }
}

Scene load_scene(const std::string& path, const std::string& sensors_preset) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path, sensors_preset);
}

}  // namespace pgdvio::sim
