#pragma once
// Trajectories as files: TUM (`t tx ty tz qx qy qz qw`, seconds, exactly 8 columns) and EuRoC/ASL
// csv (`t[ns], px, py, pz, qw, qx, qy, qz, ...`). A pose is body {B} in world {W}: p_BinW and the
// Hamilton quaternion q_BtoW (rotates body vectors into the world, docs/conventions.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "pgdvio/core/time.hpp"

namespace pgdvio {

/// A time-ordered sequence of poses; stamps strictly increase.
struct Trajectory {
  std::vector<Timestamp> stamps;                 ///< ns
  std::vector<Eigen::Vector3d> p_BinW;           ///< m
  std::vector<Eigen::Quaterniond> q_BtoW;        ///< unit, Hamilton

  std::size_t size() const { return stamps.size(); }
  bool empty() const { return stamps.empty(); }
  void push_back(Timestamp t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    stamps.push_back(t);
    p_BinW.push_back(p);
    q_BtoW.push_back(q);
  }
};

/// How a reader treats a repeated stamp. Rejecting is the default; TUM's own fr2/desk ground truth
/// repeats one stamp with two poses, and evo's nearest-stamp search then always takes the first.
struct TrajectoryReadOptions {
  /// Drop a pose whose stamp equals the previous one instead of rejecting the file.
  bool keep_first_duplicate = false;

  template <class V>
  void visit(V& v) {
    v("keep_first_duplicate", keep_first_duplicate, "drop a repeated stamp's later poses instead of failing");
  }
};

/// What a reader skipped.
struct TrajectoryReadReport {
  std::size_t duplicates_dropped = 0;  ///< poses dropped for a repeated stamp
};

/// Reads a TUM trajectory. Blank lines and lines starting with '#' are skipped. Throws InputError
/// with file:line on a missing file, a line without exactly 8 numbers, a zero quaternion, or a
/// stamp not after the previous one; on an empty file (line 0).
Trajectory read_tum_trajectory(const std::filesystem::path& file, const TrajectoryReadOptions& options = {},
                               TrajectoryReadReport* report = nullptr);

/// Reads an EuRoC/ASL csv (ground truth `data.csv` or a 8-column pose csv): the first 8 columns
/// are t[ns], p xyz [m], q w x y z; further columns (velocity, biases) are ignored.
Trajectory read_euroc_trajectory(const std::filesystem::path& file, const TrajectoryReadOptions& options = {},
                                 TrajectoryReadReport* report = nullptr);

/// Reads either format: a first data line containing ',' means EuRoC csv, otherwise TUM.
Trajectory read_trajectory(const std::filesystem::path& file, const TrajectoryReadOptions& options = {},
                           TrajectoryReadReport* report = nullptr);

/// Writes a TUM trajectory (stamps with 9 decimals, values round-trip exact). Writes a temporary
/// file beside `file` and renames it, so a failure leaves no partial file. Throws InputError.
void write_tum_trajectory(const std::filesystem::path& file, const Trajectory& trajectory);

/// Parses a decimal seconds string ("1305031102.160407") into exact nanoseconds (digits past the
/// ninth decimal are rounded). Returns false on anything that is not a plain decimal number.
bool parse_seconds_ns(const char* begin, const char* end, Timestamp& out);

}  // namespace pgdvio
