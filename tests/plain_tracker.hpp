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

}  // namespace pgdvio::testing
