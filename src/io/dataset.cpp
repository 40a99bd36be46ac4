#include "pgdvio/io/dataset.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/bag_source.hpp"
#include "pgdvio/io/calibration.hpp"
#include "pgdvio/io/folder_source.hpp"
#include "pgdvio/io/frame_lists.hpp"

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

// Order of precedence: sensors.calibration file > the dataset's own > built-in default;
// then the sensors.* overrides; depth scale: dataset.depth_scale > file > format default.
Calibrated assemble_calibration(const fs::path& path, DatasetKind kind, const Config& config) {
  std::optional<CalibrationFile> file;
  if (!config.sensors.calibration.empty()) {
    file = read_calibration_file(config_relative(config, config.sensors.calibration));
  } else if (kind == DatasetKind::kCidSims && is_file(path / "calibration.yaml")) {
    file = read_calibration_file((path / "calibration.yaml").string());
  } else if (kind == DatasetKind::kTum) {
    file = tum_folder_calibration(path);
  }
  Calibrated out;
  if (file) {
    out.calib = file->calib;
    out.depth_scale = file->depth_scale;
  } else if (kind == DatasetKind::kTum) {
    out.calib = tum_default_calibration();
  } else if (!camera_given(config.sensors.camera)) {
    const std::string what = kind == DatasetKind::kBag ? "a bag carries no calibration"
                                                       : "no calibration.yaml in the folder";
    throw InputError(path.string(), 0,
                     what + ": give a config with sensors.calibration or sensors.camera "
                            "(e.g. config/vcu_rvi.yaml)");
  }
  apply_sensor_overrides(config.sensors, config.file, out.calib);
  check_sensor_calibration(out.calib, config.file.empty() ? path.string() : config.file);
  if (is_set(config.dataset.depth_scale)) out.depth_scale = config.dataset.depth_scale;
  if (!(out.depth_scale > 0)) out.depth_scale = kind == DatasetKind::kTum ? 5000.0 : 1000.0;
  return out;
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
  if (fs::is_regular_file(path, ec)) {
    if (is_bag_path(path)) return DatasetKind::kBag;
    throw InputError(path_text, 0, "not a dataset: expected a folder or a .bag file");
  }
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

std::unique_ptr<DatasetSource> open_dataset(const std::string& path, const Config& config) {
  switch (detect_dataset(path, config.dataset.format)) {
    case DatasetKind::kCidSims: return open_cid_sims(fs::path(path), config);
    case DatasetKind::kTum: return open_tum(fs::path(path), config);
    case DatasetKind::kBag: {
      const Calibrated c = assemble_calibration(fs::path(path), DatasetKind::kBag, config);
      return open_bag_source(path, config.bag, c.calib);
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
