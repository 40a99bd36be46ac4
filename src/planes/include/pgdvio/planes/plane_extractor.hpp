#pragma once
// Plane detection in an organized depth image by agglomerative hierarchical clustering (AHC,
// Feng, Taguchi & Kamat, ICRA 2014), the detector of the paper's Sec. III-C; each plane is then
// fitted by least squares on its points (Sec. III-E) with the measurement covariance of (n, d).
//
// Steps: back-project every pixel along its undistorted ray; split the image into square blocks;
// reject blocks with missing depth, depth discontinuities or a poor plane fit; link 4-neighbour
// blocks into a graph; repeatedly take the node with the smallest fit MSE from a min-heap and
// merge it with the neighbour whose union fits best, while the union stays planar (MSE below the
// depth-dependent tolerance) and the normals agree; a node that cannot merge any more is a plane
// when it is large enough. Departures from Feng, for speed and for noisy far surfaces: a node
// of several blocks ranks neighbours by an upper bound of the merged MSE (their distance to its
// plane) and takes all that fit at once; planes that AHC left apart but that nearly touch and fit
// one plane are joined. Optionally the blocks on a plane's border are re-decided pixel by pixel
// (the nearer plane within 2·√T_MSE takes a pixel), then each plane is fitted on its pixels.
//
// Cost on 640x480 (bench_planes, TUM fr3/cabinet, one core): see bench/planes_extract.cpp.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "pgdvio/core/camera.hpp"
#include "pgdvio/planes/plane_extractor_blocks.hpp"
#include "pgdvio/planes/plane_extractor_heap.hpp"
#include "pgdvio/planes/plane_fit.hpp"

namespace pgdvio {

struct PlaneExtractorOptions {
  int block_size = 10;              ///< side of the square blocks (graph nodes), pixels
  double min_depth = 0.3;           ///< nearer depth counts as missing, m
  double max_depth = 6.0;           ///< farther depth counts as missing, m
  double max_missing_ratio = 0.1;   ///< share of missing pixels above which a block is rejected
  double depth_jump_ratio = 0.04;   ///< neighbour depth step / depth that marks a discontinuity
  /// A block the ratio test cuts is re-tested against its own slope (depth_step_on_slope(): a
  /// floor at grazing incidence is no step); this many slopes of lateral jitter, –. 0: off, the
  /// default. With 4, planes mode (320×240, seeds 1-3) has a median ATE lower on long-floor,
  /// figure-eight, figure-eight-handheld, office and apartment, 0.4 mm higher on twin-rooms, and
  /// more ghosts on all but figure-eight-handheld; fr1/rpy is unchanged at 0.0153 m. Off until
  /// the figures that depend on it are re-measured: README bullet "Slope test".
  double depth_jump_slope_scale = 0.0;
  double mse_sigma = 1.6e-3;        ///< Feng's tolerance √T_MSE = mse_sigma·z² + mse_eps: z² term, 1/m
  double mse_eps = 0.004;           ///< Feng's tolerance √T_MSE: constant term, m
  double merge_mse_scale = 1.0;     ///< a merge needs MSE ≤ merge_mse_scale·T_MSE(z of the union)
  double merge_max_angle_deg = 15.0;  ///< a merge needs the two normals within this angle, degrees
  int min_plane_points = 1000;      ///< smaller planes are dropped, points
  double min_plane_area = 0.05;     ///< smaller planes are dropped (pixel footprints), m²
  bool refine = true;               ///< re-assign the pixels of border blocks one by one
  double refine_dist_scale = 2.0;   ///< a pixel joins a plane within this many √T_MSE(z), –
  double depth_sigma_const = 0.0012;  ///< depth noise σ_z = const + quad·z² (for the covariance), m
  double depth_sigma_quad = 0.0019;   ///< depth noise σ_z: z² coefficient, 1/m

  template <class V>
  void visit(V& v) {
    v("block_size", block_size, "side of the square blocks of the AHC graph, pixels");
    v("min_depth", min_depth, "nearer depth counts as missing, m");
    v("max_depth", max_depth, "farther depth counts as missing, m");
    v("max_missing_ratio", max_missing_ratio, "share of missing pixels that rejects a block");
    v("depth_jump_ratio", depth_jump_ratio, "neighbour depth step / depth that marks a discontinuity");
    v("depth_jump_slope_scale", depth_jump_slope_scale, "blocks cut by the ratio test are re-tested against their slope: slopes of lateral jitter allowed (0: off)");
    v("mse_sigma", mse_sigma, "plane tolerance sqrt(T_MSE) = mse_sigma*z^2 + mse_eps: z^2 term, 1/m");
    v("mse_eps", mse_eps, "plane tolerance sqrt(T_MSE): constant term, m");
    v("merge_mse_scale", merge_mse_scale, "a merge needs MSE <= merge_mse_scale*T_MSE(z)");
    v("merge_max_angle_deg", merge_max_angle_deg, "a merge needs normals within this angle, degrees");
    v("min_plane_points", min_plane_points, "smaller planes are dropped, points");
    v("min_plane_area", min_plane_area, "smaller planes are dropped, m^2");
    v("refine", refine, "re-assign the pixels of border blocks one by one");
    v("refine_dist_scale", refine_dist_scale, "a pixel joins a plane within this many sqrt(T_MSE(z))");
    v("depth_sigma_const", depth_sigma_const, "depth noise sigma_z = const + quad*z^2: constant, m");
    v("depth_sigma_quad", depth_sigma_quad, "depth noise sigma_z: z^2 coefficient, 1/m");
  }
};

/// A plane seen in one depth image, in the camera frame {C}.
/// Convention (docs/conventions.md): n·x = d for x on the plane with d ≥ 0, so the unit normal
/// points from the camera centre towards the plane (n·centroid > 0); Π = n·d is the closest point.
struct PlaneObservation {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  ///< unit normal in {C}
  double d = 0.0;                                ///< distance of the plane from the camera, m
  Eigen::Vector3d Pi_C = Eigen::Vector3d::Zero();  ///< closest point Π = n·d, m
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< mean of the member points, m
  int num_points = 0;            ///< member pixels with depth
  double area = 0.0;             ///< sum of the pixels' footprints on the plane, m²
  double rms = 0.0;              ///< RMS point-to-plane distance of the members, m
  PlaneSums sums;                ///< N, Σp, Σppᵀ of the members (for re-fitting and merging)
  /// Covariance of (n, d) (4x4, rank 3: no variance along n), from the point scatter and the depth
  /// noise model; see plane_extractor.cpp, plane_covariance().
  Eigen::Matrix4d cov_nd = Eigen::Matrix4d::Zero();
  Eigen::Matrix3d cov_Pi = Eigen::Matrix3d::Zero();  ///< covariance of Π = n·d, m²
  std::vector<int> blocks;       ///< member blocks (row-major index in the block grid)
  /// Convex hull of the members in the plane (where their pixels' rays meet it), counter-clockwise
  /// in plane coordinates (u, v) about Π: the 3D corner is Π + u·axis_u + v·axis_v.
  std::vector<Eigen::Vector2d> hull;
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();  ///< in-plane unit axis, ⊥ n
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();  ///< n × axis_u: (u, v, n) is right-handed

  /// Hull corner i in {C}.
  Eigen::Vector3d hull_point(std::size_t i) const { return Pi_C + hull[i].x() * axis_u + hull[i].y() * axis_v; }
};

/// Counters of one extraction.
struct PlaneExtractorStats {
  int blocks_total = 0;          ///< blocks in the grid
  int blocks_missing = 0;        ///< rejected: too many pixels without depth
  int blocks_discontinuous = 0;  ///< rejected: a depth step inside the block
  int blocks_nonplanar = 0;      ///< rejected: fit MSE above the tolerance
  int merges = 0;                ///< AHC merges
  int clusters_small = 0;        ///< final AHC nodes dropped as too small
  int planes = 0;                ///< planes returned
  double ms_blocks = 0.0;        ///< back-projection and block fits, ms
  double ms_ahc = 0.0;           ///< graph and clustering, ms
  double ms_refine = 0.0;        ///< pixel labels and border refinement, ms
  double ms_fit = 0.0;           ///< final fits, covariances and hulls, ms
  double ms_total = 0.0;         ///< whole extraction, ms
};

/// Holds the ray table of one camera and scratch buffers reused from frame to frame.
/// Not safe to call from two threads at once; use one extractor per thread.
class PlaneExtractor {
 public:
  PlaneExtractor(const CameraModel& cam, const PlaneExtractorOptions& opt);

  /// `depth_m`: CV_32FC1 depth along the optical axis in metres (0 or NaN = missing), the
  /// camera's size. `labels` (optional) receives CV_32SC1 plane indices per pixel, −1 = none.
  std::vector<PlaneObservation> extract(const cv::Mat& depth_m, PlaneExtractorStats* stats = nullptr,
                                        cv::Mat* labels = nullptr);

  const PlaneExtractorOptions& options() const { return opt_; }

  /// Whether the element-wise loops (block sweep, the refinement's claims) may use AVX2 where
  /// the CPU has it (default) or keep to baseline x86-64: the same planes to the bit either way
  /// (a test compares).
  void set_avx2(bool on) { avx2_ = on, sweep_.set_vectors(8, on); }

  /// A node of the AHC graph: a set of blocks, its sums and fit, and its neighbour nodes. Node i
  /// starts as block i (alive when the block is planar).
  struct Node {
    PlaneSums sums;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double mse = 0.0;      ///< m²
    int version = 0;       ///< bumped on each merge; older heap entries are stale
    bool alive = false;
    int head = -1, tail = -1;  ///< member blocks as a list through block_next_
    std::vector<int> nbrs;     ///< adjacent alive nodes
  };

 private:
  void fit_blocks(const cv::Mat& depth, PlaneExtractorStats& st);
  bool screen_block(const BlockSums& bs, PlaneExtractorStats& st) const;
  void classify_fitted_block(const PlaneFit& f, const PlaneSums& sums, Node& nd, PlaneExtractorStats& st) const;
  std::vector<int> cluster(PlaneExtractorStats& st);
  int absorb_neighbours(int vi, double cos_max);
  int best_merge(int vi, double cos_max, PlaneSums* sums, PlaneFit* fit) const;
  int best_merge_pass(int vi, double cos_max, bool exact, PlaneSums* sums, PlaneFit* fit) const;
  void finish_node(int id, std::vector<int>& planes, PlaneExtractorStats& st);
  void merge_nodes(int vi, int ui, const PlaneSums& sums, const PlaneFit& fit);
  void assign_block_labels(const std::vector<int>& clusters);
  void merge_touching(std::vector<int>& clusters, PlaneExtractorStats& st);
  void mark_border_blocks();
  std::vector<PlaneSums> refine_and_sum(const cv::Mat& depth, const std::vector<int>& clusters);
  void block_candidates(int b, std::vector<int>& out) const;
  void redecide_block(const cv::Mat& depth, int b, const std::vector<int>& cand, const std::vector<PlaneFit>& fits,
                      std::vector<PlaneSums>& sums);
  void fill_hulls(const std::vector<int>& index, std::vector<PlaneObservation>& planes);
  void write_labels(const cv::Mat& depth, const std::vector<int>& index, cv::Mat& out) const;
  std::optional<PlaneObservation> make_observation(const PlaneSums& s) const;  ///< its blocks: extract()
  bool large_enough(const PlaneSums& s, const Eigen::Vector3d& n) const;
  double footprint_area(const PlaneSums& s, double d) const;
  double tolerance_mse(const PlaneSums& s) const;

  CameraModel cam_;
  PlaneExtractorOptions opt_;
  int bw_ = 0, bh_ = 0;                 ///< block grid size
  RayTable rays_;                       ///< undistorted normalized ray per pixel
  BlockSweep sweep_;                    ///< the block sums pass and its scratch
  std::vector<BlockSums> block_sums_;   ///< its output: each block's sums
  std::vector<const PlaneSums*> fit_queue_;  ///< blocks to fit (fit_blocks())
  std::vector<int> fit_block_;               ///< ... their index
  std::vector<PlaneFit> fit_out_;            ///< ... and their fits
  std::vector<Node> nodes_;
  std::vector<int> block_next_;         ///< member list of a node: next block, −1 = end
  std::vector<int> block_label_;        ///< plane index per block, −1 = none
  std::vector<char> block_redo_;        ///< border block whose pixels are labelled one by one
  cv::Mat labels_;                      ///< CV_32SC1 cluster per pixel, in re-decided blocks only
  bool avx2_ = true;                    ///< see set_avx2()
  bool keep_labels_ = false;            ///< labels_ is written (extract() was asked for labels)
  NodeHeap heap_;                       ///< the clustering's min-heap (its storage kept)
  /// merge_nodes(): nbr_mark_[x] == mark_stamp_ for the neighbours x of node mark_owner_ (−1: none).
  std::vector<unsigned> nbr_mark_;
  unsigned mark_stamp_ = 0;
  int mark_owner_ = -1;
  std::vector<std::pair<double, int>> absorb_scratch_;  ///< (distance², node) candidates
  std::vector<int> row_min_, row_max_;  ///< per cluster and image row: member column range (hulls)
  std::vector<float> block_dist_;       ///< distance to the labelled plane in one block (refinement)
  /// One re-decided block's points (x, y, z; 0 without depth) and their plane (−1 = none), row
  /// after row (refinement).
  std::vector<float> ref_px_, ref_py_, ref_pz_;
  std::vector<std::int32_t> ref_label_;
};

/// One-shot extraction (builds the ray table each call; keep a PlaneExtractor for a stream).
std::vector<PlaneObservation> extract_planes(const cv::Mat& depth_m, const CameraModel& cam,
                                             const PlaneExtractorOptions& opt,
                                             PlaneExtractorStats* stats = nullptr);

/// Covariance of (n, d) of a least-squares plane through points with isotropic point-to-plane
/// noise σ² (m²): the inverse of the Fisher information Σ [p; −1][p; −1]ᵀ/σ² restricted to the
/// 3 degrees of freedom (δn ⊥ n, δd); see the .cpp for the derivation.
Eigen::Matrix4d plane_covariance(const PlaneSums& s, const Eigen::Vector3d& n, double sigma2);

}  // namespace pgdvio
