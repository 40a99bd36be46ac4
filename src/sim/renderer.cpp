#include "pgdvio/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "pgdvio/sim/depth_noise.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "textures.hpp"

namespace pgdvio::sim {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr float kNear = 0.05f;  // m: nothing nearer than this is rendered
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kGaussTable = 1 << 12;  // 16 KB: stays in L1 under random access

/// Small fast generator for per-pixel noise (xorshift64*).
struct FastRng {
  std::uint64_t s;
  explicit FastRng(std::uint64_t seed) : s(seed ? seed : 0x9E3779B97F4A7C15ull) {}
  std::uint32_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return static_cast<std::uint32_t>((s * 0x2545F4914F6CDD1Dull) >> 32);
  }
  std::uint64_t next64() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 0x2545F4914F6CDD1Dull;
  }
  float uniform() { return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f); }
};

constexpr int kGaussMask = kGaussTable - 1;

/// acos with |error| < 1e-4 rad (Abramowitz & Stegun 4.4.45), for x in [0, 1].
inline float fast_acos(float x) {
  return std::sqrt(std::max(0.0f, 1.0f - x)) * (1.5707288f + x * (-0.2121144f + x * (0.0742610f - 0.0187293f * x)));
}

inline std::uint8_t to_u8(float v) { return static_cast<std::uint8_t>(std::min(255.0f, std::max(0.0f, v)) + 0.5f); }

/// Nearest integer without a library call (|x| < 2^30).
inline int fround(float x) { return detail::ffloor(x + 0.5f); }

}  // namespace

struct Renderer::Buffers {
  int n = 0;
  std::vector<float> z;     // z of the first surface along the optical axis
  std::vector<float> zd;    // z the depth camera would measure (differs on mirrors)
  std::vector<float> u, v;  // surface coordinates for texturing
  std::vector<float> cosi;  // |cos| of the incidence angle
  std::vector<int> id;      // primitive index, −1 = nothing
  std::vector<std::pair<int, Hit>> mirrored;  // pixels that show a reflection
  explicit Buffers(int count)
      : n(count), z(count, kInf), zd(count, 0.0f), u(count), v(count), cosi(count, 1.0f), id(count, -1) {}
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
  std::mt19937_64 rng(stream_seed(seed_, "render-table"));
  std::normal_distribution<float> n01(0.0f, 1.0f);
  gauss_.resize(kGaussTable);
  for (float& g : gauss_) g = n01(rng);
}

bool Renderer::screen_box(const std::vector<Vec3>& pts, int box[4]) const {
  // Points in front of the near plane, plus where segments between corners cross it: their
  // projections bound the primitive's image (conservatively).
  std::vector<Eigen::Vector2d> proj;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].z() >= kNear) proj.emplace_back(pts[i].x() / pts[i].z(), pts[i].y() / pts[i].z());
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      const double a = pts[i].z() - kNear, b = pts[j].z() - kNear;
      if (a * b >= 0.0) continue;
      const Vec3 q = pts[i] + (pts[j] - pts[i]) * (a / (a - b));
      proj.emplace_back(q.x() / kNear, q.y() / kNear);
    }
  }
  if (proj.empty()) return false;
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  for (const auto& p : proj) {
    x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
  }
  const double pad = cam_.has_distortion() ? 12.0 : 1.0;  // radtan moves pixels a few px
  auto clampi = [](double v, int lo, int hi) { return static_cast<int>(std::clamp(v, double(lo), double(hi))); };
  box[0] = clampi(std::floor(x0 * cam_.fx + cam_.cx - pad), 0, cam_.width);
  box[1] = clampi(std::floor(y0 * cam_.fy + cam_.cy - pad), 0, cam_.height);
  box[2] = clampi(std::ceil(x1 * cam_.fx + cam_.cx + pad), 0, cam_.width);
  box[3] = clampi(std::ceil(y1 * cam_.fy + cam_.cy + pad), 0, cam_.height);
  return box[2] > box[0] && box[3] > box[1];
}

void Renderer::raster_rects(const Mat3& R_GtoC, const Vec3& o, Buffers& b) const {
  const auto& rects = geo_.rects();
  std::vector<Vec3> corners(4);
  for (std::size_t k = 0; k < rects.size(); ++k) {
    const Rect& r = rects[k];
    const Vec3 oc = R_GtoC * (r.o - o), eu = R_GtoC * r.eu, ev = R_GtoC * r.ev, n = R_GtoC * r.n;
    corners = {oc, oc + eu * r.lu, oc + eu * r.lu + ev * r.lv, oc + ev * r.lv};
    int box[4];
    if (!screen_box(corners, box)) continue;
    // Plane n·X = d in {C}; a pixel's ray X = z (x, y, 1) meets it at z = d / (n·(x, y, 1)).
    const float d = static_cast<float>(n.dot(oc)), nx = n.x(), ny = n.y(), nz = n.z();
    const float ox = oc.x(), oy = oc.y(), oz = oc.z();
    const float ux = eu.x(), uy = eu.y(), uz = eu.z(), vx = ev.x(), vy = ev.y(), vz = ev.z();
    const float lu = r.lu, lv = r.lv;
    for (int y = box[1]; y < box[3]; ++y) {
      const int row = y * cam_.width;
      for (int x = box[0]; x < box[2]; ++x) {
        const int i = row + x;
        const float rx = ray_x_[i], ry = ray_y_[i];
        const float den = nx * rx + ny * ry + nz;
        const float z = d / den;
        if (!(z > kNear && z < b.z[i])) continue;
        const float qx = z * rx - ox, qy = z * ry - oy, qz = z - oz;
        const float u = qx * ux + qy * uy + qz * uz, v = qx * vx + qy * vy + qz * vz;
        if (u < 0.0f || v < 0.0f || u > lu || v > lv) continue;
        b.z[i] = z;
        b.u[i] = u;
        b.v[i] = v;
        b.id[i] = static_cast<int>(k);
        b.cosi[i] = std::abs(den) / ray_norm_[i];
      }
    }
  }
}

void Renderer::raster_cylinders(const Mat3& R_CtoG, const Vec3& o, Buffers& b) const {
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
    for (int y = box[1]; y < box[3]; ++y)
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
      }
  }
}

void Renderer::resolve_mirrors(const Mat3& R_CtoG, const Vec3& o, Buffers& b) const {
  const auto& rects = geo_.rects();
  for (int i = 0; i < b.n; ++i) {
    b.zd[i] = std::isfinite(b.z[i]) ? b.z[i] : 0.0f;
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
  Buffers b(cam_.width * cam_.height);
  raster_rects(R_CtoG.transpose(), p_CinG, b);
  raster_cylinders(R_CtoG, p_CinG, b);
  resolve_mirrors(R_CtoG, p_CinG, b);
  RenderedFrame out;
  out.color.create(cam_.height, cam_.width, CV_8UC3);
  shade(R_CtoG, p_CinG, frame_index, b, out.color);
  out.depth.create(cam_.height, cam_.width, CV_32FC1);
  apply_depth_model(b, frame_index, out.depth);
  if (with_truth) {
    out.depth_true.create(cam_.height, cam_.width, CV_32FC1);
    out.plane_id.create(cam_.height, cam_.width, CV_32SC1);
    const int nr = static_cast<int>(geo_.rects().size());
    for (int i = 0; i < b.n; ++i) {
      out.depth_true.ptr<float>()[i] = std::isfinite(b.z[i]) ? b.z[i] : 0.0f;
      int pid = -1;
      if (b.id[i] >= 0 && b.id[i] < nr) pid = geo_.rects()[b.id[i]].plane_id;
      out.plane_id.ptr<int>()[i] = pid;
    }
    // Cylinder caps: recover the plane from the exact hit.
    for (int i = 0; i < b.n; ++i)
      if (b.id[i] >= nr && geo_.cylinders()[b.id[i] - nr].cap_plane_id >= 0) {
        const Vec3 dir = R_CtoG * Vec3(ray_x_[i], ray_y_[i], 1.0);
        const Vec3 p = p_CinG + static_cast<double>(b.z[i]) * dir;
        const Cyl& c = geo_.cylinders()[b.id[i] - nr];
        if (std::abs(p.z() - c.z1) < 1e-4) out.plane_id.ptr<int>()[i] = c.cap_plane_id;
      }
  }
  return out;
}

namespace {

/// Exposure gain of frame k: a smooth, seeded variation around 1 (auto-exposure drifting).
double exposure_gain(std::uint64_t seed, std::size_t k, double amplitude) {
  const double p1 = (seed % 1000) * 0.00628, p2 = ((seed / 1000) % 1000) * 0.00628;
  const double t = static_cast<double>(k);
  return 1.0 + amplitude * (0.7 * std::sin(2.0 * std::numbers::pi * t / 150.0 + p1) +
                            0.5 * std::sin(2.0 * std::numbers::pi * t / 47.0 + p2));
}

}  // namespace

void Renderer::shade(const Mat3& R_CtoG, const Vec3& o, std::size_t k, Buffers& b, cv::Mat& color) const {
  const ColorOptions& c = opt_.color;
  const float gain = static_cast<float>(255.0 * exposure_gain(seed_, k, c.exposure_change));
  const float ambient = static_cast<float>(c.ambient), spacing = static_cast<float>(c.light_spacing);
  const float inv_spacing = 1.0f / spacing;
  const float ceiling = static_cast<float>(geo_.ceiling_z()) - 0.05f;
  const float inv_f = 1.0f / static_cast<float>(cam_.fx), sigma = static_cast<float>(c.pixel_noise);
  const Eigen::Matrix3f R = R_CtoG.cast<float>();
  const Eigen::Vector3f of = o.cast<float>();
  const int nr = static_cast<int>(geo_.rects().size());
  FastRng rng(stream_seed(seed_, "render-color") + k);
  std::size_t next_mirror = 0;
  std::uint8_t* px = color.ptr<std::uint8_t>();
  for (int i = 0; i < b.n; ++i, px += 3) {
    const int id = b.id[i];
    const float noise = sigma * gauss_[rng.next() & kGaussMask];
    if (id < 0) {
      px[0] = px[1] = px[2] = to_u8(noise + 10.0f);
      continue;
    }
    Texture tex;
    std::uint32_t tseed;
    float u = b.u[i], v = b.v[i], z = b.z[i];
    Eigen::Vector3f p = of + z * (R * Eigen::Vector3f(ray_x_[i], ray_y_[i], 1.0f));
    if (next_mirror < b.mirrored.size() && b.mirrored[next_mirror].first == i) {
      const Hit& h = b.mirrored[next_mirror++].second;
      tex = h.texture;
      tseed = h.seed;
      u = static_cast<float>(h.u);
      v = static_cast<float>(h.v);
      p = h.p.cast<float>();
      z = b.zd[i];
    } else if (id < nr) {
      tex = geo_.rects()[id].texture;
      tseed = geo_.rects()[id].seed;
    } else {
      tex = geo_.cylinders()[id - nr].texture;
      tseed = geo_.cylinders()[id - nr].seed;
    }
    const float footprint = z * ray_norm_[i] * inv_f / std::max(b.cosi[i], 0.25f);
    const detail::Rgb a = detail::albedo(tex, u, v, tseed, footprint);
    // Ceiling lights on a grid: inverse-square-like falloff from the nearest one.
    const float lx = p.x() - (static_cast<float>(detail::ffloor(p.x() * inv_spacing)) + 0.5f) * spacing;
    const float ly = p.y() - (static_cast<float>(detail::ffloor(p.y() * inv_spacing)) + 0.5f) * spacing;
    const float lz = ceiling - p.z();
    const float light = ambient + (1.0f - ambient) / (1.0f + (lx * lx + ly * ly + lz * lz) * 0.16f);
    const float s = gain * light;
    px[0] = to_u8(a.b * s + noise);
    px[1] = to_u8(a.g * s + noise);
    px[2] = to_u8(a.r * s + noise);
  }
}

void Renderer::apply_depth_model(const Buffers& b, std::size_t k, cv::Mat& depth) const {
  const DepthOptions& d = opt_.depth;
  float* out = depth.ptr<float>();
  const float zmin = static_cast<float>(d.min_range), zmax = static_cast<float>(d.max_range);
  if (!d.noise) {
    for (int i = 0; i < b.n; ++i) {
      const float z = static_cast<float>(fround(b.zd[i] * 1000.0f)) * 0.001f;
      out[i] = z >= zmin && z <= zmax ? z : 0.0f;
    }
    return;
  }
  const int w = cam_.width, h = cam_.height;
  const float cos_graze = static_cast<float>(std::cos(d.grazing_deg * std::numbers::pi / 180.0));
  const float edge = static_cast<float>(d.edge_threshold), base = static_cast<float>(d.lateral_sigma_px);
  const std::uint32_t hole = static_cast<std::uint32_t>(d.edge_hole_prob * 65535.0);
  const std::uint32_t drop = static_cast<std::uint32_t>(d.dropout * 65535.0);
  // θ/(π/2 − θ) of the incidence angle, tabulated over cos θ (Nguyen 2012's incidence terms).
  constexpr int kBins = 1024;
  float ratio_of_cos[kBins + 1];
  for (int k = 0; k <= kBins; ++k) {
    const float theta = std::min(fast_acos(static_cast<float>(k) / kBins), 1.5f);
    ratio_of_cos[k] = theta / (0.5f * std::numbers::pi_v<float> - theta);
  }
  FastRng rng(stream_seed(seed_, "render-depth") + k);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      out[i] = 0.0f;
      // One 64-bit draw: 12 + 12 bits lateral jitter, 12 bits axial noise, 16 bits hole, 12 bits dropout.
      const std::uint64_t r = rng.next64();
      const std::uint32_t r1 = static_cast<std::uint32_t>(r), r2 = static_cast<std::uint32_t>(r >> 32);
      const float c = b.cosi[i];
      if (b.zd[i] <= 0.0f || c < cos_graze || ((r2 >> 20) & 0xFFFu) < (drop >> 4)) continue;
      const float ratio = ratio_of_cos[static_cast<int>(std::min(c, 1.0f) * kBins)];
      // Lateral noise: the value comes from a jittered neighbouring pixel (Nguyen 2012).
      const float sl = base + 0.035f * ratio;
      const int sx = std::clamp(x + fround(sl * gauss_[r1 & kGaussMask]), 0, w - 1);
      const int sy = std::clamp(y + fround(sl * gauss_[(r1 >> 12) & kGaussMask]), 0, h - 1);
      const int j = sy * w + sx;
      const float z = b.zd[j];
      if (z <= 0.0f) continue;
      // Holes along depth discontinuities.
      const float lim = edge * z;
      const bool at_edge = (sx > 0 && std::abs(b.zd[j - 1] - z) > lim) || (sx < w - 1 && std::abs(b.zd[j + 1] - z) > lim) ||
                           (sy > 0 && std::abs(b.zd[j - w] - z) > lim) || (sy < h - 1 && std::abs(b.zd[j + w] - z) > lim);
      if (at_edge && ((r1 >> 24) | ((r2 & 0xFFu) << 8)) < hole) continue;
      const float sz = 0.0012f + 0.0019f * (z - 0.4f) * (z - 0.4f) + 0.0001f / std::sqrt(z) * ratio * ratio;
      const float zn = static_cast<float>(fround((z + sz * gauss_[(r2 >> 8) & kGaussMask]) * 1000.0f)) * 0.001f;
      if (zn >= zmin && zn <= zmax) out[i] = zn;
    }
}

}  // namespace pgdvio::sim
