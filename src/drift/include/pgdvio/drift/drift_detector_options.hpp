#pragma once
// Thresholds of Algorithm 1 (Sec. III-F) and the settings of the graph and the matcher. The paper
// gives no values; the reasons for these are beside each field and in docs/drift.md.
//   unary   (weak: a plane under drift is off by the drift, and must stay a candidate)
//   overlap (the two configurations must cover much of the same ground)
//   binary  (strict: relations inside a rigidly drifted local map are those of the map)
#include <string>

#include "pgdvio/drift/affinity.hpp"
#include "pgdvio/drift/fgm_matcher.hpp"
#include "pgdvio/drift/patch_relations.hpp"
#include "pgdvio/drift/spectral_matcher.hpp"

namespace pgdvio {

struct DriftDetectorOptions {
  int min_local_planes = 3;        ///< fewer local planes: no detection (the paper's three), count
  /// Fewer candidate rows after the unary check, matches after FGM, or survivors of the binary
  /// check: no detection. Three non-parallel planes fix a pose; three is also the paper's minimum
  /// for the local map. count
  int min_matches = 3;
  /// δθ of the unary check, degrees. Weak: heading drift of a VIO over a loop stays within a few
  /// degrees; 15 also keeps a tilted fragment of a wall.
  double unary_angle_deg = 15.0;
  /// δd of the unary check, m: the largest drift that can be detected (minimum distance between
  /// the patches, so a large wall moved by 1 m along itself still counts as 0).
  double unary_distance = 1.0;
  /// δo of the unary check, m. The paper's "o_ij < δo" is read as a gap: the projection of local
  /// patch i onto global patch j overlaps it (o_ij ≥ 0) or misses it by less than this (−o_ij < δo).
  double unary_gap = 1.0;
  /// δo'': the matched sets' hulls on the ground must overlap by at least this IoU,
  /// o_AM / (a_A + a_M − o_AM), unitless, the map's hull counted inside the footprint of the local
  /// view (ground_overlap.hpp). A 6 × 5 m room moved by 0.5 m and turned 5° keeps 0.81; half of
  /// it is 0.5 off.
  double min_overlap_ratio = 0.5;
  /// δθ' of the binary check, degrees. With 1° of noise per plane the angle of a parallel pair
  /// (near 0) is Rayleigh with σ = √2°, tail exp(−δ²/4): 10 % of true parallel pairs beyond 3°,
  /// 0.2 % beyond 5° (docs/drift.md has what the noisy-ghost test measured).
  double binary_angle_deg = 5.0;
  double binary_distance = 0.15;   ///< δd' of the binary check, m (strict: a few σ of 1–5 cm planes)
  /// δo' of the binary check, m. The overlaps are compared as lengths: √o for an area (m²), the
  /// gap −o otherwise (drift_detector.cpp says why); 1° of normal noise moves √o of the walls and
  /// floors of a 6 × 5 m room by up to 0.1–0.3 m.
  double binary_overlap = 0.3;
  /// δψ' of the binary check, degrees (not in the paper): a match whose yaw (the angle about
  /// gravity from the local normal to the map's, planes steeper than 30°) is more than this from
  /// the matches' median yaw is rejected. A drift turns every plane by one yaw; with 1° of noise on
  /// each plane the yaw of a match has σ ≈ 1° (0.7° when one of the two is exact). On the office
  /// scene one wall of four paired with a landmark 3.3° off (the others within 0.2°) turned a
  /// correction by 2.5° where the estimate was 0.14° off.
  double binary_yaw_deg = 2.5;
  /// The constraint check (not in the paper): the surviving matches must fix two of the three
  /// directions a ghost shows a drift in, the yaw and the translation across gravity (the tracked
  /// floor holds the height; a corridor's walls fix the yaw and the translation across them): the
  /// middle eigenvalue of that information (constraint_check.hpp, unitless, a sum of squared
  /// direction cosines) at least this. 0.05 is one plane within 77° of the direction, the floor
  /// below which the de-drift alignment leaves a direction alone. Floors and table tops alone fix
  /// none; three faces facing ±y fix the yaw and y (a twin-rooms run: 1.9e-5 along x); the ghost
  /// of a room fixes all three (6.0 on the weakest).
  double min_correction_information = 0.05;
  /// The curved-surface check (not in the paper; curved_surface_check.hpp): a patch that crosses
  /// another of its map at an angle in [facet_min_angle_deg, facet_max_angle_deg] and lies over it
  /// (at least `facet_min_overlap` of the smaller one's projection on the other's hull) is a plane
  /// fit to a curved surface and is left out of matching. The fan of fits of a 0.25 m cylinder on
  /// twin-rooms at 640×480 differs by 5.6-22° between neighbours; two landmarks of one flat plane
  /// seen in the same frames differ by the fit's noise (about 1°). degrees
  double facet_min_angle_deg = 3.0;
  double facet_max_angle_deg = 30.0;  ///< degrees (beyond: a corner or an edge, not a tangent); 0 turns the check off
  double facet_max_distance = 0.05;   ///< the two patches touch or cross: 3D distance at most this, m
  double facet_min_overlap = 0.5;     ///< fraction of the smaller patch's projected area, unitless
  /// Of such a pair the smaller is a facet, and the larger too unless its area is more than this
  /// many times the smaller's: two fits of one surface from nearby views have similar extents,
  /// and a flat wall (15-74 m² on twin-rooms) that a fit of 0.4-2 m² crosses keeps its place.
  double facet_area_ratio = 2.0;
  std::string matcher = "fgm";     ///< "fgm" or "spectral"
  PatchRelationOptions relations;
  AffinityOptions affinity;
  FgmOptions fgm;
  SpectralOptions spectral;

  template <class V>
  void visit(V& v) {
    v("min_local_planes", min_local_planes, "fewer local planes than this: no detection");
    v("min_matches", min_matches, "fewer candidates, matches or surviving matches than this: no detection");
    v("unary_angle_deg", unary_angle_deg, "unary check: angle between a local and a global normal, degrees");
    v("unary_distance", unary_distance, "unary check: minimum distance between a local and a global patch, m");
    v("unary_gap", unary_gap, "unary check: in-plane gap of a local patch projected on a global one, m");
    v("min_overlap_ratio", min_overlap_ratio, "overlap check: IoU of the matched sets' hulls on the ground");
    v("binary_angle_deg", binary_angle_deg, "binary check: difference of matched edges' angles, degrees");
    v("binary_distance", binary_distance, "binary check: difference of matched edges' distances, m");
    v("binary_overlap", binary_overlap, "binary check: difference of matched edges' overlaps as lengths (sqrt of areas, gaps), m");
    v("binary_yaw_deg", binary_yaw_deg, "binary check: a match's yaw about gravity against the matches' median, degrees");
    v("min_correction_information", min_correction_information, "constraint check: middle eigenvalue of the matched planes' information on the yaw + horizontal translation correction (sum of squared direction cosines): two of three directions fixed");
    v("facet_min_angle_deg", facet_min_angle_deg, "curved-surface check: smallest angle between two crossing, overlapping patches that makes them facets of a curved surface, degrees");
    v("facet_max_angle_deg", facet_max_angle_deg, "curved-surface check: largest such angle, degrees");
    v("facet_max_distance", facet_max_distance, "curved-surface check: the two patches touch or cross within this 3D distance, m");
    v("facet_min_overlap", facet_min_overlap, "curved-surface check: overlap as a fraction of the smaller patch's projected area");
    v("facet_area_ratio", facet_area_ratio, "curved-surface check: the larger patch of such a pair is a facet too unless its area is more than this many times the smaller's");
    v("matcher", matcher, "graph matcher: fgm or spectral");
    v.section("relations", relations);
    v.section("affinity", affinity);
    v.section("fgm", fgm);
    v.section("spectral", spectral);
  }
};

}  // namespace pgdvio
