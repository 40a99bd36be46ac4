#include "pgdvio/io/calibration.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>

#include "pgdvio/core/error.hpp"
#include "pgdvio/core/so3.hpp"

namespace pgdvio {
namespace {

// FileStorage reports no lines, so messages name the key. Ranges: kMaxImageSide, kMaxTimeOffset
// (calibration.hpp).
class Reader {
 public:
  Reader(const cv::FileStorage& fs, std::string file) : fs_(fs), file_(std::move(file)) {}

  bool has(const std::string& key) const { return !fs_[key].empty(); }

  double number(const cv::FileNode& node, const std::string& key) const {
    if (node.empty()) throw InputError(file_, 0, "missing entry '" + key + "'");
    if (!node.isReal() && !node.isInt()) throw InputError(file_, 0, "'" + key + "' is not a number");
    return static_cast<double>(node);
  }
  double number(const std::string& key) const { return number(fs_[key], key); }
  double number_or(const std::string& key, double fallback) const {
    return has(key) ? number(key) : fallback;
  }
  /// An image dimension: a whole number of pixels in [1, kMaxImageSide] (a double beyond int's
  /// range would make the conversion undefined).
  int pixels(const std::string& key) const { return image_side(number(key), key); }
  int pixels_or(const std::string& key, int fallback) const { return has(key) ? pixels(key) : fallback; }
  int image_side(double v, const std::string& key) const {
    if (!(v >= 1 && v <= kMaxImageSide) || v != std::floor(v)) {
      throw InputError(file_, 0, "'" + key + "' = " + std::to_string(v) + " is not an image size in pixels (1 to " +
                                     std::to_string(kMaxImageSide) + ")");
    }
    return static_cast<int>(v);
  }
  /// A camera-IMU time offset in seconds, or fallback; ns. Bounded so the conversion is exact.
  Timestamp offset_or(const std::string& key, double fallback) const {
    const double v = number_or(key, fallback);
    if (!(std::abs(v) <= kMaxTimeOffset)) {
      throw InputError(file_, 0, "'" + key + "' = " + std::to_string(v) + " s: a camera-IMU time offset must be within ±" +
                                     std::to_string(kMaxTimeOffset) + " s");
    }
    return seconds_to_ns(v);
  }
  double nested(const std::string& map, const std::string& key) const {
    return number(fs_[map][key], map + "." + key);
  }
  /// A text entry, or fallback when absent.
  std::string text_or(const std::string& key, const std::string& fallback) const {
    const cv::FileNode node = fs_[key];
    if (node.empty()) return fallback;
    if (!node.isString()) throw InputError(file_, 0, "'" + key + "' is not text");
    return static_cast<std::string>(node);
  }

  /// A matrix entry small enough to read: OpenCV allocates rows x cols as the file says before
  /// it reads the data, so a damaged header would ask for gigabytes. Calibration matrices hold
  /// at most 16 numbers; kMaxMatrixElements leaves room.
  bool small_matrix(const std::string& key) const {
    constexpr long kMaxMatrixElements = 64;
    const cv::FileNode n = fs_[key];
    if (n.isSeq()) return static_cast<long>(n.size()) <= kMaxMatrixElements;
    if (!n.isMap()) return true;  // left to OpenCV to refuse
    const cv::FileNode rows = n["rows"], cols = n["cols"], data = n["data"];
    if (!rows.isInt() || !cols.isInt()) return false;
    const long r = static_cast<int>(rows), c = static_cast<int>(cols);
    return r > 0 && c > 0 && r * c <= kMaxMatrixElements && static_cast<long>(data.size()) <= 4 * kMaxMatrixElements;
  }

  /// How many numbers a matrix entry holds (0 when it is absent or not a matrix).
  int element_count(const std::string& key) const {
    if (!small_matrix(key)) return 0;
    cv::Mat m;
    try {
      fs_[key] >> m;
    } catch (const cv::Exception&) {
      return 0;
    }
    return static_cast<int>(m.total());
  }

  /// A matrix entry with the given number of elements, row-major.
  cv::Mat matrix(const std::string& key, int elements) const {
    if (!small_matrix(key)) throw InputError(file_, 0, "matrix '" + key + "' is malformed or too large");
    cv::Mat m;
    try {
      fs_[key] >> m;
    } catch (const cv::Exception&) {
      m.release();
    }
    if (m.empty()) throw InputError(file_, 0, "missing or malformed matrix '" + key + "'");
    if (static_cast<int>(m.total()) != elements || m.channels() != 1) {
      throw InputError(file_, 0, "matrix '" + key + "' has " + std::to_string(m.total()) +
                                     " elements, expected " + std::to_string(elements));
    }
    cv::Mat d;
    m.reshape(1, 1).convertTo(d, CV_64F);
    return d;
  }

  const std::string& file() const { return file_; }

 private:
  const cv::FileStorage& fs_;
  std::string file_;
};

void set_transform_ItoC(const Reader& r, const cv::Mat& T, bool camera_to_imu,
                        const std::string& key, SensorCalibration& c) {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  rigid_from_row_major(T.ptr<double>(), r.file(), key, R, p);
  if (camera_to_imu) {
    // body_T_cam0 maps camera points into {I}: R = R_CtoI, p = p_CinI; invert it.
    c.R_ItoC = R.transpose();
    c.p_IinC = -R.transpose() * p;
  } else {
    c.R_ItoC = R;
    c.p_IinC = p;
  }
}

CalibrationFile read_entries(const cv::FileStorage& fs, const std::string& path);

void check_camera(const Reader& r, const CameraModel& cam) {
  if (!(cam.fx > 0 && cam.fy > 0)) throw InputError(r.file(), 0, "focal length must be positive");
  if (cam.width <= 0 || cam.height <= 0) throw InputError(r.file(), 0, "image size must be positive");
  check_distortion_invertible(cam, r.file(), "the distortion");
}

DistortionModel model_from_name(const Reader& r, const std::string& key, const std::string& name) {
  const std::optional<DistortionModel> m = parse_distortion_model(name);
  if (!m) {
    throw InputError(r.file(), 0,
                     "'" + key + "': unknown distortion model '" + name + "' (expected " + kDistortionModelNames + ")");
  }
  return *m;
}

// cam_d: radtan [k1 k2 p1 p2] or [k1 k2 p1 p2 k3] (OpenCV order); equidistant [k1 k2 k3 k4].
void read_cid_sims_distortion(const Reader& r, CameraModel& cam) {
  cam.distortion = model_from_name(r, "distortion_model", r.text_or("distortion_model", "radtan"));
  if (!r.has("cam_d")) return;
  const bool five = cam.distortion == DistortionModel::kRadtan && r.element_count("cam_d") == 5;
  const cv::Mat d = r.matrix("cam_d", five ? 5 : 4);
  const double* v = d.ptr<double>();
  cam.k1 = v[0];
  cam.k2 = v[1];
  if (cam.distortion == DistortionModel::kEquidistant) {
    cam.k3 = v[2];
    cam.k4 = v[3];
  } else {
    cam.p1 = v[2];
    cam.p2 = v[3];
    cam.k3 = five ? v[4] : 0.0;
  }
}

CalibrationFile read_cid_sims(const Reader& r) {
  CalibrationFile out;
  out.format = CalibrationFormat::kCidSims;
  SensorCalibration& c = out.calib;
  c.camera.width = r.pixels("cam_width");
  c.camera.height = r.pixels("cam_height");
  const cv::Mat k = r.matrix("cam_k", 4);
  c.camera.fx = k.at<double>(0);
  c.camera.fy = k.at<double>(1);
  c.camera.cx = k.at<double>(2);
  c.camera.cy = k.at<double>(3);
  read_cid_sims_distortion(r, c.camera);
  set_transform_ItoC(r, r.matrix("T_ItoC", 16), false, "T_ItoC", c);
  c.time_offset = r.offset_or("timeshift_CtoI", 0.0);
  c.imu.gyro_noise = r.number_or("gyroscope_noise_density", c.imu.gyro_noise);
  c.imu.gyro_walk = r.number_or("gyroscope_random_walk", c.imu.gyro_walk);
  c.imu.accel_noise = r.number_or("accelerometer_noise_density", c.imu.accel_noise);
  c.imu.accel_walk = r.number_or("accelerometer_random_walk", c.imu.accel_walk);
  c.imu.rate_hz = r.number_or("imu_rate", c.imu.rate_hz);
  c.gravity = r.number_or("gravity", c.gravity);
  out.depth_scale = r.number_or("depth_factor", 0.0);
  return out;
}

// The camodocal camera file that VINS (and so VCU-RVI) uses. PINHOLE: projection fx fy cx cy,
// distortion k1 k2 p1 p2. KANNALA_BRANDT: projection k2 k3 k4 k5 mu mv u0 v0, where camodocal's
// θ_d = θ + k2 θ³ + k3 θ⁵ + k4 θ⁷ + k5 θ⁹ is the equidistant model with k1..k4 = its k2..k5.
void read_vcu_rvi_camera(const Reader& r, CameraModel& cam) {
  const std::string type = r.text_or("model_type", "PINHOLE");
  const std::string p = "projection_parameters";
  if (type == "KANNALA_BRANDT") {
    cam.distortion = DistortionModel::kEquidistant;
    cam.fx = r.nested(p, "mu");
    cam.fy = r.nested(p, "mv");
    cam.cx = r.nested(p, "u0");
    cam.cy = r.nested(p, "v0");
    cam.k1 = r.nested(p, "k2");
    cam.k2 = r.nested(p, "k3");
    cam.k3 = r.nested(p, "k4");
    cam.k4 = r.nested(p, "k5");
    return;
  }
  if (type != "PINHOLE") {
    throw InputError(r.file(), 0, "model_type '" + type + "' is not supported (PINHOLE or KANNALA_BRANDT)");
  }
  cam.fx = r.nested(p, "fx");
  cam.fy = r.nested(p, "fy");
  cam.cx = r.nested(p, "cx");
  cam.cy = r.nested(p, "cy");
  if (r.has("distortion_parameters")) {
    cam.k1 = r.nested("distortion_parameters", "k1");
    cam.k2 = r.nested("distortion_parameters", "k2");
    cam.p1 = r.nested("distortion_parameters", "p1");
    cam.p2 = r.nested("distortion_parameters", "p2");
  }
}

CalibrationFile read_vcu_rvi(const Reader& r) {
  CalibrationFile out;
  out.format = CalibrationFormat::kVcuRvi;
  SensorCalibration& c = out.calib;
  c.camera.width = r.pixels("image_width");
  c.camera.height = r.pixels("image_height");
  read_vcu_rvi_camera(r, c.camera);
  set_transform_ItoC(r, r.matrix("body_T_cam0", 16), true, "body_T_cam0", c);
  // VINS: "image clock + td = IMU clock", the same sign as our t_imu = t_cam + offset.
  c.time_offset = r.offset_or("td", 0.0);
  // VINS' acc_n/gyr_n/acc_w/gyr_w are used by it as continuous-time densities (deliberately
  // inflated); they are taken over as they are.
  c.imu.accel_noise = r.number_or("acc_n", c.imu.accel_noise);
  c.imu.gyro_noise = r.number_or("gyr_n", c.imu.gyro_noise);
  c.imu.accel_walk = r.number_or("acc_w", c.imu.accel_walk);
  c.imu.gyro_walk = r.number_or("gyr_w", c.imu.gyro_walk);
  c.gravity = r.number_or("g_norm", c.gravity);
  return out;
}

CalibrationFile read_orb_slam(const Reader& r) {
  CalibrationFile out;
  out.format = CalibrationFormat::kOrbSlam;
  CameraModel& cam = out.calib.camera;
  cam.fx = r.number("Camera.fx");
  cam.fy = r.number("Camera.fy");
  cam.cx = r.number("Camera.cx");
  cam.cy = r.number("Camera.cy");
  // ORB-SLAM3 names the fisheye model Camera.type "KannalaBrandt8" (Camera.k1..k4); ORB-SLAM2's
  // files have no type and the radtan Camera.k1 k2 p1 p2 [k3].
  const std::string type = r.text_or("Camera.type", "PinHole");
  if (type == "KannalaBrandt8") {
    cam.distortion = DistortionModel::kEquidistant;
  } else if (type != "PinHole") {
    throw InputError(r.file(), 0, "Camera.type '" + type + "' is not supported (PinHole or KannalaBrandt8)");
  }
  cam.k1 = r.number_or("Camera.k1", 0.0);
  cam.k2 = r.number_or("Camera.k2", 0.0);
  cam.k3 = r.number_or("Camera.k3", 0.0);
  if (cam.distortion == DistortionModel::kEquidistant) {
    cam.k4 = r.number_or("Camera.k4", 0.0);
  } else {
    cam.p1 = r.number_or("Camera.p1", 0.0);
    cam.p2 = r.number_or("Camera.p2", 0.0);
  }
  cam.width = r.pixels_or("Camera.width", 640);
  cam.height = r.pixels_or("Camera.height", 480);
  out.depth_scale = r.number_or("DepthMapFactor", 0.0);
  return out;
}

}  // namespace

void check_distortion_invertible(const CameraModel& cam, const std::string& file, const std::string& what) {
  // Undistortion (every back-projected ray) needs the inverse over the whole image; a lens model
  // that folds back inside it was fitted beyond its range or mistyped.
  if (!cam.invertible_over_image()) {
    throw InputError(file, 0, what + " (" + distortion_model_name(cam.distortion) +
                                  ") has no inverse over the whole " + std::to_string(cam.width) + "x" +
                                  std::to_string(cam.height) +
                                  " image: it folds back (check the coefficients and the model)");
  }
}

void check_sensor_calibration(const SensorCalibration& c, const std::string& file) {
  const CameraModel& cam = c.camera;
  auto fail = [&file](const std::string& what) { throw InputError(file, 0, "calibration: " + what); };
  if (cam.width < 1 || cam.height < 1 || cam.width > kMaxImageSide || cam.height > kMaxImageSide)
    fail("image size " + std::to_string(cam.width) + "x" + std::to_string(cam.height) + " is outside 1.." +
         std::to_string(kMaxImageSide) + " pixels");
  for (double v : {cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2, cam.p1, cam.p2, cam.k3, cam.k4})
    if (!std::isfinite(v)) fail("the camera intrinsics or distortion are not finite");
  if (!(cam.fx > 0 && cam.fy > 0)) fail("focal length must be positive (fx, fy)");
  const ImuNoise& n = c.imu;
  for (double v : {n.gyro_noise, n.gyro_walk, n.accel_noise, n.accel_walk})
    if (!(v > 0 && std::isfinite(v))) fail("IMU noise densities must be positive and finite");
  if (!(n.rate_hz > 0 && n.rate_hz <= 100000)) fail("IMU rate " + std::to_string(n.rate_hz) + " Hz is outside (0, 100000]");
  if (!(c.gravity > 0 && c.gravity <= 100)) fail("gravity " + std::to_string(c.gravity) + " m/s^2 is outside (0, 100]");
  if (std::llabs(c.time_offset) > seconds_to_ns(kMaxTimeOffset))
    fail("the camera-IMU time offset is beyond ±" + std::to_string(kMaxTimeOffset) + " s");
  if (!c.R_ItoC.allFinite() || !c.p_IinC.allFinite()) fail("the IMU-camera transform is not finite");
}

void rigid_from_row_major(const double* m16, const std::string& file, const std::string& what,
                          Eigen::Matrix3d& R, Eigen::Vector3d& p) {
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> T(m16);
  if (!T.allFinite()) throw InputError(file, 0, what + " has non-finite entries");
  const Eigen::Matrix3d R_raw = T.topLeftCorner<3, 3>();
  const double ortho_err = (R_raw * R_raw.transpose() - Eigen::Matrix3d::Identity()).norm();
  if (ortho_err > 1e-3 || R_raw.determinant() < 0 ||
      (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
    throw InputError(file, 0, what + " is not a rigid transform [R p; 0 0 0 1]");
  }
  R = orthonormalize(R_raw);
  p = T.topRightCorner<3, 1>();
}

CalibrationFile read_calibration_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "no such file");
  // CID-SIMS' own file indents matrix rows with tabs, which OpenCV's YAML parser refuses; tabs
  // carry no meaning in these files, so each is read as four spaces (deeper than any key).
  std::ifstream in(path, std::ios::binary);
  std::string text;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    if (*it == '\t') {
      text += "    ";
    } else {
      text += *it;
    }
  }
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw InputError(path, 0, "cannot parse as an OpenCV YAML file: " + e.err);
  } catch (const std::exception& e) {  // OpenCV 4.6's parser also lets std::length_error out
    throw InputError(path, 0, std::string("cannot parse as an OpenCV YAML file: ") + e.what());
  }
  if (!fs.isOpened()) throw InputError(path, 0, "cannot parse as an OpenCV YAML file");
  try {
    return read_entries(fs, path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // cv::Exception and the like from a damaged node
    throw InputError(path, 0, std::string("malformed entry: ") + e.what());
  }
}

namespace {

CalibrationFile read_entries(const cv::FileStorage& fs, const std::string& path) {
  const Reader r(fs, path);
  CalibrationFile out;
  if (r.has("cam_k")) {
    out = read_cid_sims(r);
  } else if (r.has("projection_parameters")) {
    out = read_vcu_rvi(r);
  } else if (r.has("Camera.fx")) {
    out = read_orb_slam(r);
  } else {
    throw InputError(path, 0,
                     "unknown calibration format (expected cam_k, projection_parameters or "
                     "Camera.fx)");
  }
  check_camera(r, out.calib.camera);
  return out;
}

}  // namespace

}  // namespace pgdvio
