#pragma once
// A PNG encoder for the images the simulator writes: 8-bit grey, 8-bit BGR (stored as RGB) and
// 16-bit grey, with one filter for every row and libdeflate's compressor, into a single IDAT.
// Any PNG reader gives back the same pixels as cv::imwrite's file; the bytes differ from
// libpng's (another deflate, one IDAT).
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pgdvio::png {

struct EncodeOptions {
  /// Row filter of every row: 0 none, 1 sub, 2 up, 3 average, 4 Paeth (PNG spec §9.2).
  int filter = 1;
  /// libdeflate compression level, 0 (stored) to 12.
  int level = 1;

  template <class V>
  void visit(V& v) {
    v("filter", filter, "row filter of every row: 0 none, 1 sub, 2 up, 3 average, 4 Paeth");
    v("level", level, "libdeflate compression level, 0 (stored) to 12");
  }
};

/// The PNG file of a CV_8UC1, CV_8UC3 (BGR) or CV_16UC1 image. Deterministic: the same image and
/// options give the same bytes on any thread. Thread-safe (per-thread compressors).
std::vector<std::uint8_t> encode(const cv::Mat& image, const EncodeOptions& opt = {});

/// encode() written to `path`; false if the file cannot be written.
bool write_file(const std::string& path, const cv::Mat& image, const EncodeOptions& opt = {});

}  // namespace pgdvio::png
