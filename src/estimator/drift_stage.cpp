#include "pgdvio/estimator/drift_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/patch_relations.hpp"

namespace pgdvio {

namespace {

/// Gravity is (0, 0, −g) in {G} (docs/conventions.md): up is +z.
const Vec3 kUpG = Vec3::UnitZ();

/// The mean of a patch's corners (a point on it), or the origin of {G} for a patch without any.
Vec3 corner_mean(const PlanePatch& p) {
  Vec3 x = Vec3::Zero();
  for (const Vec3& c : p.hull) x += c;
  return p.hull.empty() ? x : Vec3(x / static_cast<double>(p.hull.size()));
}

}  // namespace

PlanePatch to_patch(const MapPlane& m) {
  PlanePatch p;
  p.id = m.id;
  p.n = m.n;
  p.d = m.d;
  p.hull = m.outline;
  // Twice the signed area about n (the shoelace sum of x_i × x_i+1 on n): negative when clockwise.
  double twice_area = 0.0;
  for (std::size_t i = 0; i < p.hull.size(); ++i)
    twice_area += m.n.dot(p.hull[i].cross(p.hull[(i + 1) % p.hull.size()]));
  if (twice_area < 0.0) std::reverse(p.hull.begin(), p.hull.end());
  p.area = 0.5 * std::abs(twice_area);
  return p;
}

DriftStage::DriftStage(const DriftSuppressionOptions& options, DriftDetectFn detect)
    : options_(options), detect_(std::move(detect)) {
  PGDVIO_ASSERT(options_.every_frames >= 1 && options_.local_frames >= 1);
  PGDVIO_ASSERT(options_.revisit_frames >= options_.local_frames);
}

bool DriftStage::run(State& state, PlaneUpdater& planes, Timestamp t) {
  if (++frame_ % options_.every_frames != 0 || !detect_) return false;
  const auto t0 = std::chrono::steady_clock::now();
  const bool applied = detect_and_update(state, planes, t);
  if (options_.merge_duplicates) log_.duplicates_merged += merge_duplicates(state, planes);
  log_.ms.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  return applied;
}

bool DriftStage::detect_and_update(State& state, PlaneUpdater& planes, Timestamp t) {
  // Fewer local planes than the detector needs (the paper's 3) are counted by the detector.
  std::vector<MapPlane> local = planes.local_map(state, options_.local_frames);
  std::vector<MapPlane> global = planes.global_map(state, options_.revisit_frames);
  const auto curved = [&](const MapPlane& m) { return m.normal_spread_deg > options_.max_normal_spread_deg; };
  log_.curved_planes += std::count_if(local.begin(), local.end(), curved);
  std::erase_if(local, curved);
  std::erase_if(global, curved);
  std::vector<PlanePatch> local_p, global_p;
  for (const MapPlane& m : local) local_p.push_back(to_patch(m));
  for (const MapPlane& m : global) global_p.push_back(to_patch(m));
  const std::optional<DriftDetection> det = detect_(local_p, global_p, kUpG, &log_.checks);
  if (!det) return false;

  // Π_r is the reference's value now: its estimate if it is in the state, its last one if not.
  std::map<long, const MapPlane*> reference;
  for (const MapPlane& m : global) reference[m.id] = &m;
  std::vector<long> moving;
  for (const MapPlane& m : local) moving.push_back(m.id);
  std::vector<DeDriftPair> pairs;
  DriftRecord rec;
  rec.t = t;
  for (const auto& [l, g] : det->pairs) {
    const auto r = reference.find(g);
    if (r == reference.end() || std::find(moving.begin(), moving.end(), l) == moving.end() || !state.plane(l)) {
      ++log_.pairs_unusable;
      continue;
    }
    const MapPlane& ref = *r->second;
    pairs.push_back({l, ref.n * ref.d, ref.in_state ? ref.id : -1, ref.cov_Pi});
    rec.pairs.emplace_back(l, g);
  }
  const DeDriftResult res = de_drift_update(state, pairs, moving, kUpG, options_.update);
  if (res.gated) ++log_.gated;
  if (res.correction_gated) log_.correction_gated.emplace_back(t, res.correction_mahalanobis2);
  if (!res.applied) return false;
  for (const auto& [l, g] : rec.pairs) planes.merge(l, g);
  rec.translation_m = res.translation_m;
  rec.rotation_deg = res.rotation_deg;
  log_.detections.push_back(std::move(rec));
  return true;
}

int DriftStage::merge_duplicates(State& state, PlaneUpdater& planes) {
  // Both seen in the last revisit_frames (the planes neither map holds), each as its latest view.
  std::vector<MapPlane> recent = planes.local_map(state, options_.revisit_frames);
  std::erase_if(recent, [&](const MapPlane& m) { return m.normal_spread_deg > options_.max_normal_spread_deg; });
  std::sort(recent.begin(), recent.end(), [](const MapPlane& a, const MapPlane& b) { return a.id < b.id; });
  std::vector<PlanePatch> patch;
  for (const MapPlane& m : recent) patch.push_back(to_patch(m));
  const double cos_max = std::cos(options_.duplicate_angle_deg * M_PI / 180.0);
  std::vector<bool> used(recent.size(), false);
  int merged = 0;
  for (std::size_t a = 0; a < recent.size(); ++a) {
    for (std::size_t b = a + 1; b < recent.size() && !used[a]; ++b) {
      if (used[b] || patch[a].hull.size() < 3 || patch[b].hull.size() < 3) continue;
      // The closest-point form's normal is signed (it points away from the origin of {G}): one
      // plane gives one sign, the two faces of a wall between which the origin lies give two.
      if (recent[a].n.dot(recent[b].n) < cos_max) continue;
      // The offsets compared where the two views lie (about the origin of {G} they differ by
      // |x|·sin of the normals' angle far from where the run began), or about that origin.
      const Vec3 Pi_a = recent[a].n * recent[a].d, Pi_b = recent[b].n * recent[b].d;
      const double offset_gap =
          options_.duplicate_distance_at_patches
              ? std::max(plane_gap_at(Pi_a, Pi_b, corner_mean(patch[a])), plane_gap_at(Pi_a, Pi_b, corner_mean(patch[b])))
              : std::abs(recent[a].d - recent[b].d);
      if (offset_gap > options_.duplicate_distance) continue;
      const double theta = normal_angle(patch[a].n, patch[b].n);
      const double gap = patch_distance(patch[a], patch[b]);
      // The views must overlap on the plane (b projected onto a meets a), not only lie side by side.
      if (gap > options_.duplicate_distance ||
          projected_overlap(patch[b], patch[a], theta, gap, options_.detector.relations) <= 0.0)
        continue;
      const PlaneLandmark* pa = state.plane(recent[a].id);
      const PlaneLandmark* pb = state.plane(recent[b].id);
      if (!pa || !pb || !pa->var.active() || !pb->var.active()) continue;
      const std::vector<const Variable*> vars{&pa->var, &pb->var};
      // h = Π_a − Π_b, measured 0: r = Π_b − Π_a, H = [I, −I].
      MatX H(3, 6);
      H << Mat3::Identity(), -Mat3::Identity();
      const VecX r = pb->Pi_G - pa->Pi_G;
      const double s2 = options_.duplicate_sigma * options_.duplicate_sigma;
      const MatX S = H * state.covariance_of(vars) * H.transpose() + s2 * MatX::Identity(3, 3);
      if (r.dot(S.ldlt().solve(r)) > options_.duplicate_chi2) continue;
      state.update(vars, H, r, s2);
      planes.merge(recent[b].id, recent[a].id);  // the newer into the older
      used[a] = used[b] = true;
      ++merged;
    }
  }
  return merged;
}

}  // namespace pgdvio
