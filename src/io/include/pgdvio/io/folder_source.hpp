#pragma once
// The dataset source shared by the folder formats (CID-SIMS, TUM RGB-D): an optional IMU text
// file and a list of colour/depth image pairs, merged in time order. Only the next rows of each
// list are held and an image is decoded when its frame is returned, so memory does not depend on
// the sequence's length.
#include <memory>
#include <optional>
#include <string>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/source_profile.hpp"
#include "pgdvio/io/text_table.hpp"

namespace pgdvio {

/// One colour/depth pair before decoding. Paths are as listed (relative to the folder).
struct FrameRecord {
  Timestamp t = 0;          ///< frame stamp (the colour image's), ns, camera clock
  Timestamp t_depth = 0;    ///< the depth image's stamp where the list gives one (0 = t), ns
  std::string color;        ///< colour image path as listed
  std::string depth;        ///< depth image path as listed
  std::string list_file;    ///< the list it came from, for messages
  long line = 0;            ///< its line there
};

/// Yields frame records in increasing time, reading its lists lazily.
class FrameList {
 public:
  virtual ~FrameList() = default;
  virtual const FrameRecord* peek() = 0;
  virtual FrameRecord pop() = 0;
  /// Frames this list will yield, if cheaply known (a pass over text files), else -1.
  virtual long count() const { return -1; }
  /// Colour images dropped for want of a depth partner (TUM pairing), so far.
  virtual long unpaired() const { return 0; }
};

/// `t gx gy gz ax ay az` rows (seconds, rad/s, m/s²) -> ImuSample.
class ImuTextReader {
 public:
  explicit ImuTextReader(const std::string& path) : rows_(path, 6, 6) {}
  /// Next sample's stamp without consuming it.
  std::optional<Timestamp> peek_time();
  ImuSample pop();
  long count_rows() const { return rows_.count_rows(); }
  const std::string& path() const { return rows_.path(); }

 private:
  TimedTextReader rows_;
};

/// How image paths resolve and what the depth values mean.
struct FrameDecoding {
  std::string root;            ///< the dataset folder; listed paths are relative to it
  double depth_scale = 1000;   ///< raw depth units per metre
  /// If a listed path does not exist, try <root>/<dir>/<file name> (TUM key-frame folders whose
  /// lists name the original sub-folders); empty = no fallback.
  std::string color_fallback_dir;
  std::string depth_fallback_dir;
};

/// Where a frame's time goes: reading the two files, and decoding + converting the images.
struct DecodeTimes {
  StageTime read;    ///< file bytes into memory
  StageTime decode;  ///< PNG/JPEG decoding, colour conversion, depth to metres
};

/// Decodes one record: colour as CV_8UC3 BGR (or CV_8UC1), depth as CV_32FC1 metres.
/// InputError "LIST:LINE: IMAGE: ..." for a missing/undecodable file, a depth image that is not
/// 16-bit single-channel, or sizes that differ from each other or from the camera.
/// `times` (optional) accumulates the read and decode times.
RgbdFrame decode_frame(const FrameRecord& rec, const FrameDecoding& how, const CameraModel& cam,
                       DecodeTimes* times = nullptr);

/// Counters of a folder source, for summaries.
struct FolderStats {
  long frames = 0;          ///< frames delivered
  long imu_samples = 0;     ///< IMU samples delivered
  long unpaired_color = 0;  ///< colour images without depth partner (dropped)
};

class FolderSource final : public DatasetSource {
 public:
  FolderSource(SensorCalibration calib, std::unique_ptr<FrameList> frames,
               std::unique_ptr<ImuTextReader> imu, FrameDecoding decoding);

  const SensorCalibration& calibration() const override { return calib_; }
  /// Frames are ordered by t_cam + time_offset against IMU stamps; a tie gives the IMU first,
  /// so the IMU up to a frame is available when it arrives.
  std::optional<SensorEvent> next() override;
  long frame_count() const override { return frame_count_; }
  bool has_imu() const { return imu_ != nullptr; }
  FolderStats stats() const;
  const FrameDecoding& decoding() const { return decoding_; }
  /// Read and decode times of the frames delivered so far.
  const DecodeTimes& decode_times() const { return times_; }

 private:
  SensorCalibration calib_;
  std::unique_ptr<FrameList> frames_;
  std::unique_ptr<ImuTextReader> imu_;
  FrameDecoding decoding_;
  long frame_count_ = -1;
  FolderStats stats_;
  DecodeTimes times_;
};

}  // namespace pgdvio
