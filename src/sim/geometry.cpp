#include "pgdvio/sim/geometry.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace pgdvio::sim {

namespace {

using Vec3 = Eigen::Vector3d;

std::uint32_t mix(std::uint32_t a, std::uint32_t b) {
  std::uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u + (a << 6) + (a >> 2));
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  return h;
}

Rect make_rect(const Vec3& o, const Vec3& a, const Vec3& b, Texture tex, std::uint32_t seed) {
  Rect r;
  r.o = o;
  r.lu = a.norm();
  r.lv = b.norm();
  r.eu = a / r.lu;
  r.ev = b / r.lv;
  r.n = r.eu.cross(r.ev).normalized();
  r.texture = tex;
  r.seed = seed;
  return r;
}

/// Texture seed of the i-th element of a kind: shared by elements with the same pattern.
std::uint32_t element_seed(std::uint32_t seed, std::uint32_t kind, std::size_t i, int pattern) {
  return pattern >= 0 ? mix(seed, 900000u + static_cast<std::uint32_t>(pattern) * 8u)
                      : mix(seed, kind + static_cast<std::uint32_t>(i) * 8u);
}

}  // namespace

void SceneGeometry::place_movers(double t) {
  for (const Mover& m : movers_) {
    const Vec3 d = m.box.offset_at(t);
    for (std::size_t k = m.first; k < m.last; ++k) rects_[k].o = m.origins[k - m.first] + d;
  }
}

void SceneGeometry::add_rect(Rect r, const std::string& kind, int source) {
  PlaneGt p;
  p.id = static_cast<int>(planes_.size());
  p.n = r.n;
  p.d = r.n.dot(r.o);
  if (p.d < 0.0) {
    p.n = -p.n;
    p.d = -p.d;
  }
  p.polygon = {r.o, r.o + r.eu * r.lu, r.o + r.eu * r.lu + r.ev * r.lv, r.o + r.ev * r.lv};
  p.kind = kind;
  p.source = source;
  r.plane_id = p.id;
  planes_.push_back(p);
  rects_.push_back(r);
}

SceneGeometry::SceneGeometry(const Scene& s, const Vec3& shift) {
  const std::uint32_t seed = static_cast<std::uint32_t>(s.seed);
  const double fz = s.floor_z - shift.z(), cz = s.ceiling_z - shift.z(), h = s.ceiling_z - s.floor_z;
  floor_z_ = fz;
  ceiling_z_ = cz;
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const Wall& w : s.walls) {
    lo = lo.cwiseMin(w.from).cwiseMin(w.to);
    hi = hi.cwiseMax(w.from).cwiseMax(w.to);
  }
  lo -= shift.head<2>();
  hi -= shift.head<2>();
  const Vec3 ext(hi.x() - lo.x(), 0.0, 0.0), eyt(0.0, hi.y() - lo.y(), 0.0);
  add_rect(make_rect(Vec3(lo.x(), lo.y(), fz), ext, eyt, Texture::kWood, mix(seed, 1)), "floor", -1);
  add_rect(make_rect(Vec3(lo.x(), lo.y(), cz), ext, eyt, Texture::kPlain, mix(seed, 2)), "ceiling", -1);
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const Wall& w = s.walls[i];
    const Vec3 a(w.from.x() - shift.x(), w.from.y() - shift.y(), fz);
    const Vec3 along(w.to.x() - w.from.x(), w.to.y() - w.from.y(), 0.0);
    Rect r = make_rect(a, along, Vec3(0.0, 0.0, h), w.texture, element_seed(seed, 100, i, w.pattern));
    r.mirror = w.mirror;
    add_rect(r, "wall", static_cast<int>(i));
  }
  for (std::size_t i = 0; i < s.boxes.size(); ++i) {
    const Box& b = s.boxes[i];
    const Vec3 mn = b.min - shift, mx = b.max - shift, e = mx - mn;
    const Vec3 ex(e.x(), 0, 0), ey(0, e.y(), 0), ez(0, 0, e.z());
    const std::uint32_t bs = element_seed(seed, 100000, i, b.pattern);
    const int src = static_cast<int>(i);
    const std::size_t first = rects_.size();
    // A moving box is no planar surface of the map: its faces stay out of planes_gt.json.
    auto add = [&](Rect r) {
      if (b.moves()) rects_.push_back(r);
      else add_rect(r, "box", src);
    };
    add(make_rect(mn, ey, ez, b.texture, bs));                 // x = min
    add(make_rect(mn + ex, ey, ez, b.texture, bs + 1));        // x = max
    add(make_rect(mn, ex, ez, b.texture, bs + 2));             // y = min
    add(make_rect(mn + ey, ex, ez, b.texture, bs + 3));        // y = max
    if (b.max.z() < s.ceiling_z - 1e-6) add(make_rect(mn + ez, ex, ey, b.texture, bs + 4));
    if (b.min.z() > s.floor_z + 1e-6) add(make_rect(mn, ex, ey, b.texture, bs + 5));
    if (b.moves()) {
      Mover m{first, rects_.size(), b, {}};
      for (std::size_t k = first; k < rects_.size(); ++k) m.origins.push_back(rects_[k].o);
      movers_.push_back(std::move(m));
    }
  }
  for (std::size_t i = 0; i < s.cylinders.size(); ++i) {
    const Cylinder& c = s.cylinders[i];
    Cyl k;
    k.c = c.center - shift.head<2>();
    k.r = c.radius;
    k.z0 = fz;
    k.z1 = std::min(fz + c.height, cz);
    k.texture = c.texture;
    k.seed = element_seed(seed, 500000, i, c.pattern);
    if (k.z1 < cz - 1e-6) {
      PlaneGt p;
      p.id = static_cast<int>(planes_.size());
      p.n = Vec3::UnitZ();
      p.d = k.z1;
      if (p.d < 0.0) { p.n = -p.n; p.d = -p.d; }
      for (int j = 0; j < 16; ++j) {
        const double a = 2.0 * std::numbers::pi * j / 16;
        p.polygon.emplace_back(k.c.x() + k.r * std::cos(a), k.c.y() + k.r * std::sin(a), k.z1);
      }
      p.kind = "cylinder_cap";
      p.source = static_cast<int>(i);
      k.cap_plane_id = p.id;
      planes_.push_back(p);
    }
    cyls_.push_back(k);
  }
}

bool intersect_rect(const Rect& r, const Vec3& o, const Vec3& dir, double t_min, double t_max, Hit& hit) {
  const double denom = r.n.dot(dir);
  if (std::abs(denom) < 1e-12) return false;
  const double t = r.n.dot(r.o - o) / denom;
  if (!(t > t_min && t < t_max)) return false;
  const Vec3 p = o + t * dir, q = p - r.o;
  const double u = q.dot(r.eu), v = q.dot(r.ev);
  if (u < 0.0 || v < 0.0 || u > r.lu || v > r.lv) return false;
  hit.t = t;
  hit.p = p;
  hit.n = denom < 0.0 ? r.n : Vec3(-r.n);
  hit.u = u;
  hit.v = v;
  hit.plane_id = r.plane_id;
  hit.texture = r.texture;
  hit.mirror = r.mirror;
  hit.seed = r.seed;
  return true;
}

bool intersect_cylinder(const Cyl& c, const Vec3& o, const Vec3& dir, double t_min, double t_max, Hit& hit) {
  bool found = false;
  // Curved side: |(o + t d)_xy − c|² = r².
  const double dx = o.x() - c.c.x(), dy = o.y() - c.c.y();
  const double A = dir.x() * dir.x() + dir.y() * dir.y();
  if (A > 1e-18) {
    const double B = 2.0 * (dx * dir.x() + dy * dir.y()), C = dx * dx + dy * dy - c.r * c.r;
    const double disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      for (double t : {(-B - sq) / (2.0 * A), (-B + sq) / (2.0 * A)}) {
        if (!(t > t_min && t < t_max)) continue;
        const Vec3 p = o + t * dir;
        if (p.z() < c.z0 || p.z() > c.z1) continue;
        Vec3 n(p.x() - c.c.x(), p.y() - c.c.y(), 0.0);
        n /= c.r;
        if (n.dot(dir) > 0.0) n = -n;
        hit.t = t_max = t;
        hit.p = p;
        hit.n = n;
        hit.u = std::atan2(n.y(), n.x()) * c.r;
        hit.v = p.z() - c.z0;
        hit.plane_id = -1;
        found = true;
        break;
      }
    }
  }
  if (c.cap_plane_id >= 0 && std::abs(dir.z()) > 1e-12) {
    const double t = (c.z1 - o.z()) / dir.z();
    const Vec3 p = o + t * dir;
    if (t > t_min && t < t_max && (p.head<2>() - c.c).squaredNorm() <= c.r * c.r) {
      hit.t = t;
      hit.p = p;
      hit.n = dir.z() < 0.0 ? Vec3::UnitZ() : Vec3(-Vec3::UnitZ());
      hit.u = p.x();
      hit.v = p.y();
      hit.plane_id = c.cap_plane_id;
      found = true;
    }
  }
  if (found) {
    hit.texture = c.texture;
    hit.mirror = false;
    hit.seed = c.seed;
  }
  return found;
}

std::optional<Hit> SceneGeometry::cast(const Vec3& o, const Vec3& dir, double t_min, double t_max) const {
  Hit best, h;
  bool any = false;
  for (std::size_t i = 0; i < rects_.size(); ++i)
    if (intersect_rect(rects_[i], o, dir, t_min, t_max, h)) {
      best = h;
      best.primitive = static_cast<int>(i);
      t_max = h.t;
      any = true;
    }
  for (std::size_t i = 0; i < cyls_.size(); ++i)
    if (intersect_cylinder(cyls_[i], o, dir, t_min, t_max, h)) {
      best = h;
      best.primitive = static_cast<int>(rects_.size() + i);
      t_max = h.t;
      any = true;
    }
  if (!any) return std::nullopt;
  return best;
}

}  // namespace pgdvio::sim
