// The tracker as the tests of one mechanism build on it: frame-to-frame KLT with no reference
// alignment, no anchor and no crease check, whatever TrackerOptions' defaults are. A test turns on
// what it tests, so that a change of the defaults does not change what it measures.
#pragma once

#include "pgdvio/points/point_tracker.hpp"

namespace pgdvio::testing {

inline TrackerOptions plain_tracker(TrackerOptions o = {}) {
  o.reference_align = false;
  o.reference_similarity = false;
  o.reference_scale = true;
  o.reference_anchor = false;
  o.anchor_klt_pixel = false;
  o.anchor_misses = 0;
  o.reanchor = false;
  o.anchor_max_age = 0;
  o.crease_anchor_only = true;
  o.crease_end_px = 0.0;
  o.max_window_crease = 0.0;
  o.max_window_crease_px = 0.0;
  return o;
}

/// The anchored tracker with both crease bounds in pixels (README, "Consistency": the rendered
/// NEES 5.80 / 2.11, off by default since it loses figure-eight at 160x120).
inline TrackerOptions anchored_tracker(TrackerOptions o = {}) {
  o = plain_tracker(o);
  o.reference_anchor = o.reference_similarity = o.reanchor = true;
  o.anchor_misses = 3;
  o.max_window_crease_px = 5.8;
  o.crease_end_px = 15.0;
  return o;
}

}  // namespace pgdvio::testing
