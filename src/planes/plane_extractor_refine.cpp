// The pixel refinement of the plane extractor (Feng et al. 2014, Sec. III-D) and the final sums
// of each plane's points: blocks on a plane's border may hold pixels of the next surface, and the
// rejected blocks next to it pixels of this one; those blocks are re-decided pixel by pixel. Each
// re-decided block is done once, while its pixels are in cache: the planes that may claim it
// label its pixels, then its labelled pixels are summed per plane.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>

#include "pgdvio/planes/plane_extractor.hpp"

namespace pgdvio {
namespace {

/// What a plane needs to claim pixels: its fit, and the distance limit refine_dist_scale·√T_MSE(z).
struct ClaimParams {
  float nx, ny, nz, d;  ///< the plane n·p = d, in {C}
  float scale, sig, eps, lo, hi;
  int k;  ///< the plane's index
};

/// One row of a block: a pixel whose point is within the limit of the plane and nearer to it
/// than to the plane that labelled it so far takes its label. Branch-free, so that it vectorizes.
template <bool kSeparable>
void claim_row(int s, const float* __restrict z, const float* __restrict rx, const float* __restrict ry,
               const ClaimParams& c, int* __restrict l, float* __restrict best) {
  const float cy = kSeparable ? c.ny * ry[0] + c.nz : 0.0f;
  for (int x = 0; x < s; ++x) {
    const float zi = z[x], b0 = best[x];
    const int l0 = l[x];
    const float nr = kSeparable ? c.nx * rx[x] + cy : c.nx * rx[x] + c.ny * ry[x] + c.nz;  // n·ray
    const float e = std::abs(zi * nr - c.d);
    const float lim = std::min(c.scale * (c.sig * zi * zi + c.eps), b0);
    const bool take = (zi >= c.lo) & (zi <= c.hi) & (e < lim);
    l[x] = take ? c.k : l0;
    best[x] = take ? e : b0;
  }
}

/// Float sums q = p − o over the pixels of one block row labelled `k`, about a point o of the
/// block; another pixel enters with weight 0 (masked by bits, which vectorizes; its depth may be
/// NaN). acc: count, Σq (3), Σqqᵀ (6), Σz³, Σz⁴.
template <bool kSeparable>
void labelled_row_sums(int s, const float* __restrict z, const int* __restrict l, const float* __restrict rx,
                       const float* __restrict ry, int k, const Eigen::Vector3f& o, float* acc) {
  float n = 0, qx = 0, qy = 0, qz = 0, qxx = 0, qxy = 0, qxz = 0, qyy = 0, qyz = 0, qzz = 0, z3 = 0, z4 = 0;
  const float ox = o.x(), oy = o.y(), oz = o.z();
  for (int x = 0; x < s; ++x) {
    const std::int32_t mask = -static_cast<std::int32_t>(l[x] == k);
    const float m = std::bit_cast<float>(std::bit_cast<std::int32_t>(1.0f) & mask);
    const float zm = std::bit_cast<float>(std::bit_cast<std::int32_t>(z[x]) & mask);
    const float ryx = kSeparable ? ry[0] : ry[x];
    const float dx = rx[x] * zm - m * ox, dy = ryx * zm - m * oy, dz = zm - m * oz;
    n += m;
    qx += dx, qy += dy, qz += dz;
    qxx += dx * dx, qxy += dx * dy, qxz += dx * dz;
    qyy += dy * dy, qyz += dy * dz, qzz += dz * dz;
    const float zz = zm * zm;
    z3 += zz * zm, z4 += zz * zz;
  }
  const float v[12] = {n, qx, qy, qz, qxx, qxy, qxz, qyy, qyz, qzz, z3, z4};
  for (int i = 0; i < 12; ++i) acc[i] += v[i];
}

/// The double sums of p = o + q from the float sums of q (Σp = Σq + N·o,
/// Σppᵀ = Σqqᵀ + Σq·oᵀ + o·Σqᵀ + N·o·oᵀ).
PlaneSums uncentred(const float* q, const Eigen::Vector3f& of) {
  PlaneSums a;
  const double n = q[0], ox = of.x(), oy = of.y(), oz = of.z();
  a.n = n;
  a.sx = q[1] + n * ox, a.sy = q[2] + n * oy, a.sz = q[3] + n * oz;
  a.sxx = q[4] + 2.0 * q[1] * ox + n * ox * ox;
  a.sxy = q[5] + q[1] * oy + q[2] * ox + n * ox * oy;
  a.sxz = q[6] + q[1] * oz + q[3] * ox + n * ox * oz;
  a.syy = q[7] + 2.0 * q[2] * oy + n * oy * oy;
  a.syz = q[8] + q[2] * oz + q[3] * oy + n * oy * oz;
  a.szz = q[9] + 2.0 * q[3] * oz + n * oz * oz;
  a.szzz = q[10], a.szzzz = q[11];
  return a;
}

template <class F>
void for_neighbours(int b, int bw, int bh, bool diagonal, F&& f) {
  const int bx = b % bw, by = b / bw;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx == 0 && dy == 0) || (!diagonal && dx != 0 && dy != 0)) continue;
      const int x = bx + dx, y = by + dy;
      if (x >= 0 && y >= 0 && x < bw && y < bh) f(y * bw + x);
    }
}

}  // namespace

void PlaneExtractor::mark_border_blocks() {
  // 1: a plane's block with a 4-neighbour outside it; 2: an unlabelled block 8-adjacent to one.
  const int nb = bw_ * bh_;
  std::fill(block_redo_.begin(), block_redo_.end(), 0);
  for (int b = 0; b < nb; ++b) {
    const int k = block_label_[b];
    if (k >= 0)
      for_neighbours(b, bw_, bh_, false, [&](int j) { if (block_label_[j] != k) block_redo_[b] = 1; });
  }
  for (int b = 0; b < nb; ++b)
    if (block_redo_[b] == 1)
      for_neighbours(b, bw_, bh_, true, [&](int j) { if (block_label_[j] < 0) block_redo_[j] = 2; });
}

void PlaneExtractor::block_candidates(int b, std::vector<int>& out) const {
  // The planes that may claim pixels of re-decided block b: those with a border block at b or
  // 8-adjacent to it. Ascending, so that a pixel equally near two planes goes to the first.
  out.clear();
  const auto add = [&](int j) {
    if (block_redo_[j] == 1 && !std::count(out.begin(), out.end(), block_label_[j])) out.push_back(block_label_[j]);
  };
  add(b);
  for_neighbours(b, bw_, bh_, true, add);
  std::sort(out.begin(), out.end());
}

void PlaneExtractor::redecide_block(const cv::Mat& depth, int b, const std::vector<int>& cand,
                                    const std::vector<PlaneFit>& fits, std::vector<PlaneSums>& sums) {
  const int s = opt_.block_size, h = cam_.height;
  const int x0 = (b % bw_) * s, y0 = (b / bw_) * s;
  block_dist_.assign(static_cast<std::size_t>(s) * s, std::numeric_limits<float>::infinity());
  for (int y = y0; y < y0 + s; ++y) std::fill_n(labels_.ptr<int>(y) + x0, s, -1);
  // Each candidate claims the pixels near it; a pixel near two goes to the nearer one.
  for (int k : cand) {
    const PlaneFit& f = fits[k];
    const ClaimParams c{static_cast<float>(f.normal.x()), static_cast<float>(f.normal.y()),
                        static_cast<float>(f.normal.z()), static_cast<float>(f.d),
                        static_cast<float>(opt_.refine_dist_scale), static_cast<float>(opt_.mse_sigma),
                        static_cast<float>(opt_.mse_eps), static_cast<float>(opt_.min_depth),
                        static_cast<float>(opt_.max_depth), k};
    for (int y = y0; y < y0 + s; ++y) {
      const float* z = depth.ptr<float>(y) + x0;
      int* l = labels_.ptr<int>(y) + x0;
      float* bd = block_dist_.data() + static_cast<std::size_t>(y - y0) * s;
      if (rays_.separable())
        claim_row<true>(s, z, rays_.row_x(y) + x0, rays_.row_y(y), c, l, bd);
      else
        claim_row<false>(s, z, rays_.row_x(y) + x0, rays_.row_y(y) + x0, c, l, bd);
    }
  }
  // Per candidate: its first and last pixel in each row (hull candidates, see fill_hulls()) and
  // the sums of its pixels, about the block's own mean point.
  const Eigen::Vector3f o = (block_sums_[b].sums.n > 0 ? block_sums_[b].sums.mean() : Eigen::Vector3d::Zero()).cast<float>();
  for (int k : cand) {
    float acc[12] = {};
    bool any = false;
    for (int y = y0; y < y0 + s; ++y) {
      const int* l = labels_.ptr<int>(y) + x0;
      int first = 0, last = s - 1;
      while (first < s && l[first] != k) ++first;
      if (first == s) continue;
      while (l[last] != k) --last;
      const std::size_t i = static_cast<std::size_t>(k) * h + y;
      row_min_[i] = std::min(row_min_[i], x0 + first);
      row_max_[i] = std::max(row_max_[i], x0 + last);
      any = true;
      const float* z = depth.ptr<float>(y) + x0;
      if (rays_.separable())
        labelled_row_sums<true>(s, z, l, rays_.row_x(y) + x0, rays_.row_y(y), k, o, acc);
      else
        labelled_row_sums<false>(s, z, l, rays_.row_x(y) + x0, rays_.row_y(y) + x0, k, o, acc);
    }
    if (any) sums[k] += uncentred(acc, o);
  }
}

std::vector<PlaneSums> PlaneExtractor::refine_and_sum(const cv::Mat& depth, const std::vector<int>& clusters) {
  const std::size_t nc = clusters.size();
  std::vector<PlaneSums> sums(nc);
  row_min_.assign(nc * cam_.height, cam_.width);  // see fill_hulls()
  row_max_.assign(nc * cam_.height, -1);
  if (!opt_.refine) {
    std::fill(block_redo_.begin(), block_redo_.end(), 0);
    for (std::size_t k = 0; k < nc; ++k) sums[k] = nodes_[clusters[k]].sums;
    return sums;
  }
  mark_border_blocks();
  std::vector<PlaneFit> fits(nc);
  for (std::size_t k = 0; k < nc; ++k) fits[k] = fit_plane(nodes_[clusters[k]].sums);
  std::vector<int> cand;
  for (int b = 0; b < bw_ * bh_; ++b) {
    const int k = block_label_[b];
    if (!block_redo_[b]) {
      if (k >= 0) sums[k] += blocks_[b].sums;  // interior block: all its pixels stay
      continue;
    }
    block_candidates(b, cand);
    redecide_block(depth, b, cand, fits, sums);
  }
  return sums;
}

}  // namespace pgdvio
