#include "pgdvio/io/plane_map_io.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "pgdvio/core/error.hpp"

namespace pgdvio {

namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream f(file);
  f << text;
  f.close();
  if (!f) throw InputError(file.string(), 0, "cannot write the plane map");
}

}  // namespace

void write_plane_map_json(const std::filesystem::path& file, const std::vector<MapPlane>& planes) {
  nlohmann::json list = nlohmann::json::array();
  for (const MapPlane& p : planes) {
    nlohmann::json outline = nlohmann::json::array();
    for (const Eigen::Vector3d& x : p.outline) outline.push_back(vec(x));
    const Eigen::Vector3d sigma = p.cov_Pi.diagonal().cwiseMax(0.0).cwiseSqrt();
    nlohmann::json entry = {{"id", p.id},
                            {"n", vec(p.n)},
                            {"d", p.d},
                            {"Pi", vec(p.n * p.d)},
                            {"sigma_Pi", vec(sigma)},
                            {"area", p.area},
                            {"observations", p.observations},
                            {"normal_spread_deg", p.normal_spread_deg},
                            {"in_state", p.in_state},
                            {"outline", outline}};
    if (p.merged_into >= 0) entry["merged_into"] = p.merged_into;  // only planes that were merged
    list.push_back(std::move(entry));
  }
  write_text(file, nlohmann::json{{"frame", "G"}, {"planes", list}}.dump(2) + "\n");
}

void write_plane_map_ply(const std::filesystem::path& file, const std::vector<MapPlane>& planes) {
  std::size_t vertices = 0, faces = 0;
  for (const MapPlane& p : planes)
    if (p.outline.size() >= 3) {
      vertices += p.outline.size();
      ++faces;
    }
  std::string out = fmt::format(
      "ply\nformat ascii 1.0\ncomment pgdvio plane map, frame G, metres\nelement vertex {}\n"
      "property double x\nproperty double y\nproperty double z\nelement face {}\n"
      "property list uchar int vertex_indices\nproperty int plane_id\nend_header\n",
      vertices, faces);
  for (const MapPlane& p : planes)
    if (p.outline.size() >= 3)
      for (const Eigen::Vector3d& x : p.outline) out += fmt::format("{} {} {}\n", x.x(), x.y(), x.z());
  std::size_t first = 0;
  for (const MapPlane& p : planes) {
    if (p.outline.size() < 3) continue;
    const std::size_t k = std::min<std::size_t>(p.outline.size(), 255);  // a uchar count
    out += fmt::format("{}", k);
    for (std::size_t i = 0; i < k; ++i) out += fmt::format(" {}", first + i);
    out += fmt::format(" {}\n", p.id);
    first += p.outline.size();
  }
  write_text(file, out);
}

}  // namespace pgdvio
