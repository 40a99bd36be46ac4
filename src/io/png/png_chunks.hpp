#pragma once
// What the PNG decoder and encoder share: the signature and big-endian fields (PNG spec §5).
#include <cstddef>
#include <cstdint>

namespace pgdvio::png::detail {

inline constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

inline std::uint32_t load_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

inline void store_be32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

/// PNG colour types (IHDR byte 9) this code reads and writes.
inline constexpr int kColorGray = 0;
inline constexpr int kColorRgb = 2;

/// Row filter types (PNG spec §9.2).
enum Filter : std::uint8_t { kNone = 0, kSub = 1, kUp = 2, kAverage = 3, kPaeth = 4 };

}  // namespace pgdvio::png::detail
