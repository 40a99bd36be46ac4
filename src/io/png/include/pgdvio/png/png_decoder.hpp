#pragma once
// A PNG decoder for the formats pgdvio's datasets use: 8-bit grey, 8-bit RGB and 16-bit grey
// (depth), non-interlaced, without transparency. It gives the same pixels as
// cv::imdecode(bytes, cv::IMREAD_UNCHANGED) (RGB as BGR, 16-bit samples in host order) at about
// half its cost: libdeflate inflates the whole image data in one call, where libpng feeds zlib
// row by row. Anything else (palette, alpha, tRNS, interlace, other bit depths) is declined, so
// the caller falls back to OpenCV; so is any file the decoder finds damaged, since libpng accepts
// some damage (a bad CRC in an ancillary chunk) that this decoder does not look into.
//
//   const png::DecodeResult r = png::decode(bytes.data(), bytes.size());
//   cv::Mat m = r.status == png::DecodeStatus::kDecoded ? r.image : cv::imdecode(bytes, -1);
#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace pgdvio::png {

enum class DecodeStatus {
  kDecoded,      ///< `image` holds the pixels
  kUnsupported,  ///< a valid-looking PNG (or not a PNG) of a kind this decoder leaves to OpenCV
  kCorrupt,      ///< damaged: `reason` says where (OpenCV may still accept some damage)
};

struct DecodeResult {
  DecodeStatus status = DecodeStatus::kUnsupported;
  cv::Mat image;       ///< CV_8UC1, CV_8UC3 (BGR) or CV_16UC1 when decoded
  std::string reason;  ///< why it was not decoded, e.g. "IDAT: CRC mismatch"
};

/// True if the bytes start with the PNG signature.
bool has_png_signature(const std::uint8_t* data, std::size_t size);

/// Decodes a whole PNG file held in memory. Never throws on bad data; thread-safe (per-thread
/// scratch buffers and inflater).
DecodeResult decode(const std::uint8_t* data, std::size_t size);

}  // namespace pgdvio::png
