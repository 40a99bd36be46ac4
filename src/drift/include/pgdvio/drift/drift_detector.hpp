#pragma once
// Graph-based drift detection (Sec. III-F, Algorithm 1): the planes seen in the last frames (the
// local map) and the rest of the plane map (the global map) are two graphs of plane patches;
// graph matching finds a configuration of the global map that the local one repeats ("ghosts"),
// which the de-drift update then pulls together.
//
//   DriftDetector detector(options);
//   DriftCheckCounts counts;
//   if (auto det = detector.detect(local, global, up_G, &counts)) ... det->pairs ...
//
// The interface below is what the estimator uses; the graph, the relations and the matchers
// behind it live in the other headers of this folder.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pgdvio/drift/drift_detector_options.hpp"
#include "pgdvio/drift/plane_patch.hpp"

namespace pgdvio {

/// Counts of what each step of Algorithm 1 turned away, for the summary.
struct DriftCheckCounts {
  long attempts = 0;          ///< detect() calls
  long too_few_local = 0;     ///< fewer local planes than needed
  long no_candidates = 0;     ///< the unary check left too few candidate matches
  long matcher_empty = 0;     ///< graph matching returned too few matches
  long overlap = 0;           ///< the overlap check rejected the configuration
  long binary = 0;            ///< the binary check left too few matches
  long unconstrained = 0;     ///< the survivors leave a direction of the correction free
  long accepted = 0;          ///< detections
  long degenerate_patches = 0;  ///< patches left out for fewer than 3 hull corners
  /// patches left out as fits to a curved surface (curved_surface_check.hpp), local and global
  long curved_facets = 0;
};

/// How close an accepted detection came to each threshold of Algorithm 1: the largest value over
/// its pairs (unary) or pairs of pairs (binary), in the units of the option it is compared with.
struct DriftMargins {
  double unary_angle_deg = 0.0;    ///< θ between a local and its map plane (unary_angle_deg)
  double unary_distance = 0.0;     ///< d between them, m (unary_distance)
  double edge_angle_deg = 0.0;     ///< Δθ of matched edges (binary_angle_deg)
  double edge_distance = 0.0;      ///< Δd of matched edges, m (binary_distance)
  double edge_overlap = 0.0;       ///< Δo of matched edges as lengths, m (binary_overlap)
  double yaw_deg = 0.0;            ///< a match's yaw against the median (binary_yaw_deg)
};

/// One accepted detection: local (drifting) plane id → global (reference) plane id.
struct DriftDetection {
  std::vector<std::pair<long, long>> pairs;
  double overlap_ratio = 0.0;  ///< o_AM / (a_A + a_M − o_AM) of the matched sets on the ground
  double score = 0.0;          ///< the matcher's objective at its solution
  /// The survivors' information on the second-weakest direction of the yaw + translation
  /// correction (constraint_check.hpp), unitless
  double information = 0.0;
  /// ... and on the weakest (0 along the walls of a corridor)
  double weakest_information = 0.0;
  DriftMargins margins;  ///< the largest value each check saw among the accepted pairs
};

class DriftDetector {
 public:
  explicit DriftDetector(const DriftDetectorOptions& options);
  ~DriftDetector();
  /// Algorithm 1 on the local patches (planes seen in the last frames, as seen now) against the
  /// global ones (the rest of the map). `up_G` is the unit vector against gravity in {G}, for the
  /// overlap check on the ground plane. nullopt: no drift found (`counts` says which step).
  std::optional<DriftDetection> detect(const std::vector<PlanePatch>& local,
                                       const std::vector<PlanePatch>& global, const Vec3& up_G,
                                       DriftCheckCounts* counts = nullptr) const;

  const DriftDetectorOptions& options() const { return options_; }

 private:
  DriftDetectorOptions options_;
};

}  // namespace pgdvio
