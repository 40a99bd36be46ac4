#pragma once
// The scene as renderable primitives in {G}: rectangles (walls, floor, ceiling, box faces) and
// vertical cylinders, with the list of planar surfaces written to planes_gt.json.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pgdvio/sim/scene.hpp"

namespace pgdvio::sim {

/// Planar rectangle {o + u·eu + v·ev : u ∈ [0, lu], v ∈ [0, lv]}; rendered from both sides.
struct Rect {
  Eigen::Vector3d o, eu, ev, n;  ///< corner, unit edge directions, unit normal eu × ev
  double lu = 0.0, lv = 0.0;     ///< edge lengths, m
  int plane_id = -1;             ///< index into SceneGeometry::planes()
  Texture texture = Texture::kPlain;
  bool mirror = false;
  std::uint32_t seed = 0;        ///< per-surface texture variation
};

/// Vertical cylinder with axis through c, from z0 to z1; its top cap is a plane.
struct Cyl {
  Eigen::Vector2d c;
  double r = 0.0, z0 = 0.0, z1 = 0.0;
  int cap_plane_id = -1;
  Texture texture = Texture::kNoise;
  std::uint32_t seed = 0;
};

/// A planar surface: n·x = d in {G} (d >= 0, closest point Π = n·d), and its boundary polygon.
struct PlaneGt {
  int id = 0;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  std::vector<Eigen::Vector3d> polygon;  ///< corners in {G}, in order
  std::string kind;                      ///< floor, ceiling, wall, box, cylinder_cap
  int source = -1;                       ///< index into the scene's walls/boxes/cylinders
};

/// What a ray hits first.
struct Hit {
  double t = 0.0;          ///< ray parameter: point = origin + t·dir
  Eigen::Vector3d p, n;    ///< point and unit surface normal facing the ray, {G}
  double u = 0.0, v = 0.0; ///< surface coordinates for texturing, m
  int plane_id = -1;       ///< -1 on a cylinder's curved side
  int primitive = -1;      ///< rect index, or rects().size() + cylinder index
  Texture texture = Texture::kPlain;
  bool mirror = false;
  std::uint32_t seed = 0;
};

class SceneGeometry {
 public:
  /// Builds the primitives of `scene` in {G} = scene frame − origin_shift.
  SceneGeometry(const Scene& scene, const Eigen::Vector3d& origin_shift);

  const std::vector<Rect>& rects() const { return rects_; }
  const std::vector<Cyl>& cylinders() const { return cyls_; }
  const std::vector<PlaneGt>& planes() const { return planes_; }
  double floor_z() const { return floor_z_; }      ///< floor height in {G}, m
  double ceiling_z() const { return ceiling_z_; }  ///< ceiling height in {G}, m

  /// Scene boxes with a `motion:` (dynamic objects) exist.
  bool has_movers() const { return !movers_.empty(); }
  /// Places the moving boxes where they are t seconds after the sequence's start (their faces
  /// carry plane_id −1: no map surface).
  void place_movers(double t);

  /// First intersection with t in (t_min, t_max) over all primitives (no acceleration).
  std::optional<Hit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                          double t_min = 1e-6, double t_max = 1e30) const;

 private:
  void add_rect(Rect r, const std::string& kind, int source);
  /// The faces [first, last) of a moving box and their corners at its placement.
  struct Mover {
    std::size_t first = 0, last = 0;
    Box box;
    std::vector<Eigen::Vector3d> origins;
  };
  std::vector<Mover> movers_;
  std::vector<Rect> rects_;
  std::vector<Cyl> cyls_;
  std::vector<PlaneGt> planes_;
  double floor_z_ = 0.0, ceiling_z_ = 0.0;
};

/// Ray-rectangle intersection; fills t, p, u, v when the ray hits inside the rectangle.
bool intersect_rect(const Rect& r, const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double t_min,
                    double t_max, Hit& hit);
/// Ray-cylinder intersection (curved side and top cap).
bool intersect_cylinder(const Cyl& c, const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double t_min,
                        double t_max, Hit& hit);

}  // namespace pgdvio::sim
