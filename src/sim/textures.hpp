#pragma once
// Procedural surface textures, evaluated per pixel from surface coordinates (u, v) in metres.
// Cell patterns have sharp corners (FAST finds them) where a surface is textured; cells smaller
// than a pixel's footprint fade to their mean so distant surfaces do not shimmer.
//
// Written without branches (selects only) and with 32-bit integer/float arithmetic that SSE2
// has, so the renderer's per-run loops vectorize on baseline x86-64 (always inlined: a call
// in the loop would stop that).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "pgdvio/sim/scene.hpp"

namespace pgdvio::sim::detail {

[[gnu::always_inline]] inline std::uint32_t hash3(std::int32_t i, std::int32_t j, std::uint32_t seed) {
  std::uint32_t h = seed ^ (static_cast<std::uint32_t>(i) * 0x8DA6B343u) ^ (static_cast<std::uint32_t>(j) * 0xD8163841u);
  h ^= h >> 13;
  h *= 0x5BD1E995u;
  h ^= h >> 15;
  return h;
}

/// floor() for |x| < 2^24 without a library call (baseline x86-64 has no roundss): truncate,
/// then step down where truncation went up (negative non-integers).
[[gnu::always_inline]] inline std::int32_t ffloor(float x) {
  const std::int32_t i = static_cast<std::int32_t>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}

/// Top 24 bits of h as a float in [0, 1) (a signed conversion: SSE2 has no unsigned one).
[[gnu::always_inline]] inline float unit(std::uint32_t h) { return static_cast<float>(static_cast<std::int32_t>(h >> 8)) * (1.0f / 16777216.0f); }

/// Cell noise in [0, 1) at cell size `cell`, faded to 0.5 when a cell spans < 2 pixels.
[[gnu::always_inline]] inline float cells(float u, float v, float cell, float footprint, std::uint32_t seed) {
  const float inv = 1.0f / cell;
  const float value = unit(hash3(ffloor(u * inv), ffloor(v * inv), seed));
  const float t = cell / footprint - 1.0f;
  const float w = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
  return 0.5f + w * (value - 0.5f);
}

struct Rgb {
  float b, g, r;
};

[[gnu::always_inline]] inline Rgb tint(float a, float tb, float tg, float tr) { return {a * tb, a * tg, a * tr}; }
[[gnu::always_inline]] inline Rgb select(bool c, const Rgb& x, const Rgb& y) { return {c ? x.b : y.b, c ? x.g : y.g, c ? x.r : y.r}; }

struct Plain {
  float a;  // uniform albedo of the whole surface
  explicit Plain(std::uint32_t seed) : a(0.72f + 0.1f * unit(seed)) {}
  [[gnu::always_inline]] Rgb operator()(float, float, float) const { return tint(a, 0.93f, 0.95f, 0.97f); }
};

struct Brick {
  std::uint32_t seed;
  [[gnu::always_inline]] Rgb operator()(float u, float v, float fp) const {
    const float row_h = 0.075f, len = 0.22f, mortar = 0.012f;
    const std::int32_t row = ffloor(v * (1.0f / row_h));
    const float shifted = u + static_cast<float>(row & 1) * (0.5f * len);
    const std::int32_t col = ffloor(shifted * (1.0f / len));
    const float fu = shifted - static_cast<float>(col) * len, fv = v - static_cast<float>(row) * row_h;
    const bool is_mortar = ((fu < mortar) | (fv < mortar)) & (fp < 2.0f * mortar);
    const float a = 0.35f + 0.3f * unit(hash3(col, row, seed));
    return select(is_mortar, tint(0.82f, 0.9f, 0.95f, 1.0f), tint(a, 0.55f, 0.7f, 1.0f));
  }
};

struct Wood {
  std::uint32_t seed;
  [[gnu::always_inline]] Rgb operator()(float u, float v, float fp) const {
    const float width = 0.14f, length = 1.1f;
    const std::int32_t plank = ffloor(v * (1.0f / width));
    const float shifted = u + unit(hash3(0, plank, seed)) * length;
    const std::int32_t seg = ffloor(shifted * (1.0f / length));
    const std::uint32_t h = hash3(seg, plank, seed ^ 0xA5A5u);
    const float grain = cells(shifted, v, 0.05f, fp, h);
    const float a = 0.4f + 0.25f * unit(h) + 0.12f * (grain - 0.5f);
    return tint(a, 0.5f, 0.72f, 1.0f);
  }
};

struct Poster {
  std::uint32_t seed;
  [[gnu::always_inline]] Rgb operator()(float u, float v, float fp) const {
    // Posters on a 1.3 m grid over a light wall; each poster is a mosaic of 4 cm blocks.
    const float grid = 1.3f;
    const std::int32_t gi = ffloor(u * (1.0f / grid)), gj = ffloor(v * (1.0f / grid));
    const std::uint32_t h = hash3(gi, gj, seed);
    const float fu = u - static_cast<float>(gi) * grid, fv = v - static_cast<float>(gj) * grid;
    const float w = 0.5f + 0.4f * unit(h), hgt = 0.5f + 0.4f * unit(h * 747796405u);
    const float u0 = 0.2f * unit(h ^ 0x1234u), v0 = 0.15f + 0.2f * unit(h ^ 0x9876u);
    const bool wall = ((h & 7u) == 0u) | (fu < u0) | (fv < v0) | (fu > u0 + w) | (fv > v0 + hgt);
    const float a = 0.15f + 0.8f * cells(u, v, 0.04f, fp, h);
    const float c = cells(u, v, 0.12f, fp, h ^ 0x5555u);
    return select(wall, tint(0.8f, 0.92f, 0.96f, 1.0f), tint(a, 0.6f + 0.8f * (c - 0.5f), 0.8f, 0.6f - 0.8f * (c - 0.5f)));
  }
};

struct Noise {
  std::uint32_t seed;
  [[gnu::always_inline]] Rgb operator()(float u, float v, float fp) const {
    const float a = 0.2f + 0.45f * cells(u, v, 0.03f, fp, seed) + 0.35f * cells(u, v, 0.11f, fp, seed ^ 0x77u);
    return tint(a, 0.85f, 0.95f, 1.0f);
  }
};

/// Albedo (0..1 per channel) of a surface point; `footprint` is the pixel size on it, metres.
inline Rgb albedo(Texture t, float u, float v, std::uint32_t seed, float footprint) {
  switch (t) {
    case Texture::kPlain: return Plain(seed)(u, v, footprint);
    case Texture::kBrick: return Brick{seed}(u, v, footprint);
    case Texture::kWood: return Wood{seed}(u, v, footprint);
    case Texture::kPoster: return Poster{seed}(u, v, footprint);
    case Texture::kNoise: return Noise{seed}(u, v, footprint);
  }
  return {0.5f, 0.5f, 0.5f};
}

}  // namespace pgdvio::sim::detail
