#include "pgdvio/png/png_decoder.hpp"

#include <libdeflate.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "png_chunks.hpp"

namespace pgdvio::png {
namespace {

using detail::load_be32;

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "16-bit samples are swapped to little-endian order");

/// IHDR fields (PNG spec §11.2.2) and what follows from them.
struct Header {
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  int channels = 0;        ///< samples per pixel
  int bpp = 0;             ///< bytes per pixel: the filters' left-neighbour distance
  std::size_t row_bytes = 0;
};

/// Where the compressed image data is: one IDAT in place, or several joined in a scratch buffer.
struct ImageData {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// Per-thread scratch: the inflater and buffers reused from frame to frame.
struct Scratch {
  std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> inflater{
      libdeflate_alloc_decompressor(), libdeflate_free_decompressor};
  std::vector<std::uint8_t> joined;    ///< IDAT chunks joined, when there are several
  std::vector<std::uint8_t> filtered;  ///< inflated rows, each a filter byte then row_bytes
  std::vector<std::uint8_t> zeros;     ///< the row "above" the first row
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

DecodeResult fail(DecodeStatus status, std::string reason) {
  DecodeResult r;
  r.status = status;
  r.reason = std::move(reason);
  return r;
}

bool is_letter(std::uint8_t c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

/// IHDR's 13 bytes: the formats decoded here, or why not. OpenCV's size limits (imgcodecs
/// CV_IO_MAX_IMAGE_*) are declined too, so OpenCV refuses such a file itself.
DecodeResult read_header(const std::uint8_t* p, Header& h) {
  h.width = load_be32(p);
  h.height = load_be32(p + 4);
  h.bit_depth = p[8];
  h.color_type = p[9];
  if (h.width == 0 || h.height == 0 || h.width > 0x7fffffffu || h.height > 0x7fffffffu)
    return fail(DecodeStatus::kCorrupt, "IHDR: bad image size");
  if (p[10] != 0 || p[11] != 0) return fail(DecodeStatus::kCorrupt, "IHDR: unknown compression or filter method");
  if (p[12] != 0) return fail(DecodeStatus::kUnsupported, "interlaced");
  const bool gray = h.color_type == detail::kColorGray && (h.bit_depth == 8 || h.bit_depth == 16);
  const bool rgb = h.color_type == detail::kColorRgb && h.bit_depth == 8;
  if (!gray && !rgb) return fail(DecodeStatus::kUnsupported, "colour type or bit depth");
  if (h.width > (1u << 20) || h.height > (1u << 20) || std::uint64_t{h.width} * h.height > (1u << 30))
    return fail(DecodeStatus::kUnsupported, "larger than OpenCV reads");
  h.channels = rgb ? 3 : 1;
  h.bpp = h.channels * h.bit_depth / 8;
  h.row_bytes = std::size_t{h.width} * static_cast<std::size_t>(h.bpp);
  return {DecodeStatus::kDecoded, {}, {}};
}

/// Walks the chunks: IHDR first, consecutive IDATs, IEND. Ancillary chunks are skipped; PLTE,
/// tRNS and unknown critical chunks are left to OpenCV.
DecodeResult read_chunks(const std::uint8_t* data, std::size_t size, Header& h, ImageData& image) {
  std::vector<std::pair<const std::uint8_t*, std::size_t>> idat;
  bool idat_ended = false;
  for (std::size_t pos = 8;;) {
    if (size - pos < 12) return fail(DecodeStatus::kCorrupt, "truncated (no IEND)");
    const std::uint32_t length = load_be32(data + pos);
    const std::uint8_t* type = data + pos + 4;
    if (length > 0x7fffffffu || size - pos - 12 < length) return fail(DecodeStatus::kCorrupt, "chunk runs past the end");
    for (int i = 0; i < 4; ++i)
      if (!is_letter(type[i])) return fail(DecodeStatus::kCorrupt, "bad chunk type");
    const std::uint8_t* body = type + 4;
    const bool critical = (type[0] & 0x20) == 0;
    if (critical && load_be32(body + length) != libdeflate_crc32(0, type, length + 4))
      return fail(DecodeStatus::kCorrupt, std::string(reinterpret_cast<const char*>(type), 4) + ": CRC mismatch");
    const bool first = pos == 8;
    pos += 12 + length;
    if (first != (std::memcmp(type, "IHDR", 4) == 0)) return fail(DecodeStatus::kCorrupt, "IHDR is not first");
    if (first) {
      if (length != 13) return fail(DecodeStatus::kCorrupt, "IHDR: bad length");
      const DecodeResult r = read_header(body, h);
      if (r.status != DecodeStatus::kDecoded) return r;
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      if (idat_ended) return fail(DecodeStatus::kCorrupt, "IDAT chunks not consecutive");
      idat.emplace_back(body, length);
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      break;
    } else {
      idat_ended = !idat.empty();
      if (critical) return fail(DecodeStatus::kUnsupported, "critical chunk " + std::string(reinterpret_cast<const char*>(type), 4));
      if (std::memcmp(type, "tRNS", 4) == 0) return fail(DecodeStatus::kUnsupported, "transparency");
    }
  }
  if (idat.empty()) return fail(DecodeStatus::kCorrupt, "no IDAT");
  if (idat.size() == 1) {
    image = {idat[0].first, idat[0].second};
  } else {
    std::vector<std::uint8_t>& joined = scratch().joined;
    joined.clear();
    for (const auto& [p, n] : idat) joined.insert(joined.end(), p, p + n);
    image = {joined.data(), joined.size()};
  }
  return {DecodeStatus::kDecoded, {}, {}};
}

/// Inflates the zlib stream into exactly height rows of 1 + row_bytes; a stream that ends early,
/// runs long, fails its Adler-32 or leaves IDAT bytes unread is damage.
DecodeResult inflate(const Header& h, const ImageData& image, std::vector<std::uint8_t>& out) {
  const std::size_t expected = std::size_t{h.height} * (h.row_bytes + 1);
  // DEFLATE expands at most about 1032:1; a header promising more than that is damaged, and
  // refusing it keeps a tiny file from allocating gigabytes.
  if (expected / 1032 > image.size + 64) return fail(DecodeStatus::kCorrupt, "IDAT: too short for the image size");
  out.resize(expected);
  std::size_t used = 0;
  const libdeflate_result res =
      libdeflate_zlib_decompress_ex(scratch().inflater.get(), image.data, image.size, out.data(), expected, &used, nullptr);
  if (res == LIBDEFLATE_SHORT_OUTPUT) return fail(DecodeStatus::kCorrupt, "IDAT: not enough image data");
  if (res == LIBDEFLATE_INSUFFICIENT_SPACE) return fail(DecodeStatus::kCorrupt, "IDAT: too much image data");
  if (res != LIBDEFLATE_SUCCESS) return fail(DecodeStatus::kCorrupt, "IDAT: bad compressed data");
  if (used != image.size) return fail(DecodeStatus::kCorrupt, "IDAT: extra data after the compressed stream");
  return {DecodeStatus::kDecoded, {}, {}};
}

// Unfiltering (PNG spec §9.2). Each filter works byte by byte against the byte Bpp to the left
// and the bytes above, so any reordering of the bytes within a pixel commutes with it: the
// filtered row is first copied into the output row in OpenCV's order (RGB -> BGR, big-endian
// 16-bit -> host order) and then unfiltered in place there, against the previous output row.

template <int Bpp, bool Reverse>
void reorder_row(const std::uint8_t* in, std::uint8_t* out, std::size_t n) {
  if constexpr (!Reverse) {
    std::memcpy(out, in, n);
  } else {
    for (std::size_t i = 0; i < n; i += Bpp)
      for (int k = 0; k < Bpp; ++k) out[i + k] = in[i + Bpp - 1 - k];
  }
}

inline std::uint8_t paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  return static_cast<std::uint8_t>(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

template <int Bpp>
bool unfilter_row(int filter, std::uint8_t* x, const std::uint8_t* up, std::size_t n) {
  switch (filter) {
    case detail::kNone: return true;
    case detail::kSub:
      for (std::size_t i = Bpp; i < n; ++i) x[i] = static_cast<std::uint8_t>(x[i] + x[i - Bpp]);
      return true;
    case detail::kUp:
      for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<std::uint8_t>(x[i] + up[i]);
      return true;
    case detail::kAverage:
      for (std::size_t i = 0; i < Bpp; ++i) x[i] = static_cast<std::uint8_t>(x[i] + (up[i] >> 1));
      for (std::size_t i = Bpp; i < n; ++i) x[i] = static_cast<std::uint8_t>(x[i] + ((x[i - Bpp] + up[i]) >> 1));
      return true;
    case detail::kPaeth:
      for (std::size_t i = 0; i < Bpp; ++i) x[i] = static_cast<std::uint8_t>(x[i] + up[i]);  // Paeth(0, b, 0) = b
      for (std::size_t i = Bpp; i < n; ++i) x[i] = static_cast<std::uint8_t>(x[i] + paeth(x[i - Bpp], up[i], up[i - Bpp]));
      return true;
    default: return false;
  }
}

/// Sub (the filter OpenCV's and pgdvio's writers use) fused with the reordering: the running
/// sums stay in registers, where the in-place loop above waits on a store and a load per byte.
template <int Bpp, bool Reverse>
void reorder_unsub_row(const std::uint8_t* in, std::uint8_t* out, std::size_t n) {
  std::uint8_t sum[Bpp] = {};
  for (std::size_t i = 0; i < n; i += Bpp)
    for (int k = 0; k < Bpp; ++k) {
      sum[k] = static_cast<std::uint8_t>(sum[k] + in[i + (Reverse ? Bpp - 1 - k : k)]);
      out[i + k] = sum[k];
    }
}

template <int Bpp, bool Reverse>
DecodeResult unfilter_image(const Header& h, const std::vector<std::uint8_t>& in, cv::Mat& m) {
  std::vector<std::uint8_t>& zeros = scratch().zeros;
  zeros.assign(h.row_bytes, 0);
  const std::uint8_t* src = in.data();
  for (int y = 0; y < m.rows; ++y, src += h.row_bytes + 1) {
    std::uint8_t* row = m.ptr<std::uint8_t>(y);
    if (src[0] == detail::kSub) {
      reorder_unsub_row<Bpp, Reverse>(src + 1, row, h.row_bytes);
      continue;
    }
    reorder_row<Bpp, Reverse>(src + 1, row, h.row_bytes);
    const std::uint8_t* up = y > 0 ? m.ptr<std::uint8_t>(y - 1) : zeros.data();
    if (!unfilter_row<Bpp>(src[0], row, up, h.row_bytes)) return fail(DecodeStatus::kCorrupt, "IDAT: bad filter type");
  }
  return {DecodeStatus::kDecoded, {}, {}};
}

}  // namespace

bool has_png_signature(const std::uint8_t* data, std::size_t size) {
  return size >= 8 && std::memcmp(data, detail::kSignature, 8) == 0;
}

DecodeResult decode(const std::uint8_t* data, std::size_t size) {
  if (!has_png_signature(data, size)) return fail(DecodeStatus::kUnsupported, "not a PNG");
  Header h;
  ImageData image;
  DecodeResult r = read_chunks(data, size, h, image);
  if (r.status != DecodeStatus::kDecoded) return r;
  std::vector<std::uint8_t>& filtered = scratch().filtered;
  r = inflate(h, image, filtered);
  if (r.status != DecodeStatus::kDecoded) return r;
  const int type = h.bit_depth == 16 ? CV_16UC1 : CV_MAKETYPE(CV_8U, h.channels);
  cv::Mat m(static_cast<int>(h.height), static_cast<int>(h.width), type);
  r = h.bpp == 1 ? unfilter_image<1, false>(h, filtered, m)
      : h.bpp == 2 ? unfilter_image<2, true>(h, filtered, m)
                   : unfilter_image<3, true>(h, filtered, m);
  if (r.status == DecodeStatus::kDecoded) r.image = m;
  return r;
}

}  // namespace pgdvio::png
