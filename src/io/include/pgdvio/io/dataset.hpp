#pragma once
// Opening a dataset: detect its kind, assemble its calibration (the dataset's own file, or the
// config's sensors.calibration, then the config's overrides), and return its source.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/config.hpp"

namespace pgdvio {

enum class DatasetKind { kCidSims, kTum, kBag, kRealSense, kRos2 };

const char* dataset_kind_name(DatasetKind kind);

/// What `path` is: a .bag file (a RealSense SDK recording when it has the SDK's topics, else a
/// ROS1 bag), a ROS 2 bag (.db3, .mcap, or a folder with metadata.yaml), a CID-SIMS folder
/// (associations.txt + imu.txt or calibration.yaml), or a TUM RGB-D folder (rgb.txt + depth.txt,
/// or associate.txt). `format` other than "auto" forces the kind. InputError when the path does
/// not exist or is none of these.
DatasetKind detect_dataset(const std::string& path, const std::string& format = "auto");

/// The source for `path`. CID-SIMS: color/ + depth/ PNGs (16-bit, depth_factor or 1000 per metre),
/// imu.txt required, calibration.yaml (or sensors.calibration / sensors.camera). TUM: depth 5000
/// per metre, optional imu.txt taken in the camera frame with zero offset unless sensors.T_ItoC /
/// time_offset say otherwise, intrinsics from a calibration yaml in the folder, the config, or the
/// benchmark's defaults (525, 525, 319.5, 239.5). ROS1 and ROS 2 bags: calibration from the
/// config, intrinsics from bag.camera_info_topic if set. RealSense recordings: calibration,
/// topics and depth units from the file, depth registered to color, gyro and accel merged.
std::unique_ptr<DatasetSource> open_dataset(const std::string& path, const Config& config);

/// The calibration open_dataset would use for `path` (without opening the streams).
SensorCalibration dataset_calibration(const std::string& path, const Config& config);

/// What the dataset's reader found, one line each, for `pgdvio info`: the layout and topics of
/// RealSense and ROS 2 bags (nothing for the other kinds).
std::vector<std::string> dataset_notes(const std::string& path, const Config& config);

/// The ground-truth file of a folder dataset, if it has one: groundtruth.txt, pose.txt or
/// truth_cam_poses.txt (TUM format, camera in world).
std::optional<std::string> find_groundtruth(const std::string& dataset_path);

/// A path from the config file, made relative to the config file's folder.
std::string config_relative(const Config& config, const std::string& path);

}  // namespace pgdvio
