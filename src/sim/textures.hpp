#pragma once
// Procedural surface textures, evaluated per pixel from surface coordinates (u, v) in metres.
// Cell patterns have sharp corners (FAST finds them) where a surface is textured; cells smaller
// than a pixel's footprint fade to their mean so distant surfaces do not shimmer.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "pgdvio/sim/scene.hpp"

namespace pgdvio::sim::detail {

inline std::uint32_t hash3(std::int32_t i, std::int32_t j, std::uint32_t seed) {
  std::uint32_t h = seed ^ (static_cast<std::uint32_t>(i) * 0x8DA6B343u) ^ (static_cast<std::uint32_t>(j) * 0xD8163841u);
  h ^= h >> 13;
  h *= 0x5BD1E995u;
  h ^= h >> 15;
  return h;
}
/// floor() for |x| < 2^30 without a library call (baseline x86-64 has no roundss).
inline std::int32_t ffloor(float x) {
  return static_cast<std::int32_t>(static_cast<double>(x) + 1073741824.0) - 1073741824;
}

inline float unit(std::uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }

/// Cell noise in [0, 1) at cell size `cell`, faded to 0.5 when a cell spans < 2 pixels.
inline float cells(float u, float v, float cell, float footprint, std::uint32_t seed) {
  const float inv = 1.0f / cell;
  const float value = unit(hash3(ffloor(u * inv), ffloor(v * inv), seed));
  const float w = std::min(1.0f, std::max(0.0f, cell / footprint - 1.0f));
  return 0.5f + w * (value - 0.5f);
}

struct Rgb {
  float b, g, r;
};

inline Rgb tint(float a, float tb, float tg, float tr) { return {a * tb, a * tg, a * tr}; }

inline Rgb brick(float u, float v, float fp, std::uint32_t seed) {
  const float row_h = 0.075f, len = 0.22f, mortar = 0.012f;
  const float row = static_cast<float>(ffloor(v * (1.0f / row_h)));
  const float shifted = u + (static_cast<std::int32_t>(row) & 1) * 0.5f * len;
  const float col = static_cast<float>(ffloor(shifted * (1.0f / len)));
  const float fu = shifted - col * len, fv = v - row * row_h;
  const bool is_mortar = (fu < mortar || fv < mortar) && fp < 2.0f * mortar;
  if (is_mortar) return tint(0.82f, 0.9f, 0.95f, 1.0f);
  const float a = 0.35f + 0.3f * unit(hash3(static_cast<std::int32_t>(col), static_cast<std::int32_t>(row), seed));
  return tint(a, 0.55f, 0.7f, 1.0f);
}

inline Rgb wood(float u, float v, float fp, std::uint32_t seed) {
  const float width = 0.14f, length = 1.1f;
  const float plank = static_cast<float>(ffloor(v * (1.0f / width)));
  const float shifted = u + unit(hash3(0, static_cast<std::int32_t>(plank), seed)) * length;
  const float seg = static_cast<float>(ffloor(shifted * (1.0f / length)));
  const std::uint32_t h = hash3(static_cast<std::int32_t>(seg), static_cast<std::int32_t>(plank), seed ^ 0xA5A5u);
  const float grain = cells(shifted, v, 0.05f, fp, h);
  const float a = 0.4f + 0.25f * unit(h) + 0.12f * (grain - 0.5f);
  return tint(a, 0.5f, 0.72f, 1.0f);
}

inline Rgb poster(float u, float v, float fp, std::uint32_t seed) {
  // Posters on a 1.3 m grid over a light wall; each poster is a mosaic of 4 cm blocks.
  const float grid = 1.3f;
  const std::int32_t gi = ffloor(u * (1.0f / grid)), gj = ffloor(v * (1.0f / grid));
  const std::uint32_t h = hash3(gi, gj, seed);
  const float fu = u - gi * grid, fv = v - gj * grid;
  const float w = 0.5f + 0.4f * unit(h), hgt = 0.5f + 0.4f * unit(h * 747796405u);
  const float u0 = 0.2f * unit(h ^ 0x1234u), v0 = 0.15f + 0.2f * unit(h ^ 0x9876u);
  if ((h & 7u) == 0u || fu < u0 || fv < v0 || fu > u0 + w || fv > v0 + hgt) return tint(0.8f, 0.92f, 0.96f, 1.0f);
  const float a = 0.15f + 0.8f * cells(u, v, 0.04f, fp, h);
  const float c = cells(u, v, 0.12f, fp, h ^ 0x5555u);
  return tint(a, 0.6f + 0.8f * (c - 0.5f), 0.8f, 0.6f - 0.8f * (c - 0.5f));
}

inline Rgb noise(float u, float v, float fp, std::uint32_t seed) {
  const float a = 0.2f + 0.45f * cells(u, v, 0.03f, fp, seed) + 0.35f * cells(u, v, 0.11f, fp, seed ^ 0x77u);
  return tint(a, 0.85f, 0.95f, 1.0f);
}

/// Albedo (0..1 per channel) of a surface point; `footprint` is the pixel size on it, metres.
inline Rgb albedo(Texture t, float u, float v, std::uint32_t seed, float footprint) {
  switch (t) {
    case Texture::kPlain: return tint(0.72f + 0.1f * unit(seed), 0.93f, 0.95f, 0.97f);
    case Texture::kBrick: return brick(u, v, footprint, seed);
    case Texture::kWood: return wood(u, v, footprint, seed);
    case Texture::kPoster: return poster(u, v, footprint, seed);
    case Texture::kNoise: return noise(u, v, footprint, seed);
  }
  return {0.5f, 0.5f, 0.5f};
}

}  // namespace pgdvio::sim::detail
