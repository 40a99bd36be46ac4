#include "pgdvio/png/png_encoder.hpp"

#include <libdeflate.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "pgdvio/core/assert.hpp"
#include "png_chunks.hpp"

namespace pgdvio::png {
namespace {

using detail::store_be32;

/// One compressor per (thread, level): allocating one costs more than compressing a small image.
libdeflate_compressor* compressor(int level) {
  struct Cache {
    std::array<libdeflate_compressor*, 13> by_level{};
    ~Cache() {
      for (libdeflate_compressor* c : by_level)
        if (c) libdeflate_free_compressor(c);
    }
  };
  thread_local Cache cache;
  libdeflate_compressor*& c = cache.by_level[static_cast<std::size_t>(level)];
  if (!c) c = libdeflate_alloc_compressor(level);
  PGDVIO_ASSERT(c != nullptr);
  return c;
}

/// Appends a chunk: length, type, data, CRC over type and data.
void put_chunk(std::vector<std::uint8_t>& out, const char* type, const std::uint8_t* data, std::size_t n) {
  const std::size_t at = out.size();
  out.resize(at + 12 + n);
  store_be32(&out[at], static_cast<std::uint32_t>(n));
  std::memcpy(&out[at + 4], type, 4);
  if (n > 0) std::memcpy(&out[at + 8], data, n);
  store_be32(&out[at + 8 + n], libdeflate_crc32(0, &out[at + 4], n + 4));
}

/// The row in PNG byte order (RGB, big-endian 16-bit) from OpenCV's (BGR, host order).
void png_order(const std::uint8_t* in, std::uint8_t* out, std::size_t n, int bpp) {
  if (bpp == 1) {
    std::memcpy(out, in, n);
    return;
  }
  for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(bpp))
    for (int k = 0; k < bpp; ++k) out[i + static_cast<std::size_t>(k)] = in[i + static_cast<std::size_t>(bpp - 1 - k)];
}

/// Filters row x (PNG order) against the row above (zeros for the first row) into out.
void filter_row(int filter, const std::uint8_t* x, const std::uint8_t* up, std::uint8_t* out, std::size_t n, int bpp) {
  const std::size_t b = static_cast<std::size_t>(bpp);
  for (std::size_t i = 0; i < n; ++i) {
    const int a = i >= b ? x[i - b] : 0, u = up[i], c = i >= b ? up[i - b] : 0;
    int pred = 0;
    if (filter == detail::kSub) pred = a;
    else if (filter == detail::kUp) pred = u;
    else if (filter == detail::kAverage) pred = (a + u) >> 1;
    else if (filter == detail::kPaeth) {
      const int pa = std::abs(u - c), pb = std::abs(a - c), pc = std::abs(a + u - 2 * c);
      pred = pa <= pb && pa <= pc ? a : pb <= pc ? u : c;
    }
    out[i] = static_cast<std::uint8_t>(x[i] - pred);
  }
}

/// The filtered rows, each a filter byte then the row (PNG spec §7.3), into out (every byte written).
void filtered_rows(const cv::Mat& m, int filter, int bpp, std::vector<std::uint8_t>& out) {
  const std::size_t n = static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(bpp);
  out.resize(static_cast<std::size_t>(m.rows) * (n + 1));
  std::vector<std::uint8_t> rows[2] = {std::vector<std::uint8_t>(n, 0), std::vector<std::uint8_t>(n, 0)};
  for (int y = 0; y < m.rows; ++y) {
    std::vector<std::uint8_t>& x = rows[y & 1];
    png_order(m.ptr<std::uint8_t>(y), x.data(), n, bpp);
    std::uint8_t* dst = &out[static_cast<std::size_t>(y) * (n + 1)];
    dst[0] = static_cast<std::uint8_t>(filter);
    if (filter == detail::kSub) {  // the simulator's filter: a loop the compiler vectorizes
      for (std::size_t i = 0; i < n; ++i) dst[1 + i] = static_cast<std::uint8_t>(x[i] - (i >= static_cast<std::size_t>(bpp) ? x[i - bpp] : 0));
    } else {
      filter_row(filter, x.data(), rows[(y + 1) & 1].data(), dst + 1, n, bpp);
    }
  }
}

/// The PNG file of image into out. The filtered rows and the deflate stream go through buffers
/// kept per thread: fresh ones for every image of a sequence cost more in page faults (first
/// touch of newly mapped memory) than filtering the image.
void encode_into(const cv::Mat& image, const EncodeOptions& opt, std::vector<std::uint8_t>& out) {
  PGDVIO_ASSERT(image.type() == CV_8UC1 || image.type() == CV_8UC3 || image.type() == CV_16UC1);
  PGDVIO_ASSERT(!image.empty() && opt.filter >= 0 && opt.filter <= 4 && opt.level >= 0 && opt.level <= 12);
  const int bpp = static_cast<int>(image.elemSize());
  thread_local std::vector<std::uint8_t> raw, z;
  filtered_rows(image, opt.filter, bpp, raw);
  libdeflate_compressor* c = compressor(opt.level);
  z.resize(libdeflate_zlib_compress_bound(c, raw.size()));
  const std::size_t zn = libdeflate_zlib_compress(c, raw.data(), raw.size(), z.data(), z.size());
  PGDVIO_ASSERT(zn > 0);  // the bound always suffices

  std::uint8_t ihdr[13];
  store_be32(ihdr, static_cast<std::uint32_t>(image.cols));
  store_be32(ihdr + 4, static_cast<std::uint32_t>(image.rows));
  ihdr[8] = image.depth() == CV_16U ? 16 : 8;
  ihdr[9] = image.channels() == 3 ? detail::kColorRgb : detail::kColorGray;
  ihdr[10] = ihdr[11] = ihdr[12] = 0;  // deflate, adaptive filtering method 0, not interlaced
  out.assign(detail::kSignature, detail::kSignature + 8);
  out.reserve(8 + 25 + 12 + zn + 12);
  put_chunk(out, "IHDR", ihdr, sizeof ihdr);
  put_chunk(out, "IDAT", z.data(), zn);
  put_chunk(out, "IEND", nullptr, 0);
}

}  // namespace

std::vector<std::uint8_t> encode(const cv::Mat& image, const EncodeOptions& opt) {
  std::vector<std::uint8_t> out;
  encode_into(image, opt, out);
  return out;
}

bool write_file(const std::string& path, const cv::Mat& image, const EncodeOptions& opt) {
  thread_local std::vector<std::uint8_t> bytes;
  encode_into(image, opt, bytes);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace pgdvio::png
