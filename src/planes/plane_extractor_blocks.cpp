#include "pgdvio/planes/plane_extractor_blocks.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstring>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {
namespace {

/// The float sums a column keeps, about its block's point o (q = p − o): count, Σq (3), Σqqᵀ (6),
/// and Σz³, Σz⁴ of the depth itself (for the area and the tolerance, no cancellation there).
enum Sum { kN, kQx, kQy, kQz, kQxx, kQxy, kQxz, kQyy, kQyz, kQzz, kZ3, kZ4, kSums };

/// 4 and 8 floats / lane masks (GCC/Clang vector extensions: SSE2 on baseline x86-64, two of
/// them for 8 lanes, or one AVX2 register in the AVX2 clone of sweep_columns(); NEON on ARM).
using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));
using F8 = float __attribute__((vector_size(32)));
using I8 = std::int32_t __attribute__((vector_size(32)));

template <class F>
F load(const float* p) {
  F v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class F>
void store(float* p, F v) { std::memcpy(p, &v, sizeof v); }
inline float masked(int ok, float a) { return ok ? a : 0.0f; }
inline F4 masked(I4 ok, F4 a) { return reinterpret_cast<F4>(reinterpret_cast<I4>(a) & ok); }
inline F8 masked(I8 ok, F8 a) { return reinterpret_cast<F8>(reinterpret_cast<I8>(a) & ok); }
/// The lane mask type of a float vector type.
template <class F> struct MaskOf;
template <> struct MaskOf<F4> { using type = I4; };
template <> struct MaskOf<F8> { using type = I8; };
inline int lane_mask(int m) { return m; }  // scalar inner flag: all ones or 0
template <class I>
I lane_mask(const int* m) { I v; std::memcpy(&v, m, sizeof v); return v; }
/// |a| > t, lane by lane (the step test of depth_step(): a > t or −a > t, false for NaN).
inline bool exceeds(float a, float t) { return std::abs(a) > t; }
inline I4 exceeds(F4 a, F4 t) { return reinterpret_cast<F4>(reinterpret_cast<I4>(a) & 0x7fffffff) > t; }
inline I8 exceeds(F8 a, F8 t) { return reinterpret_cast<F8>(reinterpret_cast<I8>(a) & 0x7fffffff) > t; }
/// z shifted right by one lane, lane 0 repeated: the left neighbours of a row's first columns.
inline F4 shift_in_first(F4 z) { return __builtin_shuffle(z, I4{0, 0, 1, 2}); }
inline F8 shift_in_first(F8 z) { return __builtin_shuffle(z, I8{0, 0, 1, 2, 3, 4, 5, 6}); }

/// The column sums of one block row over `sizeof(F)/4` adjacent columns from `x`: each of the
/// block row's s pixels of a column back-projected along its ray, q = p − o, and the products,
/// accumulated in registers (a missing pixel enters with weight 0, branch-free); and whether a
/// depth step to the left neighbour (inside the block) or the upper one (inside the block row)
/// lies in the column. F is F8 or F4 for 8 or 4 columns at once, float for the remainder of the
/// row; each column's sums are the same whatever the width (a lane is one column, the same
/// operations in the same order).
template <class F, bool kSeparable>
[[gnu::always_inline]] inline void sum_columns(const cv::Mat& depth, const RayTable& rays, const BlockSweepParams& p, int x, int y0,
                 const float* origin, int w, const int* inner, float* col, int* step) {
  constexpr int kLanes = sizeof(F) / sizeof(float);
  const float lo = p.min_depth, hi = p.max_depth;
  const F l = F{} + lo, u = F{} + hi, one = F{} + 1.0f;
  const F ox = load<F>(origin + x), oy = load<F>(origin + w + x), oz = load<F>(origin + 2 * w + x);
  const auto in = [&] {
    if constexpr (kLanes == 1) return lane_mask(inner[x]); else return lane_mask<typename MaskOf<F>::type>(inner + x);
  }();
  F acc[kSums] = {};
  F zu = load<F>(depth.ptr<float>(y0) + x);  // the block row's first row: its own upper neighbour
  auto ok_u = (zu >= l) & (zu <= u);          // ... with depth (false for NaN)
  decltype(ok_u) st{};
  for (int y = y0; y < y0 + p.block; ++y) {
    const float* row = depth.ptr<float>(y);
    const F z = load<F>(row + x);
    F zl;  // the left neighbours; column 0 is a block's first column, whose left is not tested
    if constexpr (kLanes == 1)
      zl = x > 0 ? row[x - 1] : z;
    else
      zl = x > 0 ? load<F>(row + x - 1) : shift_in_first(z);
    // depth_step() to the left and the upper neighbour, written out: the range test of a pixel
    // is done once (the upper row's is kept from the row before), and the two signs of the step
    // are one test of its magnitude.
    const auto ok = (z >= l) & (z <= u);  // false for NaN
    const F tol = p.jump_ratio * z;
    st |= (in & ok & ((zl >= l) & (zl <= u)) & exceeds(z - zl, tol)) | (ok & ok_u & exceeds(z - zu, tol));
    zu = z, ok_u = ok;
    const F m = masked(ok, one), zm = masked(ok, z);
    const F rx = load<F>(rays.row_x(y) + x);
    const F ry = kSeparable ? F{} + rays.row_y(y)[0] : load<F>(rays.row_y(y) + x);
    const F dx = rx * zm - m * ox, dy = ry * zm - m * oy, dz = zm - m * oz;
    acc[kN] += m;
    acc[kQx] += dx, acc[kQy] += dy, acc[kQz] += dz;
    acc[kQxx] += dx * dx, acc[kQxy] += dx * dy, acc[kQxz] += dx * dz;
    acc[kQyy] += dy * dy, acc[kQyz] += dy * dz, acc[kQzz] += dz * dz;
    const F zz = zm * zm;
    acc[kZ3] += zz * zm, acc[kZ4] += zz * zz;
  }
  for (int k = 0; k < kSums; ++k) store(col + static_cast<std::size_t>(k) * w + x, acc[k]);
  if constexpr (kLanes == 1)
    step[x] = st != 0;
  else
    for (int i = 0; i < kLanes; ++i) step[x + i] = st[i] != 0;
}

/// sum_columns() over the columns [0, w) of one block row, 8 at a time, then 4, then 1. Compiled
/// twice: for baseline x86-64 (8 lanes in two SSE registers) and for AVX2 (one register), the
/// latter chosen at run time where the CPU has it. AVX2 brings no fused multiply-add (that is
/// FMA, not enabled), so both compute every column's sums to the same bits (a test compares).
template <bool kSeparable>
[[gnu::always_inline]] inline void sweep_columns_any(const cv::Mat& depth, const RayTable& rays,
                                                     const BlockSweepParams& p, int y0, const float* origin, int w,
                                                     const int* inner, float* col, int* step, int max_lanes) {
  int x = 0;
  if (max_lanes >= 8)
    for (; x + 8 <= w; x += 8) sum_columns<F8, kSeparable>(depth, rays, p, x, y0, origin, w, inner, col, step);
  if (max_lanes >= 4)
    for (; x + 4 <= w; x += 4) sum_columns<F4, kSeparable>(depth, rays, p, x, y0, origin, w, inner, col, step);
  for (; x < w; ++x) sum_columns<float, kSeparable>(depth, rays, p, x, y0, origin, w, inner, col, step);
}

template <bool kSeparable>
[[gnu::noinline]] void sweep_columns_baseline(const cv::Mat& depth, const RayTable& rays, const BlockSweepParams& p,
                                              int y0, const float* origin, int w, const int* inner, float* col,
                                              int* step, int max_lanes) {
  sweep_columns_any<kSeparable>(depth, rays, p, y0, origin, w, inner, col, step, max_lanes);
}

#if defined(__x86_64__)
template <bool kSeparable>
[[gnu::noinline, gnu::target("avx2")]] void sweep_columns_avx2(const cv::Mat& depth, const RayTable& rays,
                                                               const BlockSweepParams& p, int y0,
                                                               const float* origin, int w, const int* inner,
                                                               float* col, int* step, int max_lanes) {
  sweep_columns_any<kSeparable>(depth, rays, p, y0, origin, w, inner, col, step, max_lanes);
}
#endif

}  // namespace

bool cpu_has_avx2() {
#if defined(__x86_64__)
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
#else
  return false;
#endif
}

RayTable::RayTable(const CameraModel& cam) : w_(cam.width), h_(cam.height), separable_(!cam.has_distortion()) {
  PGDVIO_ASSERT(w_ > 0 && h_ > 0 && cam.fx > 0.0 && cam.fy > 0.0);
  if (separable_) {  // pinhole: x = (u − cx)/fx, y = (v − cy)/fy
    x_.resize(w_);
    y_.resize(h_);
    for (int u = 0; u < w_; ++u) x_[u] = static_cast<float>((u - cam.cx) / cam.fx);
    for (int v = 0; v < h_; ++v) y_[v] = static_cast<float>((v - cam.cy) / cam.fy);
    return;
  }
  x_.resize(static_cast<std::size_t>(w_) * h_);
  y_.resize(x_.size());
  for (int v = 0; v < h_; ++v)
    for (int u = 0; u < w_; ++u) {
      const Eigen::Vector2d r = cam.undistort(Eigen::Vector2d(u, v));
      x_[static_cast<std::size_t>(v) * w_ + u] = static_cast<float>(r.x());
      y_[static_cast<std::size_t>(v) * w_ + u] = static_cast<float>(r.y());
    }
}

bool depth_step_on_slope(const float* z, std::ptrdiff_t stride, int s, float lo, float hi, float ratio,
                         float slope_scale, float sigma_const, float sigma_quad, std::vector<float>& scratch) {
  const std::size_t cap = static_cast<std::size_t>(s) * s;
  scratch.resize(3 * cap);
  float* w = scratch.data();  // inverse depth per pixel, 0 = missing
  float* gl = w + cap;        // steps of w to the left neighbour
  float* gu = gl + cap;       // ... and to the upper one
  double zsum = 0.0;
  int nz = 0, nl = 0, nu = 0;
  for (int y = 0; y < s; ++y) {
    const float* row = z + y * stride;
    for (int x = 0; x < s; ++x) {
      const float zi = row[x];
      const bool ok = zi >= lo && zi <= hi;  // false for NaN
      w[y * s + x] = ok ? 1.0f / zi : 0.0f;
      if (ok) zsum += zi, ++nz;
    }
  }
  float l_min = 0, l_max = 0, u_min = 0, u_max = 0;
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) {
      const int i = y * s + x;
      if (w[i] == 0.0f) continue;
      if (x > 0 && w[i - 1] != 0.0f) {
        const float g = w[i] - w[i - 1];
        l_min = nl ? std::min(l_min, g) : g, l_max = nl ? std::max(l_max, g) : g, gl[nl++] = g;
      }
      if (y > 0 && w[i - s] != 0.0f) {
        const float g = w[i] - w[i - s];
        u_min = nu ? std::min(u_min, g) : g, u_max = nu ? std::max(u_max, g) : g, gu[nu++] = g;
      }
    }
  if (nl < 4 || nu < 4) return true;
  std::nth_element(gl, gl + nl / 2, gl + nl);
  std::nth_element(gu, gu + nu / 2, gu + nu);
  const float g_l = gl[nl / 2], g_u = gu[nu / 2];
  const double zm = zsum / nz;
  const double sigma_w = (sigma_const + sigma_quad * zm * zm) / (zm * zm);
  const float tol = static_cast<float>(ratio / zm + 4.0 * std::sqrt(2.0) * sigma_w) +
                    slope_scale * (std::abs(g_l) + std::abs(g_u));
  return l_max - g_l > tol || g_l - l_min > tol || u_max - g_u > tol || g_u - u_min > tol;
}

void BlockSweep::run(const cv::Mat& depth, const RayTable& rays, const BlockSweepParams& p,
                     std::vector<BlockSums>& out) {
  PGDVIO_ASSERT(p.block >= 2);
  PGDVIO_ASSERT(depth.type() == CV_32FC1 && depth.cols == rays.width() && depth.rows == rays.height());
  const int bw = depth.cols / p.block, bh = depth.rows / p.block, w = bw * p.block;
  out.resize(static_cast<std::size_t>(bw) * bh);
  col_.resize(static_cast<std::size_t>(kSums) * w);
  origin_.resize(3 * static_cast<std::size_t>(w));
  step_.resize(w);
  inner_.resize(w);
  for (int x = 0; x < w; ++x) inner_[x] = x % p.block != 0 ? -1 : 0;
  for (int by = 0; by < bh; ++by) block_row(depth, rays, p, by, out.data() + static_cast<std::size_t>(by) * bw);
}

void BlockSweep::block_row(const cv::Mat& depth, const RayTable& rays, const BlockSweepParams& p, int by,
                           BlockSums* out) {
  const int s = p.block, bw = depth.cols / s, w = bw * s, y0 = by * s;
  const float lo = p.min_depth, hi = p.max_depth;
  float* ox = origin_.data();
  float* oy = ox + w;
  float* oz = oy + w;
  for (int bx = 0; bx < bw; ++bx) {  // o: the centre pixel's ray at its depth (or mid-range)
    const int xc = bx * s + s / 2, yc = y0 + s / 2;
    const float zc = depth.ptr<float>(yc)[xc];
    const float zo = (zc >= lo && zc <= hi) ? zc : 0.5f * (lo + hi);
    const Eigen::Vector2f rc = rays.at(xc, yc);
    std::fill_n(ox + bx * s, s, rc.x() * zo);
    std::fill_n(oy + bx * s, s, rc.y() * zo);
    std::fill_n(oz + bx * s, s, zo);
  }
  const int* inner = inner_.data();
  float* col = col_.data();
  int* step_col = step_.data();
#if defined(__x86_64__)
  if (avx2_ && cpu_has_avx2()) {
    if (rays.separable())
      sweep_columns_avx2<true>(depth, rays, p, y0, ox, w, inner, col, step_col, lanes_);
    else
      sweep_columns_avx2<false>(depth, rays, p, y0, ox, w, inner, col, step_col, lanes_);
  } else
#endif
  {
    if (rays.separable())
      sweep_columns_baseline<true>(depth, rays, p, y0, ox, w, inner, col, step_col, lanes_);
    else
      sweep_columns_baseline<false>(depth, rays, p, y0, ox, w, inner, col, step_col, lanes_);
  }
  float* c[kSums];
  for (int k = 0; k < kSums; ++k) c[k] = col_.data() + static_cast<std::size_t>(k) * w;
  const int* step = step_.data();
  for (int bx = 0; bx < bw; ++bx) {
    const int x0 = bx * s;
    float q[kSums];
    bool any_step = false;
    for (int k = 0; k < kSums; ++k) q[k] = 0.0f;
    for (int x = x0; x < x0 + s; ++x) {
      for (int k = 0; k < kSums; ++k) q[k] += c[k][x];
      any_step |= step[x] != 0;
    }
    // Back to sums of p = o + q: Σp = Σq + N·o, Σppᵀ = Σqqᵀ + Σq·oᵀ + o·Σqᵀ + N·o·oᵀ.
    const double n = q[kN], o0 = ox[x0], o1 = oy[x0], o2 = oz[x0];
    PlaneSums& a = out[bx].sums;
    a.n = n;
    a.sx = q[kQx] + n * o0, a.sy = q[kQy] + n * o1, a.sz = q[kQz] + n * o2;
    a.sxx = q[kQxx] + 2.0 * q[kQx] * o0 + n * o0 * o0;
    a.sxy = q[kQxy] + q[kQx] * o1 + q[kQy] * o0 + n * o0 * o1;
    a.sxz = q[kQxz] + q[kQx] * o2 + q[kQz] * o0 + n * o0 * o2;
    a.syy = q[kQyy] + 2.0 * q[kQy] * o1 + n * o1 * o1;
    a.syz = q[kQyz] + q[kQy] * o2 + q[kQz] * o1 + n * o1 * o2;
    a.szz = q[kQzz] + 2.0 * q[kQz] * o2 + n * o2 * o2;
    a.szzz = q[kZ3], a.szzzz = q[kZ4];
    // The ratio test flags every block of a steep surface (a floor at grazing incidence): those
    // are re-tested against their own slope.
    if (any_step && p.slope_scale > 0.0f)
      any_step = depth_step_on_slope(depth.ptr<float>(y0) + x0, static_cast<std::ptrdiff_t>(depth.step1()), s, lo, hi,
                                     p.jump_ratio, p.slope_scale, p.sigma_const, p.sigma_quad, slope_);
    out[bx].step = any_step;
  }
}

}  // namespace pgdvio
