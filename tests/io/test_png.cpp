// pgdvio's PNG decoder and encoder (src/io/png) against OpenCV: the decoder gives
// cv::imdecode(IMREAD_UNCHANGED)'s pixels bit for bit on real and written files of every filter
// type, declines the formats it leaves to OpenCV, and reports damage without crashing; the
// encoder's files decode (by OpenCV) to the image encoded.
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <thread>
#include <string>
#include <vector>

#include "pgdvio/png/png_decoder.hpp"
#include "pgdvio/png/png_encoder.hpp"

namespace pgdvio::png {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

Bytes read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Same type, size and bytes.
::testing::AssertionResult same_image(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size())
    return ::testing::AssertionFailure() << "type " << a.type() << " vs " << b.type() << ", size " << a.size() << " vs " << b.size();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return ::testing::AssertionFailure() << "row " << y << " differs";
  return ::testing::AssertionSuccess();
}

/// Decodes `bytes` with both decoders: ours must decode it, to OpenCV's pixels.
::testing::AssertionResult decodes_as_opencv(const Bytes& bytes) {
  const DecodeResult r = decode(bytes.data(), bytes.size());
  if (r.status != DecodeStatus::kDecoded) return ::testing::AssertionFailure() << "not decoded: " << r.reason;
  return same_image(r.image, cv::imdecode(bytes, cv::IMREAD_UNCHANGED));
}

/// Every PNG in a folder of the real fixtures (skipped when ../shared/data is absent).
void expect_folder_matches_opencv(const fs::path& dir, std::size_t expected_at_least) {
  if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " not found";
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".png") continue;
    EXPECT_TRUE(decodes_as_opencv(read_file(e.path()))) << e.path();
    ++n;
  }
  EXPECT_GE(n, expected_at_least);
}

TEST(PngDecoder, RealTumFramesDecodeAsOpenCv) {
  const fs::path root = fs::path(PGDVIO_SHARED_DATA) / "tum_fr1_rpy_last150";
  expect_folder_matches_opencv(root / "rgb", 150);    // 8-bit RGB
  expect_folder_matches_opencv(root / "depth", 150);  // 16-bit grey
}

TEST(PngDecoder, RealCabinetFramesDecodeAsOpenCv) {
  const fs::path root = fs::path(PGDVIO_SHARED_DATA) / "tum_fr3_cabinet_keyframes";
  expect_folder_matches_opencv(root / "depth", 58);  // 16-bit grey; its colour images are JPEG
}

/// A test image: smooth gradients (which the filters predict) plus noise (which they do not).
cv::Mat test_image(int rows, int cols, int type, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat m(rows, cols, type);
  const int ch = m.channels();
  const int max = m.depth() == CV_16U ? 65535 : 255;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols * ch; ++x) {
      const int v = (37 * y + 11 * x + static_cast<int>(rng() % 9)) * (max / 255) + static_cast<int>(rng() % 3);
      const int clamped = std::clamp(v % (max + 1), 0, max);
      if (m.depth() == CV_16U) m.ptr<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(clamped);
      else m.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(clamped);
    }
  return m;
}

const std::vector<cv::Size> kOddSizes = {{1, 1}, {7, 1}, {1, 7}, {5, 3}, {13, 17}, {3, 640}, {480, 33}, {641, 2}};
const int kTypes[] = {CV_8UC1, CV_8UC3, CV_16UC1};

TEST(PngEncoder, EveryFilterAndLevelDecodesToTheImageInBothDecoders) {
  unsigned seed = 1;
  for (int type : kTypes)
    for (const cv::Size& s : kOddSizes)
      for (int filter = 0; filter <= 4; ++filter)
        for (int level : {0, 1, 6, 12}) {
          const cv::Mat image = test_image(s.height, s.width, type, seed++);
          const Bytes bytes = encode(image, {filter, level});
          const std::string tag = "type " + std::to_string(type) + " " + std::to_string(s.width) + "x" +
                                  std::to_string(s.height) + " filter " + std::to_string(filter) + " level " + std::to_string(level);
          EXPECT_TRUE(same_image(cv::imdecode(bytes, cv::IMREAD_UNCHANGED), image)) << tag;  // the encoder, by libpng
          const DecodeResult r = decode(bytes.data(), bytes.size());
          ASSERT_EQ(r.status, DecodeStatus::kDecoded) << tag << ": " << r.reason;
          EXPECT_TRUE(same_image(r.image, image)) << tag;  // the decoder, on each filter type
        }
}

TEST(PngEncoder, SameImageSameBytesOnAnyThread) {
  const cv::Mat image = test_image(48, 64, CV_8UC3, 7);
  const Bytes here = encode(image);
  Bytes there;
  std::thread([&] { there = encode(image); }).join();
  EXPECT_EQ(here, there);
}

TEST(PngDecoder, OpenCvWrittenFilesOfEveryLevelAndStrategyDecodeAsOpenCv) {
  // With an explicit level, libpng chooses each row's filter adaptively (all five types); without
  // one, OpenCV asks for Sub at level 1 (its default, what `simulate` wrote before).
  const int strategies[] = {cv::IMWRITE_PNG_STRATEGY_DEFAULT, cv::IMWRITE_PNG_STRATEGY_FILTERED,
                            cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY, cv::IMWRITE_PNG_STRATEGY_RLE,
                            cv::IMWRITE_PNG_STRATEGY_FIXED};
  unsigned seed = 100;
  for (int type : kTypes)
    for (const cv::Size& s : kOddSizes) {
      const cv::Mat image = test_image(s.height, s.width, type, seed++);
      Bytes bytes;
      ASSERT_TRUE(cv::imencode(".png", image, bytes));
      EXPECT_TRUE(decodes_as_opencv(bytes)) << "default, type " << type << " " << s;
      for (int level : {0, 1, 3, 6, 9})
        for (int strategy : strategies) {
          ASSERT_TRUE(cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, level, cv::IMWRITE_PNG_STRATEGY, strategy}));
          EXPECT_TRUE(decodes_as_opencv(bytes)) << "type " << type << " " << s << " level " << level << " strategy " << strategy;
          EXPECT_TRUE(same_image(decode(bytes.data(), bytes.size()).image, image));
        }
    }
}

/// A PNG written by libpng itself, for the formats OpenCV does not write (palette, interlace,
/// transparency, grey + alpha): one row of `width` samples per row of `rows`.
Bytes libpng_file(int width, int height, int bit_depth, int color_type, bool interlaced, bool palette, bool trns) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  Bytes out;
  png_set_write_fn(png, &out, [](png_structp p, png_bytep d, png_size_t n) {
    auto* o = static_cast<Bytes*>(png_get_io_ptr(p));
    o->insert(o->end(), d, d + n);
  }, nullptr);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color colours[4] = {{0, 0, 0}, {255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  if (palette) png_set_PLTE(png, info, colours, 4);
  png_color_16 key{};
  png_byte alpha[1] = {0};
  if (trns) png_set_tRNS(png, info, palette ? alpha : nullptr, palette ? 1 : 0, palette ? nullptr : &key);
  png_write_info(png, info);
  const int channels = color_type == PNG_COLOR_TYPE_RGB ? 3 : color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2 : 1;
  const std::size_t row_bytes = (static_cast<std::size_t>(width) * channels * bit_depth + 7) / 8;
  std::vector<std::vector<png_byte>> rows(height, std::vector<png_byte>(row_bytes));
  std::vector<png_bytep> ptrs;
  for (int y = 0; y < height; ++y) {
    for (std::size_t i = 0; i < row_bytes; ++i) rows[y][i] = static_cast<png_byte>(palette ? (y + i) % 4 : 3 * y + 5 * i);
    ptrs.push_back(rows[y].data());
  }
  png_write_image(png, ptrs.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

TEST(PngDecoder, DeclinesWhatItLeavesToOpenCv) {
  struct Case { const char* what; Bytes bytes; };
  Bytes rgba, rgb16, bilevel;
  cv::imencode(".png", cv::Mat(5, 7, CV_8UC4, cv::Scalar(1, 2, 3, 4)), rgba);
  cv::imencode(".png", cv::Mat(5, 7, CV_16UC3, cv::Scalar(1, 2, 3)), rgb16);
  cv::imencode(".png", cv::Mat(5, 7, CV_8UC1, cv::Scalar(255)), bilevel, {cv::IMWRITE_PNG_BILEVEL, 1});
  const Case cases[] = {
      {"RGBA", rgba}, {"16-bit RGB", rgb16}, {"1-bit grey", bilevel},
      {"palette", libpng_file(9, 5, 8, PNG_COLOR_TYPE_PALETTE, false, true, false)},
      {"interlaced RGB", libpng_file(9, 5, 8, PNG_COLOR_TYPE_RGB, true, false, false)},
      {"interlaced 16-bit grey", libpng_file(9, 5, 16, PNG_COLOR_TYPE_GRAY, true, false, false)},
      {"RGB with tRNS", libpng_file(9, 5, 8, PNG_COLOR_TYPE_RGB, false, false, true)},
      {"grey with tRNS", libpng_file(9, 5, 8, PNG_COLOR_TYPE_GRAY, false, false, true)},
      {"grey + alpha", libpng_file(9, 5, 8, PNG_COLOR_TYPE_GRAY_ALPHA, false, false, false)},
      {"4-bit grey", libpng_file(9, 5, 4, PNG_COLOR_TYPE_GRAY, false, false, false)},
      {"not a PNG", Bytes{'B', 'M', 0, 0}},
  };
  for (const Case& c : cases) {
    const DecodeResult r = decode(c.bytes.data(), c.bytes.size());
    EXPECT_EQ(r.status, DecodeStatus::kUnsupported) << c.what << ": " << r.reason;
    EXPECT_TRUE(r.image.empty()) << c.what;
    if (std::string(c.what) != "not a PNG") {
      EXPECT_FALSE(cv::imdecode(c.bytes, cv::IMREAD_UNCHANGED).empty()) << c.what;
    }
  }
  // The libpng writer above, on a format decoded here, gives OpenCV's pixels.
  EXPECT_TRUE(decodes_as_opencv(libpng_file(9, 5, 16, PNG_COLOR_TYPE_GRAY, false, false, false)));
}

/// Rewrites the CRC of the chunk whose data starts at `body` with `length` bytes.
void fix_crc(Bytes& b, std::size_t body, std::uint32_t length) {
  const std::uint32_t crc = static_cast<std::uint32_t>(::crc32(0, &b[body - 4], length + 4));
  for (int i = 0; i < 4; ++i) b[body + length + i] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
}

std::uint32_t be32(const Bytes& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}

TEST(PngDecoder, DamageIsReportedNeverDecodedWrongly) {
  const cv::Mat image = test_image(24, 32, CV_8UC3, 3);
  const Bytes good = encode(image, {4, 6});  // signature, IHDR at 8, IDAT at 33, IEND
  ASSERT_TRUE(decodes_as_opencv(good));
  for (std::size_t n = 0; n < good.size(); n += 3) {  // every cut: never decoded
    const Bytes cut(good.begin(), good.begin() + static_cast<long>(n));
    const DecodeResult r = decode(cut.data(), cut.size());
    EXPECT_NE(r.status, DecodeStatus::kDecoded) << "cut at " << n;
  }
  for (std::size_t i = 8; i < good.size(); ++i) {  // every byte flipped: decoded only as OpenCV decodes it
    Bytes bad = good;
    bad[i] ^= 0x5a;
    const DecodeResult r = decode(bad.data(), bad.size());
    if (r.status == DecodeStatus::kDecoded) {
      EXPECT_TRUE(same_image(r.image, cv::imdecode(bad, cv::IMREAD_UNCHANGED))) << "byte " << i;
    }
    if (i >= 41 && i < 41 + be32(good, 33)) {
      EXPECT_EQ(r.reason, "IDAT: CRC mismatch") << "byte " << i;
    }
  }
}

TEST(PngDecoder, DamagedImageDataWithValidCrcIsCorrupt) {
  const cv::Mat image = test_image(6, 8, CV_8UC1, 5);
  const Bytes stored = encode(image, {1, 0});  // level 0: the rows appear as stored bytes
  const std::uint32_t idat_len = be32(stored, 33);
  const std::size_t body = 41;
  // The zlib header (2 bytes) and a stored block's header (5 bytes) precede the first row.
  Bytes bad_filter = stored;
  bad_filter[body + 7] = 9;  // filter type 9 does not exist
  // The Adler-32 (last 4 bytes of the zlib stream) over the altered rows, then the chunk's CRC.
  std::vector<std::uint8_t> rows(bad_filter.begin() + body + 7, bad_filter.begin() + body + idat_len - 4);
  const std::uint32_t adler = static_cast<std::uint32_t>(::adler32(1, rows.data(), static_cast<unsigned>(rows.size())));
  for (int i = 0; i < 4; ++i) bad_filter[body + idat_len - 4 + i] = static_cast<std::uint8_t>(adler >> (24 - 8 * i));
  fix_crc(bad_filter, body, idat_len);
  DecodeResult r = decode(bad_filter.data(), bad_filter.size());
  EXPECT_EQ(r.status, DecodeStatus::kCorrupt);
  EXPECT_EQ(r.reason, "IDAT: bad filter type");
  EXPECT_TRUE(cv::imdecode(bad_filter, cv::IMREAD_UNCHANGED).empty());  // libpng refuses it too

  Bytes bad_adler = stored;
  bad_adler[body + idat_len - 1] ^= 1;
  fix_crc(bad_adler, body, idat_len);
  r = decode(bad_adler.data(), bad_adler.size());
  EXPECT_EQ(r.status, DecodeStatus::kCorrupt);
  EXPECT_EQ(r.reason, "IDAT: bad compressed data");

  Bytes huge = stored;  // IHDR promises 2^20 x 2^10 pixels: refused before any allocation
  huge[8 + 8 + 1] = 0x10, huge[8 + 8 + 2] = 0, huge[8 + 8 + 3] = 0;
  huge[8 + 12 + 2] = 0x04, huge[8 + 12 + 3] = 0;
  fix_crc(huge, 16, 13);
  r = decode(huge.data(), huge.size());
  EXPECT_EQ(r.status, DecodeStatus::kCorrupt);
  EXPECT_EQ(r.reason, "IDAT: too short for the image size");
}

}  // namespace
}  // namespace pgdvio::png
