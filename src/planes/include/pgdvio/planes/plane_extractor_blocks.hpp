#pragma once
// The first pass of the plane extractor (Feng et al. 2014, Sec. III-A): one sweep over the depth
// image that back-projects each pixel along its ray and sums, per square block, the points with
// depth (N, Σp, Σppᵀ, Σz³, Σz⁴), and tells whether a depth step lies inside the block.
//
// Why a sweep over whole image rows rather than block by block: a block row is summed column by
// column first (each image column of the block row keeps its own running sums), so the inner
// loop runs along a whole 640-pixel row and vectorizes without the remainders a 10 px block row
// leaves; the s columns of a block are added at the end of the block row, the way cell-based
// extractors sum a cell once. A pinhole camera without distortion has separable rays (x from the
// column, y from the row), so the ray table is two short arrays that stay in cache instead of two
// 1.2 MB images read per pass.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

#include "pgdvio/core/camera.hpp"
#include "pgdvio/planes/plane_fit.hpp"

namespace pgdvio {

/// Undistorted normalized rays (x, y, 1) of every pixel, a point at depth z being z·(x, y, 1).
class RayTable {
 public:
  RayTable() = default;
  explicit RayTable(const CameraModel& cam);

  /// True for a camera without distortion: x depends on the column only, y on the row only.
  bool separable() const { return separable_; }
  /// The rays' x of image row `row` (width entries).
  const float* row_x(int row) const { return separable_ ? x_.data() : x_.data() + static_cast<std::size_t>(row) * w_; }
  /// The rays' y of image row `row`: width entries, or (separable) the one value of the row.
  const float* row_y(int row) const { return separable_ ? y_.data() + row : y_.data() + static_cast<std::size_t>(row) * w_; }
  /// The ray of pixel (col, row) as (x, y).
  Eigen::Vector2f at(int col, int row) const {
    return {row_x(row)[col], separable_ ? row_y(row)[0] : row_y(row)[col]};
  }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  int w_ = 0, h_ = 0;
  bool separable_ = false;
  std::vector<float> x_, y_;
};

/// Feng Sec. III-A: a pixel and its neighbour lie on two surfaces when both have depth (within
/// [lo, hi], m) and their depths differ by more than `ratio`·z (a step that grows with depth, as
/// the sensor noise does). F is float (returns 1/0) or a SIMD vector of floats (returns a lane
/// mask, all ones where true), so that the block sweep tests 4 pixels at once with the same code.
template <class F>
inline auto depth_step(F z, F z_nbr, float lo, float hi, float ratio) {
  const F l = F{} + lo, u = F{} + hi, tol = ratio * z, diff = z - z_nbr;
  return ((z >= l) & (z <= u)) & ((z_nbr >= l) & (z_nbr <= u)) & ((diff > tol) | (-diff > tol));  // false for NaN
}

/// Sec. III-A's test refined for surfaces seen obliquely (a floor or ceiling at grazing
/// incidence). On a plane seen by a pinhole camera the inverse depth w = 1/z is affine in the
/// pixel, w = (n·ray)/d, so the step of w to the left (or upper) neighbour is one constant g over
/// the plane, however steep its depth gradient: a step of w that departs from the block's g is
/// a second surface. What departs by noise alone:
/// - lateral jitter: a pixel takes the depth of a neighbour a pixel or two away (Nguyen 2012; σ
///   grows towards grazing incidence), in both image directions, so a step changes by multiples of
///   |g_left| + |g_up|: `slope_scale` of them;
/// - axial noise: the difference of two depths of σ_z(z̄) each, in w σ_z/z̄², at 4σ (the largest of
///   the ~180 steps of a 10 px block stays inside);
/// plus Feng's `ratio` of w (the test of depth_step(), which a frontal surface keeps, g ≈ 0).
/// g is the median step (a true step in the block does not pull it). `z`: the block's s × s
/// depths, rows `stride` floats apart. Returns true when a step departs from g by more than the
/// tolerance; blocks with fewer than 4 steps per direction keep their step.
bool depth_step_on_slope(const float* z, std::ptrdiff_t stride, int s, float lo, float hi, float ratio,
                         float slope_scale, float sigma_const, float sigma_quad, std::vector<float>& scratch);

/// Whether the CPU runs AVX2 (x86-64; false elsewhere): the extractor's AVX2 copies of its
/// element-wise loops are chosen by it at run time.
bool cpu_has_avx2();

/// Sums of one block's points with depth, and whether a depth step (depth_step() between a pixel
/// and its left or upper neighbour inside the block, then, with a slope scale, confirmed by
/// depth_step_on_slope()) lies in it.
struct BlockSums {
  PlaneSums sums;
  bool step = false;
};

/// What the sweep needs to know: block side, the depth range, the step ratio and the slope test.
struct BlockSweepParams {
  int block = 10;          ///< block side, pixels
  float min_depth = 0.3f;  ///< nearer depth counts as missing, m
  float max_depth = 6.0f;  ///< farther depth counts as missing, m
  float jump_ratio = 0.04f;  ///< depth_step() ratio, –
  /// depth_step_on_slope()'s lateral-jitter scale, –; 0: depth_step() alone decides (Feng).
  float slope_scale = 0.0f;
  float sigma_const = 0.0012f;  ///< depth noise σ_z = const + quad·z² (for the slope test), m
  float sigma_quad = 0.0019f;   ///< depth noise σ_z: z² coefficient, 1/m
};

/// The sweep; holds its column sums between calls (not thread-safe, one per extractor).
class BlockSweep {
 public:
  /// `depth`: CV_32FC1, the rays' size. `out` gets (width/block)·(height/block) blocks, row-major;
  /// pixels beyond the last whole block are not used. Each block's sums are taken in float about
  /// a point o of the block (its centre pixel's ray at that depth, or at mid-range when the centre
  /// has none), which keeps the second moments precise, then returned in double about {C}.
  void run(const cv::Mat& depth, const RayTable& rays, const BlockSweepParams& p, std::vector<BlockSums>& out);

  /// How the sweep runs: its widest vectors, in columns (8, the default; 4 or 1), and whether it
  /// may use AVX2 where the CPU has it (default) or keeps to baseline x86-64. Every choice gives
  /// the same sums to the bit; tests compare them.
  void set_vectors(int max_lanes, bool avx2) { lanes_ = max_lanes, avx2_ = avx2; }

 private:
  void block_row(const cv::Mat& depth, const RayTable& rays, const BlockSweepParams& p, int by, BlockSums* out);
  std::vector<float> col_;     ///< column sums of one block row: kSums arrays of the used width
  std::vector<float> origin_;  ///< per column: its block's o (x, y, z arrays)
  std::vector<int> step_;      ///< per column: a depth step in this column of the block row
  std::vector<int> inner_;     ///< per column: all ones unless the column is its block's first (no left test)
  std::vector<float> slope_;   ///< depth_step_on_slope()'s scratch
  int lanes_ = 8;
  bool avx2_ = true;
};

}  // namespace pgdvio
