#pragma once
// Opening a dataset: detect its kind, assemble its calibration (the dataset's own file, or the
// config's sensors.calibration, then the config's overrides), and return its source.
#include <memory>
#include <optional>
#include <string>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/config.hpp"

namespace pgdvio {

enum class DatasetKind { kCidSims, kTum, kBag };

const char* dataset_kind_name(DatasetKind kind);

/// What `path` is: a .bag file, a CID-SIMS folder (associations.txt + imu.txt or calibration.yaml),
/// or a TUM RGB-D folder (rgb.txt + depth.txt, or associate.txt). `format` other than "auto"
/// forces the kind. InputError when the path does not exist or is none of these.
DatasetKind detect_dataset(const std::string& path, const std::string& format = "auto");

/// The source for `path`. CID-SIMS: color/ + depth/ PNGs (16-bit, depth_factor or 1000 per metre),
/// imu.txt required, calibration.yaml (or sensors.calibration / sensors.camera). TUM: depth 5000
/// per metre, optional imu.txt taken in the camera frame with zero offset unless sensors.T_ItoC /
/// time_offset say otherwise, intrinsics from a calibration yaml in the folder, the config, or the
/// benchmark's defaults (525, 525, 319.5, 239.5). Bags: calibration from the config only.
std::unique_ptr<DatasetSource> open_dataset(const std::string& path, const Config& config);

/// The calibration open_dataset would use for `path` (without opening the streams).
SensorCalibration dataset_calibration(const std::string& path, const Config& config);

/// The ground-truth file of a folder dataset, if it has one: groundtruth.txt, pose.txt or
/// truth_cam_poses.txt (TUM format, camera in world).
std::optional<std::string> find_groundtruth(const std::string& dataset_path);

/// A path from the config file, made relative to the config file's folder.
std::string config_relative(const Config& config, const std::string& path);

}  // namespace pgdvio
