#include "pgdvio/io/dataset.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/bag_source.hpp"
#include "pgdvio/io/calibration.hpp"
#include "pgdvio/io/folder_source.hpp"
#include "pgdvio/io/frame_lists.hpp"
#include "pgdvio/io/realsense_bag.hpp"
#include "pgdvio/io/ros2_source.hpp"

namespace fs = std::filesystem;

namespace pgdvio {
namespace {

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool is_bag_path(const fs::path& p) { return p.extension() == ".bag"; }

bool camera_given(const CameraOverrides& c) {
  return is_set(c.fx) && is_set(c.fy) && is_set(c.cx) && is_set(c.cy);
}

// The benchmark's stated defaults for its (unrectified) ROS driver images.
SensorCalibration tum_default_calibration() {
  SensorCalibration c;
  c.camera.width = 640;
  c.camera.height = 480;
  c.camera.fx = 525.0;
  c.camera.fy = 525.0;
  c.camera.cx = 319.5;
  c.camera.cy = 239.5;
  return c;
}

// A TUM folder may carry an ORB-SLAM-style yaml (TUM3.yaml): the first *.yaml that reads.
std::optional<CalibrationFile> tum_folder_calibration(const fs::path& dir) {
  std::vector<fs::path> yamls;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") yamls.push_back(e.path());
  }
  std::sort(yamls.begin(), yamls.end());
  for (const fs::path& y : yamls) {
    try {
      return read_calibration_file(y.string());
    } catch (const InputError&) {
      // Not a calibration file; other yaml files may live there too.
    }
  }
  return std::nullopt;
}

struct Calibrated {
  SensorCalibration calib;
  double depth_scale = 0.0;  // 0 = the format's default
};

bool is_ros_bag(DatasetKind kind) { return kind == DatasetKind::kBag || kind == DatasetKind::kRos2; }

SensorCalibration realsense_calibration(const RealSenseRecording& rs) {
  SensorCalibration c;
  c.camera = rs.color_camera;
  c.R_ItoC = rs.R_ItoC;
  c.p_IinC = rs.p_IinC;
  return c;
}

CameraModel camera_info_intrinsics(const fs::path& path, DatasetKind kind, const std::string& topic) {
  return kind == DatasetKind::kRos2 ? ros2_camera_info(path.string(), topic)
                                    : bag_camera_info(path.string(), topic);
}

// Order of precedence: sensors.calibration file > the dataset's own > built-in default; then a
// bag's camera_info topic for the intrinsics, then the sensors.* overrides; depth scale:
// dataset.depth_scale > file > format default.
Calibrated assemble_calibration(const fs::path& path, DatasetKind kind, const Config& config,
                                const RealSenseRecording* rs = nullptr) {
  std::optional<CalibrationFile> file;
  if (!config.sensors.calibration.empty()) {
    file = read_calibration_file(config_relative(config, config.sensors.calibration));
  } else if (kind == DatasetKind::kCidSims && is_file(path / "calibration.yaml")) {
    file = read_calibration_file((path / "calibration.yaml").string());
  } else if (kind == DatasetKind::kTum) {
    file = tum_folder_calibration(path);
  }
  Calibrated out;
  const bool camera_info = is_ros_bag(kind) && !config.bag.camera_info_topic.empty();
  if (file) {
    out.calib = file->calib;
    out.depth_scale = file->depth_scale;
  } else if (kind == DatasetKind::kTum) {
    out.calib = tum_default_calibration();
  } else if (kind == DatasetKind::kRealSense) {
    out.calib = realsense_calibration(rs ? *rs : probe_realsense_bag(path.string()));
  } else if (!camera_given(config.sensors.camera) && !camera_info) {
    const std::string what = kind == DatasetKind::kBag    ? "a bag carries no calibration"
                             : kind == DatasetKind::kRos2 ? "a ROS 2 bag carries no calibration"
                                                          : "no calibration.yaml in the folder";
    throw InputError(path.string(), 0,
                     what + ": give a config with sensors.calibration or sensors.camera" +
                         (is_ros_bag(kind) ? " or bag.camera_info_topic" : "") +
                         " (e.g. config/vcu_rvi.yaml)");
  }
  if (camera_info) out.calib.camera = camera_info_intrinsics(path, kind, config.bag.camera_info_topic);
  apply_sensor_overrides(config.sensors, config.file, out.calib);
  check_sensor_calibration(out.calib, config.file.empty() ? path.string() : config.file);
  if (is_set(config.dataset.depth_scale)) out.depth_scale = config.dataset.depth_scale;
  // 16-bit depth in ROS bags is in millimetres (REP 118) whatever a calibration file says.
  if (is_ros_bag(kind) && !is_set(config.dataset.depth_scale)) out.depth_scale = 1000.0;
  if (!(out.depth_scale > 0)) out.depth_scale = kind == DatasetKind::kTum ? 5000.0 : 1000.0;
  return out;
}

std::unique_ptr<DatasetSource> open_realsense(const fs::path& path, const Config& config) {
  const RealSenseRecording rs = probe_realsense_bag(path.string());
  const Calibrated c = assemble_calibration(path, DatasetKind::kRealSense, config, &rs);
  BagOptions topics = config.bag;  // max_pair_dt from the config; the topics are the SDK's
  topics.color_topic = rs.color_topic;
  topics.depth_topic = rs.depth_topic;
  topics.imu_topic = rs.gyro_topic;
  topics.accel_topic = rs.accel_topic;
  topics.accel_scale = 1.0;  // the SDK records m/s²
  BagExtras extras;
  // The recording's own depth unit, whatever a calibration file given in the config says.
  extras.depth_units_per_metre =
      is_set(config.dataset.depth_scale) ? config.dataset.depth_scale : 1.0 / rs.depth_unit_m;
  extras.registration = std::make_shared<DepthRegistration>(rs.depth_camera, c.calib.camera, rs.R_DtoC, rs.p_DinC);
  return open_bag_source(path.string(), topics, c.calib, extras);
}

std::unique_ptr<DatasetSource> open_cid_sims(const fs::path& dir, const Config& config) {
  const Calibrated c = assemble_calibration(dir, DatasetKind::kCidSims, config);
  if (!is_file(dir / "associations.txt")) {
    throw InputError((dir / "associations.txt").string(), 0, "no such file");
  }
  if (!is_file(dir / "imu.txt")) throw InputError((dir / "imu.txt").string(), 0, "no such file");
  FrameDecoding how;
  how.root = dir.string();
  how.depth_scale = c.depth_scale;
  auto imu = std::make_unique<ImuTextReader>((dir / "imu.txt").string());
  if (!imu->peek_time()) throw InputError(imu->path(), 0, "no IMU samples");
  auto frames = make_association_list((dir / "associations.txt").string());
  if (frames->count() == 0) throw InputError((dir / "associations.txt").string(), 0, "no frames");
  return std::make_unique<FolderSource>(c.calib, std::move(frames), std::move(imu), how);
}

std::unique_ptr<DatasetSource> open_tum(const fs::path& dir, const Config& config) {
  const Calibrated c = assemble_calibration(dir, DatasetKind::kTum, config);
  std::unique_ptr<FrameList> frames;
  if (is_file(dir / "rgb.txt") && is_file(dir / "depth.txt")) {
    frames = make_tum_pair_list((dir / "rgb.txt").string(), (dir / "depth.txt").string(),
                                seconds_to_ns(config.dataset.max_pair_dt));
  } else if (is_file(dir / "associate.txt")) {
    frames = make_association_list((dir / "associate.txt").string());
  } else {
    throw InputError(dir.string(), 0, "TUM folder without rgb.txt + depth.txt or associate.txt");
  }
  if (frames->count() == 0) {
    throw InputError(dir.string(), 0,
                     "no colour/depth pairs (dataset.max_pair_dt = " +
                         std::to_string(config.dataset.max_pair_dt) + " s)");
  }
  std::unique_ptr<ImuTextReader> imu;
  if (is_file(dir / "imu.txt")) imu = std::make_unique<ImuTextReader>((dir / "imu.txt").string());
  FrameDecoding how;
  how.root = dir.string();
  how.depth_scale = c.depth_scale;
  how.color_fallback_dir = "rgb";
  how.depth_fallback_dir = "depth";
  return std::make_unique<FolderSource>(c.calib, std::move(frames), std::move(imu), how);
}

}  // namespace

const char* dataset_kind_name(DatasetKind kind) {
  switch (kind) {
    case DatasetKind::kCidSims: return "CID-SIMS folder";
    case DatasetKind::kTum: return "TUM RGB-D folder";
    case DatasetKind::kBag: return "ROS1 bag";
    case DatasetKind::kRealSense: return "RealSense SDK bag";
    case DatasetKind::kRos2: return "ROS 2 bag";
  }
  return "?";
}

DatasetKind detect_dataset(const std::string& path_text, const std::string& format) {
  const fs::path path(path_text);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path_text, 0, "no such file or folder");
  if (format == "cid_sims") return DatasetKind::kCidSims;
  if (format == "tum") return DatasetKind::kTum;
  if (format == "bag") return DatasetKind::kBag;
  if (format == "realsense") return DatasetKind::kRealSense;
  if (format == "ros2") return DatasetKind::kRos2;
  if (fs::is_regular_file(path, ec)) {
    if (is_bag_path(path)) return is_realsense_bag(path_text) ? DatasetKind::kRealSense : DatasetKind::kBag;
    if (is_ros2_bag(path_text)) return DatasetKind::kRos2;
    throw InputError(path_text, 0, "not a dataset: expected a folder, a .bag, .db3 or .mcap file");
  }
  if (is_ros2_bag(path_text)) return DatasetKind::kRos2;
  const bool assoc = is_file(path / "associations.txt");
  if (assoc && (is_file(path / "imu.txt") || is_file(path / "calibration.yaml"))) {
    return DatasetKind::kCidSims;
  }
  if ((is_file(path / "rgb.txt") && is_file(path / "depth.txt")) || is_file(path / "associate.txt")) {
    return DatasetKind::kTum;
  }
  if (assoc) return DatasetKind::kCidSims;
  throw InputError(path_text, 0,
                   "not a dataset folder: expected associations.txt (CID-SIMS) or rgb.txt + "
                   "depth.txt / associate.txt (TUM RGB-D)");
}

SensorCalibration dataset_calibration(const std::string& path, const Config& config) {
  const DatasetKind kind = detect_dataset(path, config.dataset.format);
  return assemble_calibration(fs::path(path), kind, config).calib;
}

std::vector<std::string> dataset_notes(const std::string& path, const Config& config) {
  std::vector<std::string> notes;
  const DatasetKind kind = detect_dataset(path, config.dataset.format);
  if (kind == DatasetKind::kRealSense) {
    const RealSenseRecording rs = probe_realsense_bag(path);
    notes.push_back("color " + rs.color_topic);
    notes.push_back("depth " + rs.depth_topic + " (registered to color)");
    for (const std::string& n : rs.notes) notes.push_back(n);
  } else if (kind == DatasetKind::kRos2) {
    const Ros2BagSummary s = ros2_bag_summary(path);
    notes.push_back("storage " + s.storage + ", " + std::to_string(s.files.size()) + " file(s)");
    for (const auto& t : s.topics)
      notes.push_back("topic " + t.name + " " + t.type + " " +
                      (t.count < 0 ? std::string("? messages") : std::to_string(t.count) + " messages"));
  }
  return notes;
}

std::unique_ptr<DatasetSource> open_dataset(const std::string& path, const Config& config) {
  switch (detect_dataset(path, config.dataset.format)) {
    case DatasetKind::kCidSims: return open_cid_sims(fs::path(path), config);
    case DatasetKind::kTum: return open_tum(fs::path(path), config);
    case DatasetKind::kBag: {
      const Calibrated c = assemble_calibration(fs::path(path), DatasetKind::kBag, config);
      BagExtras extras;
      extras.depth_units_per_metre = c.depth_scale;
      return open_bag_source(path, config.bag, c.calib, extras);
    }
    case DatasetKind::kRealSense: return open_realsense(fs::path(path), config);
    case DatasetKind::kRos2: {
      const Calibrated c = assemble_calibration(fs::path(path), DatasetKind::kRos2, config);
      return open_ros2_source(path, config.bag, c.calib, c.depth_scale);
    }
  }
  return nullptr;
}

std::optional<std::string> find_groundtruth(const std::string& dataset_path) {
  for (const char* name : {"groundtruth.txt", "pose.txt", "truth_cam_poses.txt"}) {
    const fs::path p = fs::path(dataset_path) / name;
    if (is_file(p)) return p.string();
  }
  return std::nullopt;
}

std::string config_relative(const Config& config, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute() || config.file.empty()) return p.string();
  return (fs::path(config.file).parent_path() / p).string();
}

}  // namespace pgdvio
