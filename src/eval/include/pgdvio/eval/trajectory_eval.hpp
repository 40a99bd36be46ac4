#pragma once
// Absolute trajectory error (ATE) after alignment, and relative pose error (RPE), of an estimate
// against ground truth. docs/evaluation.md describes the metrics and protocols.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pgdvio/eval/alignment.hpp"
#include "pgdvio/eval/association.hpp"
#include "pgdvio/eval/error_stats.hpp"
#include "pgdvio/io/trajectory.hpp"

namespace pgdvio {

struct TrajectoryEvalOptions {
  /// Alignment: se3 | sim3 | posyaw | origin (first pose onto first pose) | none.
  std::string align = "se3";
  /// Fit the alignment on the first N associated poses only (0 = all of them); applied to all.
  int align_first = 0;
  /// Ground truth with a gap: fit on the poses before the first gap, evaluate those after it.
  bool segments = false;
  /// A ground-truth gap longer than this ends the first segment, s.
  double segment_gap = 1.0;
  /// Largest stamp difference of an associated pair, s.
  double max_dt = 0.01;
  /// RPE pose distance, frames (pairs i, i+K stepping by K, like evo).
  int rpe_delta = 1;

  template <class V>
  void visit(V& v) {
    v("align", align, "alignment: se3 | sim3 | posyaw | origin | none");
    v("align_first", align_first, "fit on the first N associated poses, 0 = all");
    v("segments", segments, "align before the first ground-truth gap, evaluate after it");
    v("segment_gap", segment_gap, "ground-truth gap that ends a segment, s");
    v("max_dt", max_dt, "largest stamp difference of an associated pair, s");
    v("rpe_delta", rpe_delta, "RPE pose distance, frames");
  }
};

struct TrajectoryEvalResult {
  std::size_t pairs = 0;       ///< associated pose pairs
  std::size_t aligned_on = 0;  ///< pairs the alignment was fitted on
  std::size_t evaluated = 0;   ///< pairs the ATE statistics cover
  Similarity3 alignment;       ///< estimate world -> ground-truth world
  ErrorStats translation;      ///< ATE translation, m
  ErrorStats rotation_deg;     ///< ATE rotation angle, degrees
  /// The rotation error after the rotation that best aligns the orientations themselves (the
  /// chordal mean of R_gt R_estᵀ over the fitted pairs), degrees. The position alignment's
  /// rotation is poorly determined when the trajectory hardly moves (a camera turning in place):
  /// this one is not.
  ErrorStats rotation_aligned_deg;
  /// The ATE a trajectory standing still at the mean true position would score, m: the RMS
  /// distance of the evaluated true positions from their mean. A figure near it says the
  /// estimate is no better than not moving.
  ErrorStats standing_still;
  ErrorStats rpe_translation;  ///< RPE translation, m
  ErrorStats rpe_rotation_deg; ///< RPE rotation angle, degrees

  // Per associated pair, for plots: times (ground-truth clock), positions, ATE translation error.
  std::vector<Timestamp> stamps;
  std::vector<Vec3> gt_positions;
  std::vector<Vec3> est_positions_aligned;
  std::vector<double> translation_errors;  ///< m; NaN where the pair is not evaluated
  std::vector<double> rotation_errors_deg; ///< ATE rotation angle, degrees; NaN where not evaluated
};

/// Result, or the reason there is none (no pairs, no gap in segments mode, degenerate fit).
struct TrajectoryEvalOutcome {
  std::optional<TrajectoryEvalResult> result;
  std::string failure;
};

TrajectoryEvalOutcome evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                                          const TrajectoryEvalOptions& options);

}  // namespace pgdvio
