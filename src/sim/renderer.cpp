#include "pgdvio/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <opencv2/core.hpp>
#include <random>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/sim/depth_noise.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "textures.hpp"

// Speed: every per-pixel pass is a loop over structure-of-arrays buffers without branches or
// calls, in 32-bit float/integer arithmetic that baseline SSE2 has, so GCC vectorizes it (the
// file is compiled with -O3; table look-ups become emulated gathers). Shading walks each image
// row in runs of one primitive, so the texture is chosen once per run, not per pixel. Noise is
// counter-based (a hash of pixel index and frame), so no pixel waits for another's draw.
// The per-pixel loops are also compiled for AVX2 (8 lanes, hardware gathers) and chosen at load
// time by the CPU (GCC function multiversioning). The AVX2 clone does the same IEEE operations
// in the same order: the file is compiled with -ffp-contract=off and AVX2 alone has no FMA, so
// both clones write the same bytes.

namespace pgdvio::sim {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr float kNear = 0.05f;  // m: nothing nearer than this is rendered
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kBackground = 10.0f;  // grey level where nothing is in view (before the noise)
constexpr int kGaussTable = 1 << 12;  // 16 KB: stays in L1 under random access
constexpr std::uint32_t kGaussMask = kGaussTable - 1;
constexpr int kCosBins = 1024;  // incidence table resolution over cos θ ∈ [0, 1]
constexpr std::uint32_t kCosMask = 2 * kCosBins - 1;  // the table is padded to 2 kCosBins entries

/// A well-mixed 32-bit value of (pixel index, stream key): the murmur3 finaliser.
[[gnu::always_inline]] inline std::uint32_t pixel_hash(std::uint32_t i, std::uint32_t key) {
  std::uint32_t h = i * 0x9E3779B1u + key;
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return h;
}

/// 32-bit key of one noise stream of frame k (splitmix64 of the stream seed and k).
std::uint32_t frame_key(std::uint64_t stream, std::size_t k) {
  std::uint64_t z = stream + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(k) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint32_t>(z ^ (z >> 31));
}

/// acos with |error| < 1e-4 rad (Abramowitz & Stegun 4.4.45), for x in [0, 1].
inline float fast_acos(float x) {
  return std::sqrt(std::max(0.0f, 1.0f - x)) * (1.5707288f + x * (-0.2121144f + x * (0.0742610f - 0.0187293f * x)));
}

/// min/max/clamp by value (std:: versions return references, which can hide a load behind a select).
[[gnu::always_inline]] inline float vmin(float a, float b) { return b < a ? b : a; }
[[gnu::always_inline]] inline float vmax(float a, float b) { return a < b ? b : a; }
[[gnu::always_inline]] inline std::int32_t iclamp(std::int32_t x, std::int32_t lo, std::int32_t hi) { return x < lo ? lo : (x > hi ? hi : x); }

[[gnu::always_inline]] inline std::uint8_t to_u8(float v) {
  return static_cast<std::uint8_t>(static_cast<std::int32_t>(vmin(255.0f, vmax(0.0f, v)) + 0.5f));
}

/// Nearest integer without a library call (|x| < 2^23).
[[gnu::always_inline]] inline std::int32_t fround(float x) { return detail::ffloor(x + 0.5f); }

#define PGDVIO_PIXEL_LOOP gnu::noinline, gnu::target_clones("avx2", "default")

template <class T>
std::unique_ptr<T[]> uninitialized(int n) {
  return std::unique_ptr<T[]>(new T[static_cast<std::size_t>(n)]);
}

/// A rectangle in the camera frame {C} of one frame: plane n·X = d and the surface
/// coordinates u = eu·X − cu, v = ev·X − cv, both linear in the point X = z (x, y, 1).
struct RectView {
  float nx, ny, nz, d;
  float ux, uy, uz, cu;
  float vx, vy, vz, cv;
  float lu, lv;
};

/// The RectView of rectangle r for a camera at o (in {G}) turned by R_GtoC.
RectView rect_view(const Rect& r, const Mat3& R_GtoC, const Vec3& o) {
  const Vec3 oc = R_GtoC * (r.o - o), eu = R_GtoC * r.eu, ev = R_GtoC * r.ev, n = R_GtoC * r.n;
  // Plane n·X = d in {C}; a pixel's ray X = z (x, y, 1) meets it at z = d / (n·(x, y, 1)).
  auto f = [](double x) { return static_cast<float>(x); };
  return {f(n.x()), f(n.y()), f(n.z()), f(n.dot(oc)), f(eu.x()), f(eu.y()), f(eu.z()), f(eu.dot(oc)),
          f(ev.x()), f(ev.y()), f(ev.z()), f(ev.dot(oc)), f(r.lu), f(r.lv)};
}

/// Per-pixel buffers of one frame.
struct FrameBuffers {
  int n = 0;
  std::vector<float> z;                       // z of the first surface along the optical axis, kInf = none
  std::vector<std::int32_t> id;               // primitive index, −1 = nothing
  std::unique_ptr<float[]> zd;                // z the depth camera would measure (differs on mirrors), 0 = none
  std::unique_ptr<float[]> ze;                // zd, negated where it lies on a depth edge
  std::unique_ptr<float[]> u, v;              // surface coordinates (written for cylinder pixels only)
  std::unique_ptr<float[]> cosi;              // |cos| of the incidence angle (every pixel, by shading)
  std::unique_ptr<float[]> ju_x, ju_y, jv_x, jv_y;  // area sampling: d(u, v)/d(pixel x, y) (cylinder pixels only)
  std::unique_ptr<float[]> acc_b, acc_g, acc_r;     // area sampling: albedo sums of one run
  std::unique_ptr<std::uint8_t[]> cb, cg, cr; // colour planes
  std::vector<RectView> views;                // per rectangle
  std::vector<std::uint8_t> edge_flag;        // area sampling over edges: one row's flags (kept per thread)
  std::vector<std::pair<int, Hit>> mirrored;  // pixels that show a reflection, in pixel order
  std::size_t next_mirror = 0;                // the first of `mirrored` not yet shaded
  explicit FrameBuffers(int count)
      : n(count), z(count, kInf), id(count, -1), zd(uninitialized<float>(count)), ze(uninitialized<float>(count)),
        u(uninitialized<float>(count)), v(uninitialized<float>(count)), cosi(uninitialized<float>(count)),
        ju_x(uninitialized<float>(count)), ju_y(uninitialized<float>(count)), jv_x(uninitialized<float>(count)),
        jv_y(uninitialized<float>(count)), acc_b(uninitialized<float>(count)), acc_g(uninitialized<float>(count)),
        acc_r(uninitialized<float>(count)),
        cb(uninitialized<std::uint8_t>(count)), cg(uninitialized<std::uint8_t>(count)),
        cr(uninitialized<std::uint8_t>(count)) {}
  /// The state of a new frame: nothing in view. The other buffers are written before they are read.
  void clear() {
    std::fill(z.begin(), z.end(), kInf);
    std::fill(id.begin(), id.end(), -1);
    mirrored.clear();
    next_mirror = 0;
  }
};

/// Z-buffers one rectangle into a run of n pixels of a row (z and primitive id only).
[[PGDVIO_PIXEL_LOOP]] void raster_row(const RectView& r, const float* __restrict rx, const float* __restrict ry, float* __restrict zb,
                std::int32_t* __restrict idb, int n, std::int32_t id) {
  const float nx = r.nx, ny = r.ny, nz = r.nz, d = r.d, ux = r.ux, uy = r.uy, uz = r.uz, cu = r.cu;
  const float vx = r.vx, vy = r.vy, vz = r.vz, cv = r.cv, lu = r.lu, lv = r.lv;
  for (int x = 0; x < n; ++x) {
    const float den = nx * rx[x] + ny * ry[x] + nz;
    const float z = d / den;
    const float u = z * (ux * rx[x] + uy * ry[x] + uz) - cu;
    const float v = z * (vx * rx[x] + vy * ry[x] + vz) - cv;
    const bool hit = (z > kNear) & (z < zb[x]) & (u >= 0.0f) & (v >= 0.0f) & (u <= lu) & (v <= lv);
    zb[x] = hit ? z : zb[x];
    idb[x] = hit ? id : idb[x];
  }
}

/// Calls f with the albedo functor of texture t.
template <class F>
void with_albedo(Texture t, std::uint32_t seed, F&& f) {
  switch (t) {
    case Texture::kPlain: f(detail::Plain(seed)); return;
    case Texture::kBrick: f(detail::Brick{seed}); return;
    case Texture::kWood: f(detail::Wood{seed}); return;
    case Texture::kPoster: f(detail::Poster{seed}); return;
    case Texture::kNoise: f(detail::Noise{seed}); return;
  }
  f(detail::Plain(seed));
}

/// Exposure gain of frame k: a smooth, seeded variation around 1 (auto-exposure drifting).
double exposure_gain(std::uint64_t seed, std::size_t k, double amplitude) {
  const double p1 = (seed % 1000) * 0.00628, p2 = ((seed / 1000) % 1000) * 0.00628;
  const double t = static_cast<double>(k);
  return 1.0 + amplitude * (0.7 * std::sin(2.0 * std::numbers::pi * t / 150.0 + p1) +
                            0.5 * std::sin(2.0 * std::numbers::pi * t / 47.0 + p2));
}

/// A slow seeded variation in [−1, 1] over time t (s): two incommensurate periods.
double slow_wave(std::uint64_t seed, const char* stream, double t, double period1, double period2) {
  const std::uint64_t h = stream_seed(seed, stream);
  const double p1 = (h % 1000) * 0.00628, p2 = ((h / 1000) % 1000) * 0.00628;
  return 0.6 * std::sin(2.0 * std::numbers::pi * t / period1 + p1) + 0.4 * std::sin(2.0 * std::numbers::pi * t / period2 + p2);
}

struct Shading;
void background_run(Shading s, int n, int i0, float* __restrict cosi, std::uint8_t* __restrict cb,
                    std::uint8_t* __restrict cg, std::uint8_t* __restrict cr, const float* __restrict gauss);
template <bool kRect, class Albedo>
void surface_run(Shading s, RectView r, Albedo albedo, int n, int i0, const float* __restrict rx,
                 const float* __restrict ry, const float* __restrict rn, const float* __restrict z,
                 const float* __restrict bu, const float* __restrict bv, float* __restrict cosi,
                 std::uint8_t* __restrict cb, std::uint8_t* __restrict cg, std::uint8_t* __restrict cr,
                 const float* __restrict gauss);

/// Area sampling (CameraOptions::area_samples): the sub-pixel offsets of the samples and the
/// per-pixel derivatives of the ray (normalized coordinates) along the image's x and y.
struct AreaSampling {
  const float *a, *b;  // offsets from the pixel centre, pixels, in [−0.5, 0.5)
  int n;               // samples per pixel
  float inv_k;         // 1 / √n: a sample's share of the pixel's side
  const float *rxx, *rxy, *ryx, *ryy;  // d ray_x / d x, d ray_x / d y, d ray_y / d x, d ray_y / d y
};
template <bool kRect, class Albedo>
void area_run(Shading s, AreaSampling m, RectView r, Albedo albedo, int n, int i0, const float* __restrict rx,
              const float* __restrict ry, const float* __restrict rn, const float* __restrict z,
              const float* __restrict bu, const float* __restrict bv, const float* __restrict jux,
              const float* __restrict juy, const float* __restrict jvx, const float* __restrict jvy,
              float* __restrict cosi, float* __restrict ab, float* __restrict ag, float* __restrict ar,
              std::uint8_t* __restrict cb, std::uint8_t* __restrict cg, std::uint8_t* __restrict cr,
              const float* __restrict gauss);

/// The constants of shading one frame and the loops over runs of pixels.
struct Shading {
  float gain_b, gain_g, gain_r, ambient, spacing, inv_spacing, ceiling, inv_f, sigma;
  float r00, r01, r02, r10, r11, r12, r20, r21, r22, ox, oy, oz;  // R_CtoG and the camera position
  std::uint32_t key;
  const float *rx, *ry, *rn, *gauss;

  [[gnu::always_inline]] float noise(int i, const float* __restrict table) const {
    return sigma * table[pixel_hash(static_cast<std::uint32_t>(i), key) & kGaussMask];
  }

  /// The lit colour of pixel i: ceiling lights on a grid, inverse-square-like falloff from the
  /// nearest one, the frame's exposure and white-balance gains, additive noise.
  struct Bgr {
    std::uint8_t b, g, r;
  };
  [[gnu::always_inline]] float light_at(float px, float py, float pz) const {
    const float lx = px - (static_cast<float>(detail::ffloor(px * inv_spacing)) + 0.5f) * spacing;
    const float ly = py - (static_cast<float>(detail::ffloor(py * inv_spacing)) + 0.5f) * spacing;
    const float lz = ceiling - pz;
    return ambient + (1.0f - ambient) / (1.0f + (lx * lx + ly * ly + lz * lz) * 0.16f);
  }
  [[gnu::always_inline]] Bgr lit(int i, const detail::Rgb& a, float px, float py, float pz,
                                 const float* __restrict table) const {
    const float light = light_at(px, py, pz);
    const float e = noise(i, table);
    return {to_u8(a.b * (gain_b * light) + e), to_u8(a.g * (gain_g * light) + e), to_u8(a.r * (gain_r * light) + e)};
  }

  /// Pixels with nothing in view: dark grey with noise.
  void background(FrameBuffers& b, int i0, int i1) const {
    background_run(*this, i1 - i0, i0, b.cosi.get() + i0, b.cb.get() + i0, b.cg.get() + i0, b.cr.get() + i0, gauss);
  }

  /// Pixels [i0, i1) of one row showing one primitive. Rectangles get their surface
  /// coordinates and incidence from the RectView; cylinders wrote theirs when rasterized.
  template <bool kRect, class Albedo>
  void surface(FrameBuffers& b, int i0, int i1, const RectView& r, Albedo albedo) const {
    surface_run<kRect>(*this, r, albedo, i1 - i0, i0, rx + i0, ry + i0, rn + i0, b.z.data() + i0, b.u.get() + i0,
                       b.v.get() + i0, b.cosi.get() + i0, b.cb.get() + i0, b.cg.get() + i0, b.cr.get() + i0, gauss);
  }

  /// The same run with each pixel's albedo the mean of m.n samples spread over the pixel's area.
  template <bool kRect, class Albedo>
  void surface_area(FrameBuffers& b, const AreaSampling& m, int i0, int i1, const RectView& r, Albedo albedo) const {
    AreaSampling at = m;
    at.rxx += i0;
    at.rxy += i0;
    at.ryx += i0;
    at.ryy += i0;
    area_run<kRect>(*this, at, r, albedo, i1 - i0, i0, rx + i0, ry + i0, rn + i0, b.z.data() + i0, b.u.get() + i0,
                    b.v.get() + i0, b.ju_x.get() + i0, b.ju_y.get() + i0, b.jv_x.get() + i0, b.jv_y.get() + i0,
                    b.cosi.get() + i0, b.acc_b.get(), b.acc_g.get(), b.acc_r.get(), b.cb.get() + i0, b.cg.get() + i0,
                    b.cr.get() + i0, gauss);
  }

  /// A mirror rectangle's pixels, one by one: those with a reflection show the reflected surface.
  void mirror(FrameBuffers& b, int i0, int i1, const Rect& rect, const RectView& r, std::size_t& next) const {
    for (int i = i0; i < i1; ++i) {
      const float x = rx[i], y = ry[i];
      float z = b.z[i];
      float u = z * (r.ux * x + r.uy * y + r.uz) - r.cu, v = z * (r.vx * x + r.vy * y + r.vz) - r.cv;
      const float c = std::abs(r.nx * x + r.ny * y + r.nz) / rn[i];
      b.cosi[i] = c;
      Texture tex = rect.texture;
      std::uint32_t seed = rect.seed;
      Eigen::Vector3f p(ox + z * (r00 * x + r01 * y + r02), oy + z * (r10 * x + r11 * y + r12),
                        oz + z * (r20 * x + r21 * y + r22));
      if (next < b.mirrored.size() && b.mirrored[next].first == i) {
        const Hit& h = b.mirrored[next++].second;
        tex = h.texture;
        seed = h.seed;
        u = static_cast<float>(h.u);
        v = static_cast<float>(h.v);
        p = h.p.cast<float>();
        z = b.zd[i];
      }
      const float footprint = z * rn[i] * inv_f / vmax(c, 0.25f);
      const Bgr o = lit(i, detail::albedo(tex, u, v, seed, footprint), p.x(), p.y(), p.z(), gauss);
      b.cb[i] = o.b;
      b.cg[i] = o.g;
      b.cr[i] = o.r;
    }
  }
};

// The run loops take every buffer as a __restrict parameter (GCC trusts restrict on parameters,
// not on locals) and the frame constants by value, so they vectorize.
[[PGDVIO_PIXEL_LOOP]] void background_run(Shading s, int n, int i0, float* __restrict cosi, std::uint8_t* __restrict cb,
                                      std::uint8_t* __restrict cg, std::uint8_t* __restrict cr,
                                      const float* __restrict gauss) {
  for (int x = 0; x < n; ++x) {
    const std::uint8_t c = to_u8(s.noise(i0 + x, gauss) + kBackground);
    cb[x] = c;
    cg[x] = c;
    cr[x] = c;
    cosi[x] = 0.0f;
  }
}

template <bool kRect, class Albedo>
[[PGDVIO_PIXEL_LOOP]] void surface_run(Shading s, RectView r, Albedo albedo, int n, int i0, const float* __restrict rx,
                                   const float* __restrict ry, const float* __restrict rn, const float* __restrict z,
                                   const float* __restrict bu, const float* __restrict bv, float* __restrict cosi,
                                   std::uint8_t* __restrict cb, std::uint8_t* __restrict cg,
                                   std::uint8_t* __restrict cr, const float* __restrict gauss) {
  for (int x = 0; x < n; ++x) {
    const float px = rx[x], py = ry[x], pz = z[x];
    float u, v, c;
    if constexpr (kRect) {
      u = pz * (r.ux * px + r.uy * py + r.uz) - r.cu;
      v = pz * (r.vx * px + r.vy * py + r.vz) - r.cv;
      c = std::abs(r.nx * px + r.ny * py + r.nz) / rn[x];
      cosi[x] = c;
    } else {
      u = bu[x];
      v = bv[x];
      c = cosi[x];
    }
    const float footprint = pz * rn[x] * s.inv_f / vmax(c, 0.25f);
    const Shading::Bgr o = s.lit(i0 + x, albedo(u, v, footprint), s.ox + pz * (s.r00 * px + s.r01 * py + s.r02),
                                 s.oy + pz * (s.r10 * px + s.r11 * py + s.r12),
                                 s.oz + pz * (s.r20 * px + s.r21 * py + s.r22), gauss);
    cb[x] = o.b;
    cg[x] = o.g;
    cr[x] = o.r;
  }
}

// Area sampling: a pixel's colour is the mean albedo over its footprint on the surface, lit
// once at its centre (the light varies over metres, the texture over millimetres). Rectangles
// cast each sample's ray (the centre's ray moved by the sample's offset along the ray's
// derivatives) onto their plane, which is exact for any pose and lens; cylinders move (u, v)
// along their tangent plane by the Jacobian that rasterization wrote. The samples loop outside
// the pixels, so the pixel loop vectorizes as the point-sampled one does.
template <bool kRect, class Albedo>
[[PGDVIO_PIXEL_LOOP]] void area_run(Shading s, AreaSampling m, RectView r, Albedo albedo, int n, int i0,
                                const float* __restrict rx, const float* __restrict ry, const float* __restrict rn,
                                const float* __restrict z, const float* __restrict bu, const float* __restrict bv,
                                const float* __restrict jux, const float* __restrict juy,
                                const float* __restrict jvx, const float* __restrict jvy, float* __restrict cosi,
                                float* __restrict ab, float* __restrict ag, float* __restrict ar,
                                std::uint8_t* __restrict cb, std::uint8_t* __restrict cg,
                                std::uint8_t* __restrict cr, const float* __restrict gauss) {
  const float* __restrict rxx = m.rxx;
  const float* __restrict rxy = m.rxy;
  const float* __restrict ryx = m.ryx;
  const float* __restrict ryy = m.ryy;
  for (int x = 0; x < n; ++x) {
    if constexpr (kRect) cosi[x] = std::abs(r.nx * rx[x] + r.ny * ry[x] + r.nz) / rn[x];
    ab[x] = 0.0f;
    ag[x] = 0.0f;
    ar[x] = 0.0f;
  }
  for (int k = 0; k < m.n; ++k) {
    const float a = m.a[k], b = m.b[k];
    for (int x = 0; x < n; ++x) {
      const float pz = z[x];
      float u, v;
      if constexpr (kRect) {
        const float qx0 = rx[x] + a * rxx[x] + b * rxy[x], qy0 = ry[x] + a * ryx[x] + b * ryy[x];
        const float zq0 = r.d / (r.nx * qx0 + r.ny * qy0 + r.nz);
        // A sample ray that misses the plane (beyond its horizon) takes the centre's.
        const bool ok = (zq0 > kNear) & (zq0 < 1e6f);
        const float qx = ok ? qx0 : rx[x], qy = ok ? qy0 : ry[x], zq = ok ? zq0 : pz;
        u = zq * (r.ux * qx + r.uy * qy + r.uz) - r.cu;
        v = zq * (r.vx * qx + r.vy * qy + r.vz) - r.cv;
      } else {
        u = bu[x] + a * jux[x] + b * juy[x];
        v = bv[x] + a * jvx[x] + b * jvy[x];
      }
      const float footprint = pz * rn[x] * s.inv_f / vmax(cosi[x], 0.25f) * m.inv_k;
      const detail::Rgb c = albedo(u, v, footprint);
      ab[x] += c.b;
      ag[x] += c.g;
      ar[x] += c.r;
    }
  }
  const float inv_n = 1.0f / static_cast<float>(m.n);
  for (int x = 0; x < n; ++x) {
    const float px = rx[x], py = ry[x], pz = z[x];
    const detail::Rgb mean{ab[x] * inv_n, ag[x] * inv_n, ar[x] * inv_n};
    const Shading::Bgr o = s.lit(i0 + x, mean, s.ox + pz * (s.r00 * px + s.r01 * py + s.r02),
                                 s.oy + pz * (s.r10 * px + s.r11 * py + s.r12),
                                 s.oz + pz * (s.r20 * px + s.r21 * py + s.r22), gauss);
    cb[x] = o.b;
    cg[x] = o.g;
    cr[x] = o.r;
  }
}

/// flag[x] = whether pixel x of a row (ids mid, the rows above and below up and dn) has a
/// neighbour of another primitive, for 0 < x < w − 1; the first and last pixels are flagged
/// (the caller checks their neighbours one by one).
[[PGDVIO_PIXEL_LOOP]] void edge_flags(const std::int32_t* __restrict up, const std::int32_t* __restrict mid,
                                  const std::int32_t* __restrict dn, std::uint8_t* __restrict flag, int w) {
  flag[0] = 1;
  for (int x = 1; x < w - 1; ++x) {
    const std::int32_t c = mid[x];
    const bool same = (up[x - 1] == c) & (up[x] == c) & (up[x + 1] == c) & (mid[x - 1] == c) & (mid[x + 1] == c) &
                      (dn[x - 1] == c) & (dn[x] == c) & (dn[x + 1] == c);
    flag[x] = same ? 0 : 1;
  }
  flag[w - 1] = 1;
}

/// The shading constants of frame k seen from a camera at o turned by R_CtoG.
Shading frame_shading(const ColorOptions& c, const Eigen::Vector3d& gains, double ceiling_z, double fx,
                      const Mat3& R_CtoG, const Vec3& o, std::uint32_t key, const float* rx, const float* ry,
                      const float* rn, const float* gauss) {
  const Eigen::Matrix3f R = R_CtoG.cast<float>();
  return Shading{static_cast<float>(gains(0)), static_cast<float>(gains(1)), static_cast<float>(gains(2)),
                 static_cast<float>(c.ambient),
                 static_cast<float>(c.light_spacing), static_cast<float>(1.0 / c.light_spacing),
                 static_cast<float>(ceiling_z) - 0.05f, static_cast<float>(1.0 / fx),
                 static_cast<float>(c.pixel_noise), R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                 R(2, 1), R(2, 2), static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()),
                 key, rx, ry, rn, gauss};
}

/// Marks depth edges: ze = −zd where a 4-neighbour's depth differs by more than edge·zd.
[[gnu::always_inline]] inline float signed_edge(float z, float l, float r, float up, float dn, float edge) {
  const float lim = edge * z;
  const bool at = (std::abs(l - z) > lim) | (std::abs(r - z) > lim) | (std::abs(up - z) > lim) | (std::abs(dn - z) > lim);
  return at ? -z : z;
}

[[PGDVIO_PIXEL_LOOP]] void depth_edges(FrameBuffers& b, int w, int h, float edge) {
  for (int y = 0; y < h; ++y) {
    const float* __restrict c = b.zd.get() + y * w;
    const float* __restrict up = y > 0 ? c - w : c;  // outside the image: compare with itself
    const float* __restrict dn = y < h - 1 ? c + w : c;
    float* __restrict out = b.ze.get() + y * w;
    if (w == 1) {
      out[0] = signed_edge(c[0], c[0], c[0], up[0], dn[0], edge);
      continue;
    }
    out[0] = signed_edge(c[0], c[0], c[1], up[0], dn[0], edge);
    for (int x = 1; x < w - 1; ++x) out[x] = signed_edge(c[x], c[x - 1], c[x + 1], up[x], dn[x], edge);
    out[w - 1] = signed_edge(c[w - 1], c[w - 2], c[w - 1], up[w - 1], dn[w - 1], edge);
  }
}

/// The depth camera model of one frame (depth_noise.hpp; Nguyen et al. 2012).
struct DepthModel {
  int w, h;
  float zmin, zmax, cos_graze, base;
  std::int32_t drop, hole;   // probabilities in 1/65536
  std::uint32_t k1, k2, k3;  // noise streams: lateral jitter, dropout and holes, axial noise
};

/// One row y of measured depth from zd (validity), ze (signed by depth edges) and cosi.
[[PGDVIO_PIXEL_LOOP]] void depth_row(const DepthModel m, int y, const float* __restrict zd, const float* __restrict ze,
               const float* __restrict cosi, const float* __restrict gauss, const float* __restrict ratio,
               float* __restrict out) {
  const int w = m.w;
  for (int x = 0; x < w; ++x) {
    const int i = y * w + x;
    const std::uint32_t h1 = pixel_hash(static_cast<std::uint32_t>(i), m.k1);
    const std::uint32_t h2 = pixel_hash(static_cast<std::uint32_t>(i), m.k2);
    const std::uint32_t h3 = pixel_hash(static_cast<std::uint32_t>(i), m.k3);
    // cos θ ∈ [0, 1] up to rounding; the mask keeps any value inside the padded table.
    const float c = cosi[i];
    const float rt = ratio[static_cast<std::uint32_t>(static_cast<std::int32_t>(c * kCosBins)) & kCosMask];
    // Lateral noise: the value comes from a jittered neighbouring pixel, σ_L = base + 0.035 θ/(π/2 − θ).
    const float sl = m.base + 0.035f * rt;
    const std::int32_t sx = iclamp(x + fround(sl * gauss[h1 & kGaussMask]), 0, w - 1);
    const std::int32_t sy = iclamp(y + fround(sl * gauss[(h1 >> 12) & kGaussMask]), 0, m.h - 1);
    const float zs = ze[sy * w + sx], z = std::abs(zs);
    // Holes along depth discontinuities, beyond the grazing angle, and at random.
    const bool edge_hole = (zs < 0.0f) & (static_cast<std::int32_t>(h2 >> 16) < m.hole);
    const bool keep = (zd[i] > 0.0f) & (c >= m.cos_graze) & (static_cast<std::int32_t>(h2 & 0xFFFFu) >= m.drop) &
                      (z > 0.0f) & !edge_hole;
    // Axial noise σ_z(z, θ), then 1 mm quantization and the valid range.
    const float zc = vmax(z, 1e-3f);
    const float sz = 0.0012f + 0.0019f * (zc - 0.4f) * (zc - 0.4f) + 0.0001f / std::sqrt(zc) * rt * rt;
    const float zn = static_cast<float>(fround((z + sz * gauss[h3 & kGaussMask]) * 1000.0f)) * 0.001f;
    out[i] = keep & (zn >= m.zmin) & (zn <= m.zmax) ? zn : 0.0f;
  }
}

/// Edge fattening of structured light and stereo matching: the correlation window straddling a
/// depth jump locks onto the nearer surface, so the foreground grows by r pixels along the rows
/// (the baseline direction). zd is replaced by the nearest valid depth within ±r on its row
/// where that is nearer by more than the edge threshold.
void fatten_edges(float* __restrict zd, int w, int h, int r, float edge) {
  std::vector<float> row(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    float* z = zd + static_cast<std::ptrdiff_t>(y) * w;
    std::copy(z, z + w, row.begin());
    for (int x = 0; x < w; ++x) {
      float near = row[x] > 0.0f ? row[x] : kInf;
      for (int j = std::max(0, x - r); j <= std::min(w - 1, x + r); ++j)
        if (row[j] > 0.0f) near = vmin(near, row[j]);
      if (row[x] > 0.0f && near < row[x] * (1.0f - edge)) z[x] = near;
    }
  }
}

/// Disparity quantization: the sensor measures disparity d = f B / z in steps Δd, so depth
/// takes the values 1 / (c n), n integer, c = Δd / (f B), and its step grows as Δz ≈ c z².
void quantize_disparity(float* __restrict depth, int n, double c) {
  for (int i = 0; i < n; ++i) {
    if (depth[i] <= 0.0f) continue;
    const double steps = std::round(1.0 / (c * depth[i]));
    depth[i] = steps > 0.0 ? static_cast<float>(std::round(1000.0 / (c * steps)) * 0.001) : 0.0f;
  }
}

}  // namespace

struct Renderer::Buffers : FrameBuffers {
  using FrameBuffers::FrameBuffers;
};

Renderer::Renderer(const SceneGeometry& geometry, const CameraModel& camera, const SensorOptions& sensors,
                   std::uint64_t seed)
    : geo_(geometry), cam_(camera), opt_(sensors), seed_(seed) {
  const int n = cam_.width * cam_.height;
  ray_x_.resize(n);
  ray_y_.resize(n);
  ray_norm_.resize(n);
  for (int y = 0; y < cam_.height; ++y)
    for (int x = 0; x < cam_.width; ++x) {
      const Eigen::Vector2d m = cam_.undistort(Eigen::Vector2d(x, y));
      const int i = y * cam_.width + x;
      ray_x_[i] = static_cast<float>(m.x());
      ray_y_[i] = static_cast<float>(m.y());
      ray_norm_[i] = static_cast<float>(std::sqrt(m.squaredNorm() + 1.0));
    }
  if (cam_.has_distortion()) {
    row_lo_.assign(cam_.height, kInf);
    row_hi_.assign(cam_.height, -kInf);
    col_lo_.assign(cam_.width, kInf);
    col_hi_.assign(cam_.width, -kInf);
    for (int y = 0; y < cam_.height; ++y)
      for (int x = 0; x < cam_.width; ++x) {
        const int i = y * cam_.width + x;
        row_lo_[y] = vmin(row_lo_[y], ray_y_[i]);
        row_hi_[y] = vmax(row_hi_[y], ray_y_[i]);
        col_lo_[x] = vmin(col_lo_[x], ray_x_[i]);
        col_hi_[x] = vmax(col_hi_[x], ray_x_[i]);
      }
    ranges_monotone_ = std::is_sorted(row_lo_.begin(), row_lo_.end()) && std::is_sorted(row_hi_.begin(), row_hi_.end()) &&
                       std::is_sorted(col_lo_.begin(), col_lo_.end()) && std::is_sorted(col_hi_.begin(), col_hi_.end());
  }
  for (const Rect& r : geo_.rects()) has_mirror_ = has_mirror_ || r.mirror;
  if (opt_.camera.area_samples > 1) {
    // k x k strata, one sample in each, placed so that the n samples also have n distinct
    // columns and n distinct rows (an n-rooks pattern): an edge along x or y is resolved in
    // steps of 1/n of a pixel, not 1/k.
    const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(opt_.camera.area_samples))));
    PGDVIO_ASSERT(k * k == opt_.camera.area_samples);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        area_a_.push_back(static_cast<float>((i * k + j + 0.5) / (k * k) - 0.5));
        area_b_.push_back(static_cast<float>((j * k + i + 0.5) / (k * k) - 0.5));
      }
    // The ray's derivatives by central differences of the neighbours' rays (one-sided at the
    // border): exact for a pinhole, second order for a lens.
    ray_xx_.resize(n);
    ray_xy_.resize(n);
    ray_yx_.resize(n);
    ray_yy_.resize(n);
    const int w = cam_.width, h = cam_.height;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int i = y * w + x;
        const int xl = std::max(x - 1, 0), xr = std::min(x + 1, w - 1), yu = std::max(y - 1, 0), yd = std::min(y + 1, h - 1);
        const float sx = 1.0f / static_cast<float>(std::max(xr - xl, 1)), sy = 1.0f / static_cast<float>(std::max(yd - yu, 1));
        ray_xx_[i] = (ray_x_[y * w + xr] - ray_x_[y * w + xl]) * sx;
        ray_yx_[i] = (ray_y_[y * w + xr] - ray_y_[y * w + xl]) * sx;
        ray_xy_[i] = (ray_x_[yd * w + x] - ray_x_[yu * w + x]) * sy;
        ray_yy_[i] = (ray_y_[yd * w + x] - ray_y_[yu * w + x]) * sy;
      }
  }
  // The table is standardized to mean 0 and variance 1 exactly, so the noise it gives has
  // the modelled σ however few entries it has.
  std::mt19937_64 rng(stream_seed(seed_, "render-table"));
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> g(kGaussTable);
  double mean = 0.0, var = 0.0;
  for (double& x : g) mean += (x = n01(rng)) / kGaussTable;
  for (double x : g) var += (x - mean) * (x - mean) / kGaussTable;
  gauss_.resize(kGaussTable);
  for (int k = 0; k < kGaussTable; ++k) gauss_[k] = static_cast<float>((g[k] - mean) / std::sqrt(var));
  // θ/(π/2 − θ) of the incidence angle over cos θ (Nguyen 2012's incidence terms).
  // Entries past cos θ = 1 (rounding) repeat normal incidence.
  ratio_of_cos_.assign(kCosMask + 1, 0.0f);
  for (int k = 0; k < kCosBins; ++k) {
    const float theta = std::min(fast_acos(static_cast<float>(k) / kCosBins), 1.5f);
    ratio_of_cos_[k] = theta / (0.5f * std::numbers::pi_v<float> - theta);
  }
}

bool Renderer::distorted_box(double x0, double y0, double x1, double y1, int box[4]) const {
  // Every pixel whose ray lies in [x0, x1] × [y0, y1] has its row's and its column's ray
  // range meeting the box, so the first and last such row and column bound it (exactly
  // conservative, however strong the distortion). For a lens whose ranges grow along the
  // image (every lens that does not fold) they are found by bisection.
  auto bounds = [](const std::vector<float>& lo, const std::vector<float>& hi, bool monotone, double a, double b,
                   int& first, int& last) {
    const int n = static_cast<int>(lo.size());
    if (monotone) {
      first = static_cast<int>(std::lower_bound(hi.begin(), hi.end(), a) - hi.begin());
      last = static_cast<int>(std::upper_bound(lo.begin(), lo.end(), b) - lo.begin()) - 1;
      return;
    }
    first = n;
    last = -1;
    for (int i = 0; i < n; ++i)
      if (hi[i] >= a && lo[i] <= b) { first = std::min(first, i); last = i; }
  };
  int r0, r1, c0, c1;
  bounds(row_lo_, row_hi_, ranges_monotone_, y0, y1, r0, r1);
  bounds(col_lo_, col_hi_, ranges_monotone_, x0, x1, c0, c1);
  box[0] = c0;
  box[1] = r0;
  box[2] = c1 + 1;
  box[3] = r1 + 1;
  return box[2] > box[0] && box[3] > box[1];
}

bool Renderer::screen_box(const std::vector<Vec3>& pts, int box[4]) const {
  // Points in front of the near plane, plus where segments between corners cross it: their
  // projections bound the primitive's image (conservatively). The bounds are kept as they
  // come: this runs per primitive and per rolling-shutter band, so it allocates nothing.
  bool any = false;
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  auto extend = [&](double x, double y) {
    any = true;
    x0 = std::min(x0, x); x1 = std::max(x1, x);
    y0 = std::min(y0, y); y1 = std::max(y1, y);
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].z() >= kNear) extend(pts[i].x() / pts[i].z(), pts[i].y() / pts[i].z());
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      const double a = pts[i].z() - kNear, b = pts[j].z() - kNear;
      if (a * b >= 0.0) continue;
      const Vec3 q = pts[i] + (pts[j] - pts[i]) * (a / (a - b));
      extend(q.x() / kNear, q.y() / kNear);
    }
  }
  if (!any) return false;
  if (cam_.has_distortion()) return distorted_box(x0, y0, x1, y1, box);
  const double pad = 1.0;
  auto clampi = [](double v, int lo, int hi) { return static_cast<int>(std::clamp(v, double(lo), double(hi))); };
  box[0] = clampi(std::floor(x0 * cam_.fx + cam_.cx - pad), 0, cam_.width);
  box[1] = clampi(std::floor(y0 * cam_.fy + cam_.cy - pad), 0, cam_.height);
  box[2] = clampi(std::ceil(x1 * cam_.fx + cam_.cx + pad), 0, cam_.width);
  box[3] = clampi(std::ceil(y1 * cam_.fy + cam_.cy + pad), 0, cam_.height);
  return box[2] > box[0] && box[3] > box[1];
}

void Renderer::raster_rects(const Mat3& R_GtoC, const Vec3& o, int y0, int y1, Buffers& b) const {
  const auto& rects = geo_.rects();
  b.views.resize(rects.size());
  std::vector<Vec3> corners(4);
  for (std::size_t k = 0; k < rects.size(); ++k) {
    const Rect& r = rects[k];
    b.views[k] = rect_view(r, R_GtoC, o);
    const Vec3 oc = R_GtoC * (r.o - o), eu = R_GtoC * r.eu, ev = R_GtoC * r.ev;
    corners = {oc, oc + eu * r.lu, oc + eu * r.lu + ev * r.lv, oc + ev * r.lv};
    int box[4];
    if (!screen_box(corners, box)) continue;
    for (int y = std::max(box[1], y0); y < std::min(box[3], y1); ++y) {
      const int i = y * cam_.width + box[0];
      raster_row(b.views[k], ray_x_.data() + i, ray_y_.data() + i, b.z.data() + i, b.id.data() + i, box[2] - box[0],
                 static_cast<std::int32_t>(k));
    }
  }
}

void Renderer::raster_cylinders(const Mat3& R_CtoG, const Vec3& o, int y0, int y1, Buffers& b) const {
  const Mat3 R_GtoC = R_CtoG.transpose();
  const int base = static_cast<int>(geo_.rects().size());
  std::vector<Vec3> corners;
  for (std::size_t k = 0; k < geo_.cylinders().size(); ++k) {
    const Cyl& c = geo_.cylinders()[k];
    corners.clear();
    for (int m = 0; m < 8; ++m)
      corners.push_back(R_GtoC * (Vec3(c.c.x() + ((m & 1) ? c.r : -c.r), c.c.y() + ((m & 2) ? c.r : -c.r),
                                       (m & 4) ? c.z1 : c.z0) - o));
    int box[4];
    if (!screen_box(corners, box)) continue;
    for (int y = std::max(box[1], y0); y < std::min(box[3], y1); ++y)
      for (int x = box[0]; x < box[2]; ++x) {
        const int i = y * cam_.width + x;
        const Vec3 dir = R_CtoG * Vec3(ray_x_[i], ray_y_[i], 1.0);  // t = z along this ray
        Hit h;
        if (!intersect_cylinder(c, o, dir, kNear, b.z[i], h)) continue;
        b.z[i] = static_cast<float>(h.t);
        b.u[i] = static_cast<float>(h.u);
        b.v[i] = static_cast<float>(h.v);
        b.id[i] = base + static_cast<int>(k);
        b.cosi[i] = static_cast<float>(std::abs(h.n.dot(dir)) / dir.norm());
        if (!area_a_.empty()) {
          // (u, v) along the tangent plane at the hit for a ray moved by one pixel along x or y:
          // dX = t (dd − dir (n·dd)/(n·dir)), dd the ray's derivative.
          const bool cap = std::abs(h.n.z()) > 0.5;
          const Vec3 eu = cap ? Vec3::UnitX() : Vec3(-h.n.y(), h.n.x(), 0.0), ev = cap ? Vec3::UnitY() : Vec3::UnitZ();
          auto step = [&](double drx, double dry) {
            const Vec3 dd = R_CtoG * Vec3(drx, dry, 0.0);
            return Vec3(h.t * (dd - dir * (h.n.dot(dd) / h.n.dot(dir))));
          };
          const Vec3 dx = step(ray_xx_[i], ray_yx_[i]), dy = step(ray_xy_[i], ray_yy_[i]);
          b.ju_x[i] = static_cast<float>(eu.dot(dx));
          b.ju_y[i] = static_cast<float>(eu.dot(dy));
          b.jv_x[i] = static_cast<float>(ev.dot(dx));
          b.jv_y[i] = static_cast<float>(ev.dot(dy));
        }
      }
  }
}

void Renderer::resolve_mirrors(const Mat3& R_CtoG, const Vec3& o, int y0, int y1, Buffers& b) const {
  const int i0 = y0 * cam_.width, i1 = y1 * cam_.width;
  const float* __restrict z = b.z.data();
  float* __restrict zd = b.zd.get();
  for (int i = i0; i < i1; ++i) zd[i] = z[i] < kInf ? z[i] : 0.0f;
  if (!has_mirror_) return;
  const auto& rects = geo_.rects();
  for (int i = i0; i < i1; ++i) {
    if (b.id[i] < 0 || b.id[i] >= static_cast<int>(rects.size()) || !rects[b.id[i]].mirror) continue;
    const Vec3 dir = R_CtoG * Vec3(ray_x_[i], ray_y_[i], 1.0);
    const Vec3 p = o + static_cast<double>(b.z[i]) * dir;
    const Vec3 n = rects[b.id[i]].n;
    const Vec3 refl = (dir - 2.0 * dir.dot(n) * n).normalized();
    const auto hit = geo_.cast(p, refl, 1e-4);
    if (!hit) {
      b.zd[i] = 0.0f;
      continue;
    }
    // The sensor sees the reflection as a point behind the mirror on the original ray.
    b.zd[i] = static_cast<float>(b.z[i] + hit->t / dir.norm());
    b.mirrored.emplace_back(i, *hit);
  }
}

RenderedFrame Renderer::render(const Mat3& R_CtoG, const Vec3& p_CinG, std::size_t frame_index,
                               bool with_truth) const {
  return render_rows({CameraPose{R_CtoG, p_CinG}}, cam_.height, frame_index, RenderOutput::kColorAndDepth, with_truth);
}

RenderedFrame Renderer::render_rows(const std::vector<CameraPose>& poses, int rows_per_band, std::size_t k,
                                    RenderOutput what, bool with_truth) const {
  PGDVIO_ASSERT(!poses.empty() && rows_per_band >= 1);
  // One set of buffers per thread, kept across frames: a fresh 10 MB per frame cost more in page
  // faults (first touch of newly mapped memory) than shading the frame.
  thread_local std::unique_ptr<Buffers> kept;
  if (!kept || kept->n != cam_.width * cam_.height) kept = std::make_unique<Buffers>(cam_.width * cam_.height);
  else kept->clear();
  Buffers& b = *kept;
  const bool want_depth = what != RenderOutput::kColor;
  const int bands = static_cast<int>(poses.size());
  for (int j = 0; j < bands; ++j) {
    const int y0 = std::min(j * rows_per_band, cam_.height);
    const int y1 = j + 1 == bands ? cam_.height : std::min((j + 1) * rows_per_band, cam_.height);
    if (y0 >= y1) continue;
    const CameraPose& m = poses[j];
    raster_rects(m.R_CtoG.transpose(), m.p_CinG, y0, y1, b);
    raster_cylinders(m.R_CtoG, m.p_CinG, y0, y1, b);
    resolve_mirrors(m.R_CtoG, m.p_CinG, y0, y1, b);
    // Depth alone still shades: shading writes the incidence angles of rectangles, and the
    // dark-surface holes read the rendered brightness.
    shade(m.R_CtoG, m.p_CinG, k, y0, y1, b);
  }
  // Area sampling over geometry edges, once every band's primitives are known (an edge pixel
  // looks at the rows around it). The colour only: a depth pass keeps its point-sampled edges.
  if (!area_a_.empty() && what != RenderOutput::kDepth)
    for (int j = 0; j < bands; ++j) {
      const int y0 = std::min(j * rows_per_band, cam_.height);
      const int y1 = j + 1 == bands ? cam_.height : std::min((j + 1) * rows_per_band, cam_.height);
      if (y0 < y1) shade_edges(poses[j].R_CtoG, poses[j].p_CinG, k, y0, y1, b);
    }
  RenderedFrame out;
  if (what != RenderOutput::kDepth) {
    const cv::Mat planes[3] = {cv::Mat(cam_.height, cam_.width, CV_8UC1, b.cb.get()),
                               cv::Mat(cam_.height, cam_.width, CV_8UC1, b.cg.get()),
                               cv::Mat(cam_.height, cam_.width, CV_8UC1, b.cr.get())};
    cv::merge(planes, 3, out.color);
  }
  if (want_depth) {
    out.depth.create(cam_.height, cam_.width, CV_32FC1);
    apply_depth_model(b, k, out.depth);
    apply_sensor_artefacts(b, k, out.depth);
  }
  if (with_truth) write_truth(poses, rows_per_band, b, out);
  return out;
}

void Renderer::write_truth(const std::vector<CameraPose>& poses, int rows_per_band, const Buffers& b,
                           RenderedFrame& out) const {
  out.depth_true.create(cam_.height, cam_.width, CV_32FC1);
  out.plane_id.create(cam_.height, cam_.width, CV_32SC1);
  const int nr = static_cast<int>(geo_.rects().size());
  for (int i = 0; i < b.n; ++i) {
    out.depth_true.ptr<float>()[i] = std::isfinite(b.z[i]) ? b.z[i] : 0.0f;
    int pid = -1;
    if (b.id[i] >= 0 && b.id[i] < nr) pid = geo_.rects()[b.id[i]].plane_id;
    out.plane_id.ptr<int>()[i] = pid;
  }
  // Cylinder caps: recover the plane from the exact hit, with the pose of the pixel's band.
  const int last = static_cast<int>(poses.size()) - 1;
  for (int i = 0; i < b.n; ++i)
    if (b.id[i] >= nr && geo_.cylinders()[b.id[i] - nr].cap_plane_id >= 0) {
      const CameraPose& m = poses[std::min(i / cam_.width / rows_per_band, last)];
      const Vec3 dir = m.R_CtoG * Vec3(ray_x_[i], ray_y_[i], 1.0);
      const Vec3 p = m.p_CinG + static_cast<double>(b.z[i]) * dir;
      const Cyl& c = geo_.cylinders()[b.id[i] - nr];
      if (std::abs(p.z() - c.z1) < 1e-4) out.plane_id.ptr<int>()[i] = c.cap_plane_id;
    }
}

Eigen::Vector3d Renderer::color_gains(std::size_t k) const {
  const ColorOptions& c = opt_.color;
  double gain = 255.0 * exposure_gain(seed_, k, c.exposure_change);
  // Auto-exposure and white balance wander over tens of seconds (off by default: factors of 1).
  const double t = static_cast<double>(k) / opt_.camera.rate_hz;
  if (c.gain_drift > 0.0) gain *= 1.0 + c.gain_drift * slow_wave(seed_, "render-gain", t, 23.0, 8.3);
  double red = c.wb_red, blue = c.wb_blue;
  if (c.wb_drift > 0.0) {
    red *= 1.0 + c.wb_drift * slow_wave(seed_, "render-wb-red", t, 17.0, 6.1);
    blue *= 1.0 + c.wb_drift * slow_wave(seed_, "render-wb-blue", t, 13.0, 5.3);
  }
  return {gain * blue, gain, gain * red};
}

void Renderer::shade(const Mat3& R_CtoG, const Vec3& o, std::size_t k, int y0, int y1, Buffers& b) const {
  const Shading s = frame_shading(opt_.color, color_gains(k), geo_.ceiling_z(), cam_.fx, R_CtoG, o,
                                 frame_key(stream_seed(seed_, "render-color"), k), ray_x_.data(), ray_y_.data(),
                                 ray_norm_.data(), gauss_.data());
  const auto& rects = geo_.rects();
  const int w = cam_.width, nr = static_cast<int>(rects.size());
  const bool area = !area_a_.empty();
  const AreaSampling m{area_a_.data(), area_b_.data(), static_cast<int>(area_a_.size()),
                       area ? 1.0f / std::sqrt(static_cast<float>(area_a_.size())) : 1.0f,
                       ray_xx_.data(), ray_xy_.data(), ray_yx_.data(), ray_yy_.data()};
  for (int y = y0; y < y1; ++y)
    for (int x0 = 0; x0 < w;) {
      // One run = consecutive pixels of the row showing the same primitive.
      const int i0 = y * w + x0, id = b.id[i0];
      int x1 = x0 + 1;
      while (x1 < w && b.id[y * w + x1] == id) ++x1;
      const int i1 = y * w + x1;
      x0 = x1;
      if (id < 0) {
        s.background(b, i0, i1);
      } else if (id < nr && rects[id].mirror) {
        s.mirror(b, i0, i1, rects[id], b.views[id], b.next_mirror);
      } else if (id < nr) {
        with_albedo(rects[id].texture, rects[id].seed, [&](auto a) {
          if (area) s.surface_area<true>(b, m, i0, i1, b.views[id], a);
          else s.surface<true>(b, i0, i1, b.views[id], a);
        });
      } else {
        const Cyl& cyl = geo_.cylinders()[id - nr];
        with_albedo(cyl.texture, cyl.seed, [&](auto a) {
          if (area) s.surface_area<false>(b, m, i0, i1, b.views.front(), a);
          else s.surface<false>(b, i0, i1, b.views.front(), a);
        });
      }
    }
}

void Renderer::shade_edges(const Mat3& R_CtoG, const Vec3& o, std::size_t k, int y0, int y1, Buffers& b) const {
  const Mat3 R_GtoC = R_CtoG.transpose();
  const auto& rects = geo_.rects();
  const int w = cam_.width, h = cam_.height, nr = static_cast<int>(rects.size());
  for (int j = 0; j < nr; ++j) b.views[j] = rect_view(rects[j], R_GtoC, o);
  const Shading s = frame_shading(opt_.color, color_gains(k), geo_.ceiling_z(), cam_.fx, R_CtoG, o,
                                  frame_key(stream_seed(seed_, "render-color"), k), ray_x_.data(), ray_y_.data(),
                                  ray_norm_.data(), gauss_.data());
  const int ns = static_cast<int>(area_a_.size());
  const float inv_k = 1.0f / std::sqrt(static_cast<float>(ns)), inv_n = 1.0f / static_cast<float>(ns);
  std::vector<std::uint8_t>& flag = b.edge_flag;
  flag.resize(static_cast<std::size_t>(w));
  for (int y = y0; y < y1; ++y) {
    // Outside the image a row compares with itself.
    const std::int32_t* mid = b.id.data() + y * w;
    edge_flags(y > 0 ? mid - w : mid, mid, y < h - 1 ? mid + w : mid, flag.data(), w);
    for (int x = 0; x < w; ++x) {
      if (!flag[x]) continue;
      // An edge pixel: a neighbour's centre shows another primitive (or nothing). A straight
      // edge that crosses the pixel's square separates its centre from one of its 8 neighbours'.
      const int i = y * w + x, id = b.id[i];
      int cand[9], nc = 0;
      bool other = false, background = id < 0, mirror = false;
      if (id >= 0) cand[nc++] = id;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || xx >= w || yy < 0 || yy >= h) continue;
          const int q = b.id[yy * w + xx];
          if (q == id) continue;
          other = true;
          if (q < 0) background = true;
          else if (std::find(cand, cand + nc, q) == cand + nc) cand[nc++] = q;
        }
      if (!other) continue;
      for (int c = 0; c < nc; ++c) mirror = mirror || (cand[c] < nr && rects[cand[c]].mirror);
      if (mirror) continue;  // mirrors keep the point-sampled edge
      float sb = 0.0f, sg = 0.0f, sr = 0.0f;
      for (int m = 0; m < ns && !mirror; ++m) {
        const float qx = ray_x_[i] + area_a_[m] * ray_xx_[i] + area_b_[m] * ray_xy_[i];
        const float qy = ray_y_[i] + area_a_[m] * ray_yx_[i] + area_b_[m] * ray_yy_[i];
        const Vec3 dir = R_CtoG * Vec3(qx, qy, 1.0);  // t = z along this ray
        // The nearest of the primitives seen around the pixel, as rasterization would pick it.
        float best = kInf, hu = 0.0f, hv = 0.0f, hc = 1.0f;
        int hit = -1;
        for (int c = 0; c < nc; ++c) {
          if (cand[c] < nr) {
            const RectView& r = b.views[cand[c]];
            const float z = r.d / (r.nx * qx + r.ny * qy + r.nz);
            const float u = z * (r.ux * qx + r.uy * qy + r.uz) - r.cu, v = z * (r.vx * qx + r.vy * qy + r.vz) - r.cv;
            if (!(z > kNear && z < best && u >= 0.0f && v >= 0.0f && u <= r.lu && v <= r.lv)) continue;
            best = z;
            hit = cand[c];
            hu = u;
            hv = v;
            hc = std::abs(r.nx * qx + r.ny * qy + r.nz) / std::sqrt(qx * qx + qy * qy + 1.0f);
          } else {
            Hit hh;
            if (!intersect_cylinder(geo_.cylinders()[cand[c] - nr], o, dir, kNear, best, hh)) continue;
            best = static_cast<float>(hh.t);
            hit = cand[c];
            hu = static_cast<float>(hh.u);
            hv = static_cast<float>(hh.v);
            hc = static_cast<float>(std::abs(hh.n.dot(dir)) / dir.norm());
          }
        }
        if (hit < 0 && !background) {
          // None of the neighbours' primitives: one thinner than a pixel, found by casting.
          if (const auto hh = geo_.cast(o, dir, kNear)) {
            mirror = hh->mirror;
            best = static_cast<float>(hh->t);
            hit = hh->primitive;
            hu = static_cast<float>(hh->u);
            hv = static_cast<float>(hh->v);
            hc = static_cast<float>(std::abs(hh->n.dot(dir)) / dir.norm());
          }
        }
        if (hit < 0) {
          sb += kBackground;
          sg += kBackground;
          sr += kBackground;
          continue;
        }
        const Texture tex = hit < nr ? rects[hit].texture : geo_.cylinders()[hit - nr].texture;
        const std::uint32_t seed = hit < nr ? rects[hit].seed : geo_.cylinders()[hit - nr].seed;
        const float footprint = best * std::sqrt(qx * qx + qy * qy + 1.0f) * s.inv_f / vmax(hc, 0.25f) * inv_k;
        const detail::Rgb a = detail::albedo(tex, hu, hv, seed, footprint);
        const float light = s.light_at(s.ox + best * (s.r00 * qx + s.r01 * qy + s.r02),
                                       s.oy + best * (s.r10 * qx + s.r11 * qy + s.r12),
                                       s.oz + best * (s.r20 * qx + s.r21 * qy + s.r22));
        sb += a.b * (s.gain_b * light);
        sg += a.g * (s.gain_g * light);
        sr += a.r * (s.gain_r * light);
      }
      if (mirror) continue;
      const float e = s.noise(i, gauss_.data());
      b.cb[i] = to_u8(sb * inv_n + e);
      b.cg[i] = to_u8(sg * inv_n + e);
      b.cr[i] = to_u8(sr * inv_n + e);
    }
  }
}

void Renderer::apply_depth_model(Buffers& b, std::size_t k, cv::Mat& depth) const {
  const DepthOptions& d = opt_.depth;
  float* out = depth.ptr<float>();
  const float zmin = static_cast<float>(d.min_range), zmax = static_cast<float>(d.max_range);
  if (d.edge_fattening_px > 0)
    fatten_edges(b.zd.get(), cam_.width, cam_.height, d.edge_fattening_px, static_cast<float>(d.edge_threshold));
  if (!d.noise) {
    for (int i = 0; i < b.n; ++i) {
      const float z = static_cast<float>(fround(b.zd[i] * 1000.0f)) * 0.001f;
      out[i] = (z >= zmin) & (z <= zmax) ? z : 0.0f;
    }
    return;
  }
  depth_edges(b, cam_.width, cam_.height, static_cast<float>(d.edge_threshold));
  const std::uint64_t stream = stream_seed(seed_, "render-depth");
  const DepthModel m{cam_.width, cam_.height, zmin, zmax,
                     static_cast<float>(std::cos(d.grazing_deg * std::numbers::pi / 180.0)),
                     static_cast<float>(d.lateral_sigma_px), static_cast<std::int32_t>(d.dropout * 65536.0),
                     static_cast<std::int32_t>(d.edge_hole_prob * 65536.0), frame_key(stream, k),
                     frame_key(stream ^ 0x5851F42D4C957F2Dull, k), frame_key(stream ^ 0x14057B7EF767814Full, k)};
  for (int y = 0; y < cam_.height; ++y)
    depth_row(m, y, b.zd.get(), b.ze.get(), b.cosi.get(), gauss_.data(), ratio_of_cos_.data(), out);
}

void Renderer::apply_sensor_artefacts(const Buffers& b, std::size_t k, cv::Mat& depth) const {
  const DepthOptions& d = opt_.depth;
  float* out = depth.ptr<float>();
  if (d.disparity_step > 0.0) {
    quantize_disparity(out, b.n, d.disparity_step);
    const float zmin = static_cast<float>(d.min_range), zmax = static_cast<float>(d.max_range);
    for (int i = 0; i < b.n; ++i) out[i] = (out[i] >= zmin) & (out[i] <= zmax) ? out[i] : 0.0f;
  }
  if (d.dark_threshold > 0.0 && d.dark_hole_prob > 0.0) {
    // The projected pattern is lost on dark surfaces: a hole with probability dark_hole_prob
    // where the rendered grey level is below the threshold.
    const std::uint32_t key = frame_key(stream_seed(seed_, "render-depth-dark"), k);
    const float limit = static_cast<float>(3.0 * d.dark_threshold);
    const std::uint32_t prob = static_cast<std::uint32_t>(d.dark_hole_prob * 65536.0);
    for (int i = 0; i < b.n; ++i) {
      const float sum = static_cast<float>(b.cb[i]) + static_cast<float>(b.cg[i]) + static_cast<float>(b.cr[i]);
      if (sum < limit && (pixel_hash(static_cast<std::uint32_t>(i), key) & 0xFFFFu) < prob) out[i] = 0.0f;
    }
  }
}

}  // namespace pgdvio::sim
