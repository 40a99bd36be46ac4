#pragma once
// Track history: every observation of every feature, keyed by feature id, until the updater has
// used the feature or its oldest observations fall out of the clone window.
#include <cstddef>
#include <map>
#include <vector>

#include "pgdvio/core/time.hpp"
#include "pgdvio/points/point_tracker.hpp"

namespace pgdvio {

struct FeatureTrack {
  FeatureId id = 0;
  std::vector<Timestamp> times;             ///< camera-clock frame times, increasing
  std::vector<PointObservation> observations;  ///< one per entry of `times`
  Timestamp last_seen() const { return times.empty() ? 0 : times.back(); }
  size_t size() const { return times.size(); }
};

class FeatureDatabase {
 public:
  /// Appends one frame's observations (frames in time order).
  void add(const FrameObservations& frame);
  /// The track of `id`, or nullptr.
  const FeatureTrack* find(FeatureId id) const;
  /// Ids (ascending) of tracks not observed at time `t`, i.e. lost before that frame.
  std::vector<FeatureId> lost_at(Timestamp t) const;
  /// Ids (ascending) of tracks observed at `t` with at least `min_length` observations.
  std::vector<FeatureId> seen_at(Timestamp t, size_t min_length = 1) const;
  /// Forgets a feature entirely.
  void erase(FeatureId id);
  /// Drops observations older than `t` (e.g. of marginalized clones); empty tracks disappear.
  void erase_before(Timestamp t);
  size_t size() const { return tracks_.size(); }
  const std::map<FeatureId, FeatureTrack>& tracks() const { return tracks_; }

 private:
  std::map<FeatureId, FeatureTrack> tracks_;
};

}  // namespace pgdvio
