#include "pgdvio/points/feature_database.hpp"

#include <algorithm>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {

void FeatureDatabase::add(const FrameObservations& frame) {
  for (const PointObservation& o : frame.points) {
    FeatureTrack& track = tracks_[o.id];
    track.id = o.id;
    PGDVIO_ASSERT(track.times.empty() || track.times.back() < frame.t);
    track.times.push_back(frame.t);
    track.observations.push_back(o);
  }
}

const FeatureTrack* FeatureDatabase::find(FeatureId id) const {
  const auto it = tracks_.find(id);
  return it == tracks_.end() ? nullptr : &it->second;
}

std::vector<FeatureId> FeatureDatabase::lost_at(Timestamp t) const {
  std::vector<FeatureId> ids;
  for (const auto& [id, track] : tracks_)
    if (track.last_seen() < t) ids.push_back(id);
  return ids;
}

std::vector<FeatureId> FeatureDatabase::seen_at(Timestamp t, size_t min_length) const {
  std::vector<FeatureId> ids;
  for (const auto& [id, track] : tracks_)
    if (track.last_seen() == t && track.size() >= min_length) ids.push_back(id);
  return ids;
}

void FeatureDatabase::erase(FeatureId id) { tracks_.erase(id); }

void FeatureDatabase::erase_before(Timestamp t) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    FeatureTrack& track = it->second;
    const auto first_kept = std::lower_bound(track.times.begin(), track.times.end(), t);
    const auto n = first_kept - track.times.begin();
    track.times.erase(track.times.begin(), first_kept);
    track.observations.erase(track.observations.begin(), track.observations.begin() + n);
    it = track.times.empty() ? tracks_.erase(it) : std::next(it);
  }
}

}  // namespace pgdvio
