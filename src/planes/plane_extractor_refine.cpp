// The pixel refinement of the plane extractor (Feng et al. 2014, Sec. III-D) and the final sums
// of each plane's points: blocks on a plane's border may hold pixels of the next surface, and the
// rejected blocks next to it pixels of this one; those blocks are re-decided pixel by pixel. Each
// re-decided block is done once, while its pixels are in cache: the planes that may claim it
// label its pixels, then its labelled pixels are summed per plane.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "pgdvio/planes/plane_extractor.hpp"

namespace pgdvio {
namespace {

/// A re-decided block's pixels are gathered once into contiguous arrays, row after row, padded
/// with pixels without depth to a multiple of kPad, so that each pass over them is one loop.
constexpr int kPad = 8;

/// One image row of a re-decided block into the gathered arrays: the point p = ray·z of each of
/// its `s` pixels, 0 for a pixel without depth in [lo, hi] (NaN included). A plain loop over the
/// row (not std::copy_n, which calls memmove for a runtime length of a few floats).
[[gnu::always_inline]] inline void gather_row(int s, const float* __restrict z, const float* __restrict rx, const float* __restrict ry,
                bool separable, float lo, float hi, float* __restrict px, float* __restrict py,
                float* __restrict pz) {
  const float ry0 = ry[0];
  for (int i = 0; i < s; ++i) {
    const float zi = z[i];
    const float zv = (zi >= lo) & (zi <= hi) ? zi : 0.0f;
    px[i] = rx[i] * zv, py[i] = (separable ? ry0 : ry[i]) * zv, pz[i] = zv;
  }
}

/// What a plane needs to claim pixels: its fit, and the distance limit refine_dist_scale·√T_MSE(z).
struct ClaimParams {
  float nx, ny, nz, d;  ///< the plane n·p = d, in {C}
  float scale, sig, eps;
  int k;  ///< the plane's index
};

/// A pixel with depth, within the limit of the plane and nearer to it than to the plane that
/// labelled it so far takes its label. Branch-free, so that it vectorizes.
[[gnu::always_inline]] inline void claim(int n, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
           const ClaimParams& c, std::int32_t* __restrict l, float* __restrict best) {
  const float nx = c.nx, ny = c.ny, nz = c.nz, d = c.d, scale = c.scale, sig = c.sig, eps = c.eps;
  const std::int32_t k = c.k;  // in registers: the loop's stores cannot change them
  for (int i = 0; i < n; ++i) {
    const float z = pz[i], b0 = best[i];
    const std::int32_t l0 = l[i];
    const float e = std::abs(nx * px[i] + ny * py[i] + nz * z - d);
    const float lim = std::min(scale * (sig * z * z + eps), b0);
    const bool take = (z > 0.0f) & (e < lim);
    l[i] = take ? k : l0;
    best[i] = take ? e : b0;
  }
}

/// A re-decided block: its depth and rays, first pixel and side, the depth range.
struct BlockPixels {
  const cv::Mat* depth;
  const RayTable* rays;
  int x0, y0, s;
  float lo, hi;
};

/// The block's points, once for all candidates (the padding of n pixels to np is points without
/// depth), then each candidate claims the pixels near it; a pixel near two goes to the nearer
/// one. Element by element only, so that the AVX2 copy below gives the same points, labels and
/// distances to the bit (no sums: those keep the baseline's lanes, labelled_sums()).
#define PGDVIO_GATHER_AND_CLAIM_PARAMS                                                                      \
  const BlockPixels &b, int n, int np, const ClaimParams *claims, int nclaims, float *__restrict px,         \
      float *__restrict py, float *__restrict pz, std::int32_t *__restrict lab, float *__restrict dist
[[gnu::always_inline]] inline void gather_and_claim_any(PGDVIO_GATHER_AND_CLAIM_PARAMS) {
  const bool sep = b.rays->separable();
  for (int y = b.y0; y < b.y0 + b.s; ++y) {
    const int i0 = (y - b.y0) * b.s;
    gather_row(b.s, b.depth->ptr<float>(y) + b.x0, b.rays->row_x(y) + b.x0, b.rays->row_y(y) + (sep ? 0 : b.x0), sep,
               b.lo, b.hi, px + i0, py + i0, pz + i0);
  }
  for (int i = n; i < np; ++i) px[i] = py[i] = pz[i] = 0.0f;
  for (int i = 0; i < np; ++i) lab[i] = -1, dist[i] = std::numeric_limits<float>::infinity();
  for (int c = 0; c < nclaims; ++c) claim(np, px, py, pz, claims[c], lab, dist);
}

[[gnu::noinline]] void gather_and_claim_baseline(PGDVIO_GATHER_AND_CLAIM_PARAMS) {
  gather_and_claim_any(b, n, np, claims, nclaims, px, py, pz, lab, dist);
}

#if defined(__x86_64__)
[[gnu::noinline, gnu::target("avx2")]] void gather_and_claim_avx2(PGDVIO_GATHER_AND_CLAIM_PARAMS) {
  gather_and_claim_any(b, n, np, claims, nclaims, px, py, pz, lab, dist);
}
#endif
#undef PGDVIO_GATHER_AND_CLAIM_PARAMS

/// Float sums of q = p − o over the block's pixels labelled `k`, about a point o of the block;
/// another pixel enters with weight 0 (its point is 0, never NaN). One loop over the whole
/// block, so that its SIMD lanes are reduced once. acc: count, Σq (3), Σqqᵀ (6), Σz³, Σz⁴.
void labelled_sums(int n, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                   const std::int32_t* __restrict l, std::int32_t k, const Eigen::Vector3f& o, float* acc) {
  float c = 0, qx = 0, qy = 0, qz = 0, qxx = 0, qxy = 0, qxz = 0, qyy = 0, qyz = 0, qzz = 0, z3 = 0, z4 = 0;
  const float ox = o.x(), oy = o.y(), oz = o.z();
  for (int i = 0; i < n; ++i) {
    const float m = l[i] == k ? 1.0f : 0.0f;
    const float dx = m * (px[i] - ox), dy = m * (py[i] - oy), dz = m * (pz[i] - oz), zm = m * pz[i];
    c += m;
    qx += dx, qy += dy, qz += dz;
    qxx += dx * dx, qxy += dx * dy, qxz += dx * dz;
    qyy += dy * dy, qyz += dy * dz, qzz += dz * dz;
    const float zz = zm * zm;
    z3 += zz * zm, z4 += zz * zz;
  }
  const float v[12] = {c, qx, qy, qz, qxx, qxy, qxz, qyy, qyz, qzz, z3, z4};
  for (int i = 0; i < 12; ++i) acc[i] = v[i];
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

}  // namespace

void PlaneExtractor::mark_border_blocks() {
  // 1: a plane's block with a 4-neighbour outside it; 2: an unlabelled block 8-adjacent to one.
  std::fill(block_redo_.begin(), block_redo_.end(), 0);
  for (int by = 0; by < bh_; ++by)
    for (int bx = 0; bx < bw_; ++bx) {
      const int b = by * bw_ + bx, k = block_label_[b];
      if (k < 0) continue;
      if ((bx > 0 && block_label_[b - 1] != k) || (bx + 1 < bw_ && block_label_[b + 1] != k) ||
          (by > 0 && block_label_[b - bw_] != k) || (by + 1 < bh_ && block_label_[b + bw_] != k))
        block_redo_[b] = 1;
    }
  for (int by = 0; by < bh_; ++by)
    for (int bx = 0; bx < bw_; ++bx) {
      if (block_redo_[by * bw_ + bx] != 1) continue;
      for (int y = std::max(by - 1, 0); y <= std::min(by + 1, bh_ - 1); ++y)
        for (int x = std::max(bx - 1, 0); x <= std::min(bx + 1, bw_ - 1); ++x)
          if (block_label_[y * bw_ + x] < 0) block_redo_[y * bw_ + x] = 2;
    }
}

void PlaneExtractor::block_candidates(int b, std::vector<int>& out) const {
  // The planes that may claim pixels of re-decided block b: those with a border block at b or
  // 8-adjacent to it. Ascending, so that a pixel equally near two planes goes to the first.
  out.clear();
  const int bx = b % bw_, by = b / bw_;
  for (int y = std::max(by - 1, 0); y <= std::min(by + 1, bh_ - 1); ++y)
    for (int x = std::max(bx - 1, 0); x <= std::min(bx + 1, bw_ - 1); ++x) {
      const int j = y * bw_ + x;
      if (block_redo_[j] != 1) continue;
      const int k = block_label_[j];
      auto it = out.begin();  // insert k in order, once
      while (it != out.end() && *it < k) ++it;
      if (it == out.end() || *it != k) out.insert(it, k);
    }
}

void PlaneExtractor::redecide_block(const cv::Mat& depth, int b, const std::vector<int>& cand,
                                    const std::vector<PlaneFit>& fits, std::vector<PlaneSums>& sums) {
  const int s = opt_.block_size, h = cam_.height, n = s * s;
  const int np = (n + kPad - 1) / kPad * kPad;
  const int x0 = (b % bw_) * s, y0 = (b / bw_) * s;
  if (block_sums_[b].sums.n == 0) {  // no pixel with depth: none to claim
    if (keep_labels_)
      for (int y = y0; y < y0 + s; ++y) std::fill_n(labels_.ptr<int>(y) + x0, s, -1);
    return;
  }
  ref_px_.resize(np), ref_py_.resize(np), ref_pz_.resize(np), ref_label_.resize(np), block_dist_.resize(np);
  float* __restrict px = ref_px_.data();
  float* __restrict py = ref_py_.data();
  float* __restrict pz = ref_pz_.data();
  std::int32_t* __restrict lab = ref_label_.data();
  ClaimParams claims[9];  // a block and its 8 neighbours hold at most 9 planes (block_candidates())
  int nclaims = 0;
  for (int k : cand) {
    const PlaneFit& f = fits[k];
    claims[nclaims++] = ClaimParams{static_cast<float>(f.normal.x()), static_cast<float>(f.normal.y()),
                       static_cast<float>(f.normal.z()), static_cast<float>(f.d),
                       static_cast<float>(opt_.refine_dist_scale), static_cast<float>(opt_.mse_sigma),
                       static_cast<float>(opt_.mse_eps), k};
  }
  const BlockPixels pixels{&depth, &rays_, x0, y0, s, static_cast<float>(opt_.min_depth),
                           static_cast<float>(opt_.max_depth)};
#if defined(__x86_64__)
  if (avx2_ && cpu_has_avx2())
    gather_and_claim_avx2(pixels, n, np, claims, nclaims, px, py, pz, lab, block_dist_.data());
  else
#endif
    gather_and_claim_baseline(pixels, n, np, claims, nclaims, px, py, pz, lab, block_dist_.data());
  // The labels into the image (when asked for); per candidate its first and last pixel in each
  // row (hull candidates, see fill_hulls()).
  for (int y = y0; y < y0 + s; ++y) {
    const std::int32_t* l = lab + (y - y0) * s;
    if (keep_labels_) std::copy_n(l, s, labels_.ptr<int>(y) + x0);
    for (int k : cand) {
      int first = 0, last = s - 1;
      while (first < s && l[first] != k) ++first;
      if (first == s) continue;
      while (l[last] != k) --last;
      const std::size_t i = static_cast<std::size_t>(k) * h + y;
      row_min_[i] = std::min(row_min_[i], x0 + first);
      row_max_[i] = std::max(row_max_[i], x0 + last);
    }
  }
  // The sums of each candidate's pixels, about the block's own mean point.
  const Eigen::Vector3f o = (block_sums_[b].sums.n > 0 ? block_sums_[b].sums.mean() : Eigen::Vector3d::Zero()).cast<float>();
  for (int k : cand) {
    float acc[12];
    labelled_sums(np, px, py, pz, lab, k, o, acc);
    if (acc[0] > 0.0f) sums[k] += uncentred(acc, o);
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
      if (k >= 0) sums[k] += block_sums_[b].sums;  // interior block: all its pixels stay
      continue;
    }
    block_candidates(b, cand);
    redecide_block(depth, b, cand, fits, sums);
  }
  return sums;
}

}  // namespace pgdvio
