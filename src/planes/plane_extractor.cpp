#include "pgdvio/planes/plane_extractor.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool in_range(float z, float lo, float hi) { return z >= lo && z <= hi; }  // false for NaN

/// Removes x (at most once in v) by moving the last element into its place. The search runs from
/// the back: a node's recent neighbours are at the back of its list, and the neighbour that
/// merges away is most often one of them (the same element is found either way).
void erase_value(std::vector<int>& v, int x) {
  const auto it = std::find(v.rbegin(), v.rend(), x);
  if (it == v.rend()) return;
  *it = v.back();
  v.pop_back();
}

/// A unit vector orthogonal to n (built from the coordinate axis least aligned with it).
Eigen::Vector3d orthogonal_unit(const Eigen::Vector3d& n) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  Eigen::Index i;
  n.cwiseAbs().minCoeff(&i);
  e[i] = 1.0;
  return n.cross(e).normalized();
}

/// Blocks a node needs before its plane is trusted: the angle test applies, and no exact fits.
constexpr double kBoundBlocks = 4.0;
/// Planes whose blocks come this close (in blocks) may be joined after the clustering.
constexpr int kTouchBlocks = 2;

/// Σ (n·p − d)² over a point set, from its sums: nᵀ(Σppᵀ)n − 2d n·Σp + N d², written out (the
/// clustering's innermost test, on every neighbour of every node it pops).
double squared_distance_sum(const PlaneSums& s, const Eigen::Vector3d& n, double d) {
  const double nx = n.x(), ny = n.y(), nz = n.z();
  const double tx = s.sxx * nx + s.sxy * ny + s.sxz * nz;
  const double ty = s.sxy * nx + s.syy * ny + s.syz * nz;
  const double tz = s.sxz * nx + s.syz * ny + s.szz * nz;
  const double nSn = nx * tx + ny * ty + nz * tz;
  const double ns = nx * s.sx + ny * s.sy + nz * s.sz;
  return std::max(nSn - 2.0 * d * ns + s.n * d * d, 0.0);
}

}  // namespace

PlaneExtractor::PlaneExtractor(const CameraModel& cam, const PlaneExtractorOptions& opt)
    : cam_(cam), opt_(opt), rays_(cam) {
  PGDVIO_ASSERT(opt_.block_size >= 2);
  bw_ = cam_.width / opt_.block_size;  // pixels beyond the last whole block are not used
  bh_ = cam_.height / opt_.block_size;
  const std::size_t nb = static_cast<std::size_t>(bw_) * bh_;
  nodes_.resize(nb);
  block_next_.resize(nb);
  block_label_.resize(nb);
  block_redo_.resize(nb);
  nbr_mark_.assign(nb, 0);
}

double PlaneExtractor::tolerance_mse(const PlaneSums& s) const {
  // Feng et al. Sec. IV-A: the RMS a plane may show grows with the depth noise, ∝ z² (Kinect):
  // T_MSE(z) = (σ z² + ε)². A set of points at different depths may show the mean of T_MSE(z_i)
  // over its points: σ² Σz⁴/N + 2σε Σz²/N + ε².
  const double sg = opt_.mse_sigma, e = opt_.mse_eps;
  return (sg * sg * s.szzzz + 2.0 * sg * e * s.szz) / s.n + e * e;
}

bool PlaneExtractor::screen_block(const BlockSums& bs, PlaneExtractorStats& st) const {
  // Feng Sec. III-A: a block is a node of the graph unless it misses depth, holds a depth step
  // or its points do not fit a plane within the depth-dependent tolerance (classify_fitted_block()).
  const int s = opt_.block_size;
  if (bs.sums.n < (1.0 - opt_.max_missing_ratio) * s * s) {
    ++st.blocks_missing;
    return false;
  }
  if (bs.step) {
    ++st.blocks_discontinuous;
    return false;
  }
  return true;
}

void PlaneExtractor::classify_fitted_block(const PlaneFit& f, const PlaneSums& sums, Node& nd,
                                           PlaneExtractorStats& st) const {
  if (!f.valid || f.mse > tolerance_mse(sums)) {
    ++st.blocks_nonplanar;
    return;
  }
  nd.normal = f.normal;
  nd.mse = f.mse;
  nd.alive = true;
}

void PlaneExtractor::fit_blocks(const cv::Mat& depth, PlaneExtractorStats& st) {
  const BlockSweepParams p{opt_.block_size, static_cast<float>(opt_.min_depth), static_cast<float>(opt_.max_depth),
                           static_cast<float>(opt_.depth_jump_ratio), static_cast<float>(opt_.depth_jump_slope_scale),
                           static_cast<float>(opt_.depth_sigma_const), static_cast<float>(opt_.depth_sigma_quad)};
  sweep_.run(depth, rays_, p, block_sums_);
  // The blocks that pass the cheap tests are fitted together (fit_planes(): the same fits, faster).
  // A planar block's fit goes straight into its graph node (cluster() fills in the rest); the
  // sums stay in block_sums_ (no second copy of them, 0.3 MB at 10 px blocks on 640x480).
  fit_queue_.clear();
  fit_block_.clear();
  for (std::size_t i = 0; i < block_sums_.size(); ++i) {
    nodes_[i].alive = false;
    if (screen_block(block_sums_[i], st)) {
      fit_queue_.push_back(&block_sums_[i].sums);
      fit_block_.push_back(static_cast<int>(i));
    }
  }
  fit_out_.resize(fit_queue_.size());
  fit_planes(fit_queue_.data(), fit_queue_.size(), fit_out_.data());
  for (std::size_t k = 0; k < fit_out_.size(); ++k) {
    const int i = fit_block_[k];
    classify_fitted_block(fit_out_[k], block_sums_[i].sums, nodes_[i], st);
  }
}

std::vector<int> PlaneExtractor::cluster(PlaneExtractorStats& st) {
  const int nb = bw_ * bh_;
  // Graph initialization (Feng Sec. III-B): planar blocks are nodes, 4-neighbours are edges.
  NodeHeap& heap = heap_;
  heap.clear();
  mark_owner_ = -1;  // no node's neighbours are marked (merge_nodes())
  for (int i = 0; i < nb; ++i) {
    Node& nd = nodes_[i];
    nd.nbrs.clear();
    block_next_[i] = -1;
    if (!nd.alive) continue;  // set with the block's fit (fit_blocks())
    nd.sums = block_sums_[i].sums;
    nd.version = 0;
    nd.head = nd.tail = i;
  }
  for (int i = 0; i < nb; ++i) {
    if (!nodes_[i].alive) continue;
    const int bx = i % bw_;
    for (int j : {bx + 1 < bw_ ? i + 1 : -1, i + bw_ < nb ? i + bw_ : -1}) {
      if (j < 0 || !nodes_[j].alive) continue;
      nodes_[i].nbrs.push_back(j);
      nodes_[j].nbrs.push_back(i);
    }
    heap.push({nodes_[i].mse, i, 0});
  }
  // Merging (Feng Sec. III-C): the best-fitting node merges with the neighbour whose union fits
  // best; a node with no acceptable merge leaves the graph, as a plane when it is large enough.
  const double cos_max = std::cos(opt_.merge_max_angle_deg * std::numbers::pi / 180.0);
  std::vector<int> planes;
  while (!heap.empty()) {
    const NodeHeapItem top = heap.top();
    heap.pop();
    Node& v = nodes_[top.node];
    if (!v.alive || v.version != top.version) continue;
    if (v.sums.n >= kBoundBlocks * opt_.block_size * opt_.block_size) {
      const int absorbed = absorb_neighbours(top.node, cos_max);
      st.merges += absorbed;
      if (absorbed > 0) {
        heap.push({v.mse, top.node, v.version});
        continue;
      }
    }
    PlaneSums best_sums;
    PlaneFit best_fit;
    const int best = best_merge(top.node, cos_max, &best_sums, &best_fit);
    if (best < 0) {
      finish_node(top.node, planes, st);
      continue;
    }
    merge_nodes(top.node, best, best_sums, best_fit);
    ++st.merges;
    heap.push({v.mse, top.node, v.version});
  }
  return planes;
}

int PlaneExtractor::absorb_neighbours(int vi, double cos_max) {
  // A node of several blocks has a well-determined plane. Merging its neighbours one per heap
  // pop would rescan its whole (growing) neighbour list each time, O(perimeter) per block; its
  // neighbours whose points fit its plane are taken at once instead, best first, while the
  // union's MSE about that plane (a bound of its fitted MSE) stays within the tolerance.
  Node& v = nodes_[vi];
  const double dv = v.normal.dot(v.sums.mean());
  const double big = kBoundBlocks * opt_.block_size * opt_.block_size;
  std::vector<std::pair<double, int>>& cand = absorb_scratch_;
  cand.clear();
  for (int u : v.nbrs) {
    const Node& nu = nodes_[u];
    if (nu.sums.n >= big && v.normal.dot(nu.normal) < cos_max) continue;
    // The neighbour's own points must fit the plane as closely as a planar block must fit its
    // own, so that a block across a crease is left to the one-by-one merging.
    const double dist2 = squared_distance_sum(nu.sums, v.normal, dv);
    if (dist2 > nu.sums.n * tolerance_mse(nu.sums)) continue;
    cand.emplace_back(dist2, u);
  }
  std::sort(cand.begin(), cand.end());
  PlaneSums s = v.sums;
  double sq = v.mse * v.sums.n;  // Σ (n·p − d)² of the union about v's plane
  int absorbed = 0;
  const PlaneFit keep{v.normal, dv, v.mse, true};
  for (const auto& [dist2, u] : cand) {
    const PlaneSums t = s + nodes_[u].sums;
    if ((sq + dist2) / t.n > opt_.merge_mse_scale * tolerance_mse(t)) break;
    merge_nodes(vi, u, t, keep);  // the plane is re-fitted once, below
    s = t, sq += dist2, ++absorbed;
  }
  if (absorbed > 0) {
    const PlaneFit f = fit_plane(s);
    if (f.valid) v.normal = f.normal, v.mse = f.mse;
  }
  return absorbed;
}

int PlaneExtractor::best_merge(int vi, double cos_max, PlaneSums* sums, PlaneFit* fit) const {
  // The mean squared distance of the union to either node's own plane bounds the union's fit
  // MSE from above: a neighbour whose bound is within the tolerance can be merged for sure, and
  // the bound ranks the neighbours without an eigen-decomposition each. Only when no bound
  // passes (small noisy nodes, whose planes are poor) are the unions fitted exactly.
  const int best = best_merge_pass(vi, cos_max, /*exact=*/false, sums, fit);
  if (best >= 0) {
    *fit = fit_plane(*sums);  // its MSE is at most the bound, so the merge stays acceptable
    return fit->valid ? best : -1;
  }
  if (nodes_[vi].sums.n >= kBoundBlocks * opt_.block_size * opt_.block_size) return -1;
  return best_merge_pass(vi, cos_max, /*exact=*/true, sums, fit);
}

int PlaneExtractor::best_merge_pass(int vi, double cos_max, bool exact, PlaneSums* sums, PlaneFit* fit) const {
  const Node& v = nodes_[vi];
  const double dv = v.normal.dot(v.sums.mean());
  const double big = kBoundBlocks * opt_.block_size * opt_.block_size;
  int best = -1;
  double best_score = std::numeric_limits<double>::infinity();
  PlaneFit f;
  for (int u : v.nbrs) {
    const Node& nu = nodes_[u];
    // The normals of single noisy blocks scatter by degrees at a few metres; the angle test
    // separates surfaces meeting at a shallow crease, where both sides are nodes of several blocks.
    if (v.sums.n >= big && nu.sums.n >= big && v.normal.dot(nu.normal) < cos_max) continue;
    const PlaneSums s = v.sums + nu.sums;
    double score;
    if (exact) {
      f = fit_plane(s);
      if (!f.valid) continue;
      score = f.mse;
    } else {
      const double du = nu.normal.dot(nu.sums.mean());
      score = std::min(v.mse * v.sums.n + squared_distance_sum(nu.sums, v.normal, dv),
                       nu.mse * nu.sums.n + squared_distance_sum(v.sums, nu.normal, du)) / s.n;
    }
    if (score >= best_score || score > opt_.merge_mse_scale * tolerance_mse(s)) continue;
    best = u, best_score = score, *sums = s;
    if (exact) *fit = f;
  }
  return best;
}

bool PlaneExtractor::large_enough(const PlaneSums& s, const Eigen::Vector3d& n) const {
  if (s.n < opt_.min_plane_points) return false;
  return footprint_area(s, n.dot(s.mean())) >= opt_.min_plane_area;
}

double PlaneExtractor::footprint_area(const PlaneSums& s, double d) const {
  // A pixel sees dA = z²/(fx·fy·cos) of a plane at depth z, and n·p = d gives cos-term z·(n·r) = d:
  // dA = z³/(fx·fy·d), exact for a pinhole camera, so the area is Σz³/(fx·fy·d).
  return s.szzz / (cam_.fx * cam_.fy * std::max(d, 1e-6));
}

void PlaneExtractor::finish_node(int id, std::vector<int>& planes, PlaneExtractorStats& st) {
  Node& v = nodes_[id];
  v.alive = false;
  for (int x : v.nbrs) erase_value(nodes_[x].nbrs, id);
  v.nbrs.clear();
  if (large_enough(v.sums, v.normal))
    planes.push_back(id);
  else
    ++st.clusters_small;
}

void PlaneExtractor::merge_nodes(int vi, int ui, const PlaneSums& sums, const PlaneFit& fit) {
  Node& v = nodes_[vi];
  Node& u = nodes_[ui];
  v.sums = sums;  // Σp and Σppᵀ add: the merge is O(1) apart from the neighbour lists
  v.normal = fit.normal;
  v.mse = fit.mse;
  ++v.version;
  block_next_[v.tail] = u.head;
  v.tail = u.tail;
  erase_value(v.nbrs, ui);
  // The lists are symmetric (x lists v exactly when v lists x), so "does x list v" is "is x
  // marked as v's neighbour": one look-up instead of a search of x's list. The marks hold for
  // the node of the last merge; a merge into another node may have changed v's list, so they are
  // set again when the merging node changes (absorb_neighbours() merges into one node in a row).
  if (mark_owner_ != vi) {
    mark_owner_ = vi;
    if (++mark_stamp_ == 0) std::fill(nbr_mark_.begin(), nbr_mark_.end(), mark_stamp_++);  // wrapped
    for (int x : v.nbrs) nbr_mark_[x] = mark_stamp_;
  }
  for (int x : u.nbrs) {
    if (x == vi) continue;
    erase_value(nodes_[x].nbrs, ui);
    if (nbr_mark_[x] != mark_stamp_) {
      nodes_[x].nbrs.push_back(vi);
      v.nbrs.push_back(x);
      nbr_mark_[x] = mark_stamp_;
    }
  }
  u.alive = false;
  u.nbrs.clear();
}

void PlaneExtractor::assign_block_labels(const std::vector<int>& clusters) {
  std::fill(block_label_.begin(), block_label_.end(), -1);
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int b = nodes_[clusters[k]].head; b >= 0; b = block_next_[b]) block_label_[b] = static_cast<int>(k);
}

void PlaneExtractor::merge_touching(std::vector<int>& clusters, PlaneExtractorStats& st) {
  // AHC takes a node out of the graph as soon as no neighbour fits it at that moment, so a noisy
  // surface (far away, σ_z ∝ z²) can end as several planes that were never adjacent nodes
  // together. Planes whose blocks come within kTouchBlocks of each other and that fit one plane
  // (the same MSE and angle tests as a merge) are joined, best-fitting pair first.
  const int nc = static_cast<int>(clusters.size());
  if (nc < 2) return;
  std::vector<char> touch(static_cast<std::size_t>(nc) * nc, 0);
  // Each pair of blocks within kTouchBlocks of each other is looked at once, from the first of
  // the two in row-major order: the rest of its row and the next rows of its window.
  for (int b = 0; b < bw_ * bh_; ++b) {
    const int k = block_label_[b];
    if (k < 0) continue;
    const int bx = b % bw_, by = b / bw_;
    const auto pair = [&](int x, int y) {
      const int q = block_label_[y * bw_ + x];
      if (q >= 0 && q != k) touch[std::min(k, q) * nc + std::max(k, q)] = 1;
    };
    for (int x = bx + 1; x <= std::min(bx + kTouchBlocks, bw_ - 1); ++x) pair(x, by);
    for (int y = by + 1; y <= std::min(by + kTouchBlocks, bh_ - 1); ++y)
      for (int x = std::max(bx - kTouchBlocks, 0); x <= std::min(bx + kTouchBlocks, bw_ - 1); ++x) pair(x, y);
  }
  const double cos_max = std::cos(opt_.merge_max_angle_deg * std::numbers::pi / 180.0);
  std::vector<int> alive(clusters);  // root node per plane, −1 once joined to another
  // Each touching pair's union is tested once: a merge changes only the pairs of the plane that
  // grew (tested again) and of the one that went (dropped). kUnknown: not tested since.
  enum : char { kUnknown, kApart, kJoinable };
  std::vector<char> verdict(touch.size(), kUnknown);
  std::vector<PlaneFit> pair_fit(touch.size());
  for (;;) {
    int bi = -1, bj = -1;
    for (int i = 0; i < nc; ++i)
      for (int j = i + 1; j < nc; ++j) {
        const int ij = i * nc + j;
        if (!touch[ij] || alive[i] < 0 || alive[j] < 0) continue;
        if (verdict[ij] == kUnknown) {
          verdict[ij] = kApart;
          const Node& a = nodes_[alive[i]];
          const Node& c = nodes_[alive[j]];
          if (a.normal.dot(c.normal) < cos_max) continue;
          const PlaneSums s = a.sums + c.sums;
          const PlaneFit f = fit_plane(s);
          if (!f.valid || f.mse > opt_.merge_mse_scale * tolerance_mse(s)) continue;
          verdict[ij] = kJoinable, pair_fit[ij] = f;
        }
        if (verdict[ij] == kJoinable && (bi < 0 || pair_fit[ij].mse < pair_fit[bi * nc + bj].mse)) bi = i, bj = j;
      }
    if (bi < 0) break;
    merge_nodes(alive[bi], alive[bj], nodes_[alive[bi]].sums + nodes_[alive[bj]].sums, pair_fit[bi * nc + bj]);
    ++st.merges;
    alive[bj] = -1;
    for (int q = 0; q < nc; ++q) {  // the union touches what either part touched
      const int lo = std::min(q, bj), hi = std::max(q, bj);
      if (q != bi) verdict[std::min(q, bi) * nc + std::max(q, bi)] = kUnknown;  // bi grew
      if (q == bj || !touch[lo * nc + hi]) continue;
      touch[std::min(q, bi) * nc + std::max(q, bi)] = 1;
    }
  }
  std::erase(alive, -1);
  clusters = std::move(alive);
}

Eigen::Matrix4d plane_covariance(const PlaneSums& s, const Eigen::Vector3d& n, double sigma2) {
  // Residual of point i: e_i = n·p_i − d with variance σ². Fisher information of θ = (n, d):
  // F = Σ [p_i; −1][p_i; −1]ᵀ / σ² = [Σppᵀ, −Σp; −Σpᵀ, N] / σ². The unit norm of n leaves three
  // degrees of freedom θ = θ̂ + B φ, B = [u v 0; 0 0 1] with u, v ⊥ n, so
  // Cov(θ) = B (Bᵀ F B)⁻¹ Bᵀ (Cramér-Rao bound, reached by the least-squares fit).
  Eigen::Matrix4d f;
  f.topLeftCorner<3, 3>() = s.sum_outer();
  f.topRightCorner<3, 1>() = -s.sum();
  f.bottomLeftCorner<1, 3>() = -s.sum().transpose();
  f(3, 3) = s.n;
  f /= sigma2;
  const Eigen::Vector3d u = orthogonal_unit(n), v = n.cross(u);
  Eigen::Matrix<double, 4, 3> b = Eigen::Matrix<double, 4, 3>::Zero();
  b.block<3, 1>(0, 0) = u;
  b.block<3, 1>(0, 1) = v;
  b(3, 2) = 1.0;
  const Eigen::Matrix3d info = b.transpose() * f * b;
  const Eigen::Matrix<double, 3, 4> x = info.ldlt().solve(b.transpose());
  const Eigen::Matrix4d cov = b * x;
  return 0.5 * (cov + cov.transpose());
}

std::optional<PlaneObservation> PlaneExtractor::make_observation(const PlaneSums& s) const {
  const PlaneFit fit = fit_plane(s);  // Sec. III-E: least squares on all member points
  if (!fit.valid || fit.d <= 0.0 || !large_enough(s, fit.normal)) return std::nullopt;
  PlaneObservation o;
  o.n = fit.normal;
  o.d = fit.d;
  o.Pi_C = o.n * o.d;
  o.centroid = s.mean();
  o.num_points = static_cast<int>(s.n);
  o.area = footprint_area(s, o.d);
  o.rms = std::sqrt(fit.mse);
  o.sums = s;
  // Point-to-plane noise: depth noise σ_z along the ray r = p/z projects onto n as (n·r)σ_z =
  // (d/z)σ_z, taken at the centroid depth; the fit's own MSE bounds it from below where the
  // surface is less flat than the noise model says.
  const double zc = o.centroid.z();
  const double sz = opt_.depth_sigma_const + opt_.depth_sigma_quad * zc * zc;
  const double model = (o.d / zc) * (o.d / zc) * sz * sz;
  o.cov_nd = plane_covariance(s, o.n, std::max(model, fit.mse));
  Eigen::Matrix<double, 3, 4> j;  // Π = n·d: ∂Π/∂n = d·I, ∂Π/∂d = n
  j.leftCols<3>() = o.d * Eigen::Matrix3d::Identity();
  j.col(3) = o.n;
  o.cov_Pi = j * o.cov_nd * j.transpose();
  o.axis_u = orthogonal_unit(o.n);
  o.axis_v = o.n.cross(o.axis_u);
  return o;
}

void PlaneExtractor::fill_hulls(const std::vector<int>& index,
                                std::vector<PlaneObservation>& planes) {
  // The image of a plane is a projective map of it, which keeps convex hulls, so the hull of its
  // members is the hull of its leftmost and rightmost member pixel in each image row, taken where
  // their rays meet the plane. Candidates: the corners of its interior blocks (squares of its
  // pixels; a block whose 8 neighbours are all interior blocks of its own is off the outline of
  // their union and is skipped) and
  // its first and last pixel in each row of a re-decided block (final_sums()).
  const int s = opt_.block_size, h = cam_.height;
  const auto enclosed = [&](int b) {  // inside the union of interior squares: not on its outline
    const int bx = b % bw_, by = b / bw_, l = block_label_[b];
    if (bx == 0 || by == 0 || bx == bw_ - 1 || by == bh_ - 1) return false;
    for (int j : {b - bw_ - 1, b - bw_, b - bw_ + 1, b - 1, b + 1, b + bw_ - 1, b + bw_, b + bw_ + 1})
      if (block_label_[j] != l || block_redo_[j]) return false;
    return true;
  };
  for (int b = 0; b < bw_ * bh_; ++b) {
    const int k = block_label_[b];
    if (block_redo_[b] || k < 0 || index[k] < 0 || enclosed(b)) continue;
    const int x0 = (b % bw_) * s, y0 = (b / bw_) * s;
    for (int y : {y0, y0 + s - 1})  // the corner rays bound the block's square, depth or not
      for (int x : {x0, x0 + s - 1}) {
        const std::size_t i = static_cast<std::size_t>(k) * h + y;
        row_min_[i] = std::min(row_min_[i], x);
        row_max_[i] = std::max(row_max_[i], x);
      }
  }
  std::vector<cv::Point2f> uv, hull;
  for (std::size_t k = 0; k < index.size(); ++k) {
    if (index[k] < 0) continue;
    PlaneObservation& o = planes[index[k]];
    uv.clear();
    for (int y = 0; y < h; ++y) {
      const std::size_t i = k * h + y;
      if (row_max_[i] < 0) continue;
      for (int x : {row_min_[i], row_max_[i]}) {
        const Eigen::Vector2f ray = rays_.at(x, y);
        const Eigen::Vector3d r(ray.x(), ray.y(), 1.0);
        const double nr = o.n.dot(r);
        if (!(nr > 1e-6)) continue;
        const Eigen::Vector3d q = r * (o.d / nr) - o.Pi_C;  // the ray meets the plane, about Π
        uv.emplace_back(static_cast<float>(q.dot(o.axis_u)), static_cast<float>(q.dot(o.axis_v)));
      }
    }
    if (uv.size() < 3) continue;
    cv::convexHull(uv, hull, /*clockwise=*/false);
    o.hull.clear();
    for (const cv::Point2f& c : hull) o.hull.emplace_back(c.x, c.y);
  }
}

void PlaneExtractor::write_labels(const cv::Mat& depth, const std::vector<int>& index, cv::Mat& out) const {
  out.create(cam_.height, cam_.width, CV_32SC1);
  out.setTo(-1);
  const int s = opt_.block_size;
  const float lo = static_cast<float>(opt_.min_depth), hi = static_cast<float>(opt_.max_depth);
  for (int b = 0; b < bw_ * bh_; ++b) {
    const int x0 = (b % bw_) * s, y0 = (b / bw_) * s;
    const int k = block_label_[b] < 0 ? -1 : index[block_label_[b]];
    if (!block_redo_[b] && k < 0) continue;
    for (int y = y0; y < y0 + s; ++y) {
      const float* z = depth.ptr<float>(y);
      const int* l = labels_.ptr<int>(y);
      int* o = out.ptr<int>(y);
      for (int x = x0; x < x0 + s; ++x) {
        if (block_redo_[b])
          o[x] = l[x] < 0 ? -1 : index[l[x]];
        else if (in_range(z[x], lo, hi))
          o[x] = k;
      }
    }
  }
}

std::vector<PlaneObservation> PlaneExtractor::extract(const cv::Mat& depth, PlaneExtractorStats* stats,
                                                      cv::Mat* labels) {
  const auto t0 = Clock::now();
  PlaneExtractorStats st;
  st.blocks_total = bw_ * bh_;
  std::vector<PlaneObservation> planes;
  if (depth.empty()) {  // no depth this frame: no planes (counted by the caller)
    if (labels) labels->release();
    if (stats) *stats = st;
    return planes;
  }
  PGDVIO_ASSERT(depth.type() == CV_32FC1 && depth.cols == cam_.width && depth.rows == cam_.height);
  fit_blocks(depth, st);
  st.ms_blocks = ms_since(t0);
  auto t = Clock::now();
  std::vector<int> clusters = cluster(st);
  assign_block_labels(clusters);
  merge_touching(clusters, st);
  std::sort(clusters.begin(), clusters.end(),
            [&](int a, int b) { return nodes_[a].sums.n > nodes_[b].sums.n; });  // biggest first
  assign_block_labels(clusters);
  st.ms_ahc = ms_since(t);
  t = Clock::now();
  keep_labels_ = labels != nullptr;  // the pixel labels are written only when asked for
  if (keep_labels_) labels_.create(cam_.height, cam_.width, CV_32SC1);  // in re-decided blocks only
  const std::vector<PlaneSums> sums = refine_and_sum(depth, clusters);
  st.ms_refine = ms_since(t);
  t = Clock::now();
  std::vector<int> index(clusters.size(), -1);  // cluster -> plane returned, −1 = dropped
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    std::optional<PlaneObservation> o = make_observation(sums[k]);
    if (!o) continue;
    index[k] = static_cast<int>(planes.size());
    planes.push_back(std::move(*o));
  }
  // Each plane's blocks, ascending: the blocks labelled with its cluster, in one pass over the
  // grid (instead of sorting each cluster's list).
  for (int b = 0; b < bw_ * bh_; ++b)
    if (const int k = block_label_[b]; k >= 0 && index[k] >= 0) planes[index[k]].blocks.push_back(b);
  fill_hulls(index, planes);
  st.planes = static_cast<int>(planes.size());
  st.ms_fit = ms_since(t);
  st.ms_total = ms_since(t0);
  if (labels) write_labels(depth, index, *labels);
  if (stats) *stats = st;
  return planes;
}

std::vector<PlaneObservation> extract_planes(const cv::Mat& depth_m, const CameraModel& cam,
                                             const PlaneExtractorOptions& opt, PlaneExtractorStats* stats) {
  PlaneExtractor ex(cam, opt);
  return ex.extract(depth_m, stats);
}

}  // namespace pgdvio
