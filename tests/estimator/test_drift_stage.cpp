// The drift stage end to end on the plane stage: a room is mapped from the true pose, left unseen,
// then seen again from a pose that has drifted by 0.5 m and 5° of yaw. The walls come back as new
// landmarks (ghosts, too far from the old ones to associate); floor and ceiling, which a yaw and a
// horizontal shift leave in place, associate as before. The local and global maps must split
// that way, the de-drift update must bring the pose back, and the ghosts must be merged into the
// old walls, which then take the observations again. A stand-in for Algorithm 1 pairs the planes
// (it knows nothing the maps do not show: normals within 10°, the nearest distance).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <memory>
#include <set>
#include <vector>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/estimator/drift_stage.hpp"
#include "pgdvio/planes/plane_measurement.hpp"

namespace pgdvio {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kSigma = 0.01;  // m, per axis of an observed Π_C

std::vector<Vec3> room() {
  return {Vec3(0, 0, -1.5), Vec3(0, 0, 1.5), Vec3(-3, 0, 0), Vec3(5, 0, 0), Vec3(0, -2, 0), Vec3(0, 4, 0)};
}

/// Pairs each local patch with the global one of the closest distance among those whose normal is
/// within 10°; a detection needs 3 pairs.
std::optional<DriftDetection> stand_in(const std::vector<PlanePatch>& local, const std::vector<PlanePatch>& global,
                                       const Vec3&, DriftCheckCounts* counts) {
  ++counts->attempts;
  DriftDetection det;
  for (const PlanePatch& l : local) {
    const PlanePatch* best = nullptr;
    for (const PlanePatch& g : global)
      if (l.n.dot(g.n) > std::cos(10 * kDeg) && (!best || std::abs(l.d - g.d) < std::abs(l.d - best->d))) best = &g;
    if (best) det.pairs.emplace_back(l.id, best->id);
  }
  if (det.pairs.size() < 3) return std::nullopt;
  ++counts->accepted;
  return det;
}

/// The default global map: planes unseen for this many frames; the room is out of sight longer.
const int kRevisit = DriftSuppressionOptions{}.revisit_frames;
const int kUnseen = kRevisit + 2;

struct Rig {
  State state;
  PlaneUpdater planes;
  DriftStage drift;
  Mat3 R_GtoI_true = exp_so3(Vec3(0, 0, 30 * kDeg)).transpose();
  Vec3 p_IinG_true = Vec3(1.0, 1.0, 0.2);
  Timestamp t = 0;
  std::mt19937 rng{5};

  static StateOptions state_options() {
    StateOptions so;
    so.estimate_extrinsics = so.estimate_time_offset = false;
    return so;
  }
  static PlaneUpdaterOptions plane_options() {
    PlaneUpdaterOptions po;
    po.sigma_floor = 0.0;  // the observations' noise is exact here
    return po;
  }
  static DriftSuppressionOptions drift_options() {
    DriftSuppressionOptions d;
    d.every_frames = 1;
    return d;
  }
  explicit Rig(const PlaneUpdaterOptions& po = plane_options(), DriftDetectFn detect = stand_in)
      : state(state_options(), SensorCalibration{}), planes(po), drift(drift_options(), std::move(detect)) {}
  double half_width = 0.5;  ///< half the side of each observed patch (a square about Π_C), m
  /// The room is moved by this in {G} (the true pose with it: `place_room`), m.
  Vec3 room_offset = Vec3::Zero();
  std::set<std::size_t> hidden;  ///< planes of room(), by index, that frames do not see
  void place_room(const Vec3& offset) {
    p_IinG_true += offset - room_offset;
    room_offset = offset;
  }
  /// A plane of room(), moved by room_offset (closest-point form, d ≥ 0).
  Vec3 placed(const Vec3& Pi) const {
    Vec3 n = Pi.normalized();
    double d = Pi.norm() + n.dot(room_offset);
    if (d < 0.0) {
      n = -n;
      d = -d;
    }
    return n * d;
  }

  /// A frame at the IMU estimate `x` (a new clone); the room seen from the true pose when `see`.
  PlaneUpdateStats frame(bool see, bool* detected = nullptr) {
    t += 100'000'000;
    state.clone(t);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::vector<PlaneObservation> obs;
    const SensorCalibration calib;
    const std::vector<Vec3> planes_in_room = room();
    for (std::size_t i = 0; i < planes_in_room.size(); ++i) {
      if (!see) break;
      if (hidden.count(i)) continue;
      const Vec3 Pi = placed(planes_in_room[i]);
      PlaneObservation p;
      p.Pi_C = predict_plane(R_GtoI_true, p_IinG_true, calib.R_ItoC, calib.p_IinC, Pi) +
               kSigma * Vec3(n01(rng), n01(rng), n01(rng));
      p.d = p.Pi_C.norm();
      p.n = p.Pi_C / p.d;
      p.cov_Pi = kSigma * kSigma * Mat3::Identity();
      p.area = 3.0;
      p.axis_u = p.n.unitOrthogonal();
      p.axis_v = p.n.cross(p.axis_u);
      const double h = half_width;
      p.hull = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
      obs.push_back(p);
    }
    const PlaneUpdateStats s = planes.update(state, obs, t);
    const bool d = drift.run(state, planes, t);
    if (detected) *detected = d;
    while (state.clones().size() > 11) state.marginalize_clone(*state.oldest_clone());
    return s;
  }
  void set_pose(const Mat3& R_GtoI, const Vec3& p_IinG, double sigma_yaw, double sigma_p) {
    ImuState x = state.imu();
    x.R_GtoI = R_GtoI;
    x.p_IinG = p_IinG;
    state.set_imu(x);
    Vec15 sd;
    sd << 0.01, 0.01, sigma_yaw, Vec3::Constant(sigma_p), Vec3::Constant(0.1), Vec3::Constant(1e-3),
        Vec3::Constant(1e-2);
    state.set_imu_covariance(sd.array().square().matrix().asDiagonal());
  }
};

TEST(DriftStage, GhostWallsAreDetectedCorrectedAndMerged) {
  Rig rig;
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
  for (int k = 0; k < 6; ++k) rig.frame(true);
  ASSERT_EQ(rig.state.planes().size(), 6u);
  const std::set<long> old_ids = [&] {
    std::set<long> ids;
    for (const auto& [id, p] : rig.state.planes()) ids.insert(id);
    return ids;
  }();
  // The room out of sight: not local any more, and long enough to be a revisit's reference.
  for (int k = 0; k < kUnseen; ++k) rig.frame(false);
  EXPECT_TRUE(rig.planes.local_map(rig.state, 10).empty());
  EXPECT_EQ(rig.planes.global_map(rig.state, kRevisit).size(), 6u);

  // Drifted by 5° of yaw about the IMU and 0.5 m: R_ItoG = R_T R_ItoG,true, p = R_T p_true + t.
  const Mat3 R_T = exp_so3(Vec3(0, 0, 5 * kDeg));
  const Vec3 t_T = (Mat3::Identity() - R_T) * rig.p_IinG_true + Vec3(0.4, -0.3, 0.0);
  rig.set_pose(rig.R_GtoI_true * R_T.transpose(), R_T * rig.p_IinG_true + t_T, 6 * kDeg, 0.4);
  bool detected = false;
  int frames = 0;
  while (!detected && frames < 10) {
    // Before the walls return as landmarks, the local map is the floor and ceiling only.
    const std::vector<MapPlane> local = rig.planes.local_map(rig.state, 10);
    for (const MapPlane& m : local) {
      if (old_ids.count(m.id)) {
        EXPECT_GT(std::abs(m.n.z()), 0.99) << "old plane " << m.id << " local";
      }
    }
    rig.frame(true, &detected);
    ++frames;
  }
  ASSERT_TRUE(detected);
  ASSERT_EQ(rig.drift.log().detections.size(), 1u);
  const DriftRecord& d = rig.drift.log().detections[0];
  EXPECT_EQ(d.pairs.size(), 4u);  // the four walls
  for (const auto& [l, g] : d.pairs) {
    EXPECT_FALSE(old_ids.count(l)) << l;
    EXPECT_TRUE(old_ids.count(g)) << g;
    // The pair is one wall: the ghost's first estimate was the old wall moved by the drift.
    // plane_map() returns a copy: keep it while `ghost` points into it.
    const std::vector<MapPlane> map = rig.planes.plane_map(rig.state);
    const MapPlane* ghost = nullptr;
    for (const MapPlane& m : map)
      if (m.id == l) ghost = &m;
    ASSERT_NE(ghost, nullptr);
    EXPECT_EQ(ghost->merged_into, g);
  }
  const double moved = d.translation_m;
  std::printf("detection after %d frames: pose moved %.3f m, %.2f deg\n", frames, moved, d.rotation_deg);
  EXPECT_NEAR(moved, 0.5, 0.1);
  EXPECT_NEAR(d.rotation_deg, 5.0, 0.5);
  EXPECT_LT((rig.state.imu().p_IinG - rig.p_IinG_true).norm(), 0.03);
  EXPECT_LT(log_so3(rig.state.imu().R_GtoI * rig.R_GtoI_true.transpose()).norm(), 0.3 * kDeg);

  // The next update marginalizes the ghosts; the old walls take the observations again.
  int merged = 0, added = 0;
  for (int k = 0; k < 5; ++k) {
    const PlaneUpdateStats s = rig.frame(true);
    merged += s.merged;
    added += s.added;
    EXPECT_EQ(s.associated, 6);  // every plane goes to an old landmark ...
    EXPECT_EQ(s.candidates, 0);  // ... and none starts a new one
  }
  EXPECT_EQ(merged, 4);
  EXPECT_EQ(added, 0);  // no new ghost
  std::set<long> in_state;
  for (const auto& [id, p] : rig.state.planes()) in_state.insert(id);
  EXPECT_EQ(in_state, old_ids);
  int merged_in_map = 0;
  for (const MapPlane& m : rig.planes.plane_map(rig.state)) {
    if (m.merged_into >= 0) {
      ++merged_in_map;
      EXPECT_FALSE(m.in_state);
    }
  }
  EXPECT_EQ(merged_in_map, 4);
  EXPECT_EQ(rig.drift.log().detections.size(), 1u);  // the merged ghosts are not matched again
}

TEST(DriftStage, MarginalizedReferencesAreFixedAndTakenOverByTheGhosts) {
  // The room is marginalized while out of sight (8 frames unseen, never permanent), so all six
  // planes come back as new landmarks and the references are the marginalized ones.
  PlaneUpdaterOptions po = Rig::plane_options();
  po.marginalize_after_frames = 8;
  po.permanent_observations = 1000;
  Rig rig(po);
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
  for (int k = 0; k < 6; ++k) rig.frame(true);
  for (int k = 0; k < kUnseen; ++k) rig.frame(false);
  ASSERT_TRUE(rig.state.planes().empty());
  const std::vector<MapPlane> retired = rig.planes.plane_map(rig.state);
  ASSERT_EQ(retired.size(), 6u);
  const Mat3 R_T = exp_so3(Vec3(0, 0, 5 * kDeg));
  const Vec3 t_T = (Mat3::Identity() - R_T) * rig.p_IinG_true + Vec3(0.4, -0.3, 0.0);
  rig.set_pose(rig.R_GtoI_true * R_T.transpose(), R_T * rig.p_IinG_true + t_T, 6 * kDeg, 0.4);
  bool detected = false;
  for (int k = 0; k < 10 && !detected; ++k) rig.frame(true, &detected);
  ASSERT_TRUE(detected);
  const DriftRecord& d = rig.drift.log().detections[0];
  EXPECT_EQ(d.pairs.size(), 6u);
  EXPECT_LT((rig.state.imu().p_IinG - rig.p_IinG_true).norm(), 0.03);
  EXPECT_LT(log_so3(rig.state.imu().R_GtoI * rig.R_GtoI_true.transpose()).norm(), 0.3 * kDeg);
  // The references did not move; each is now listed (once) as merged into its ghost, which stays.
  const auto find = [](const std::vector<MapPlane>& map, long id) {
    const auto it = std::find_if(map.begin(), map.end(), [&](const MapPlane& m) { return m.id == id; });
    return it == map.end() ? nullptr : &*it;
  };
  const std::vector<MapPlane> map_after = rig.planes.plane_map(rig.state);
  for (const auto& [l, g] : d.pairs) {
    ASSERT_NE(rig.state.plane(l), nullptr);
    const MapPlane* m = find(map_after, g);
    const MapPlane* r = find(retired, g);
    ASSERT_NE(m, nullptr) << g;
    ASSERT_NE(r, nullptr) << g;
    EXPECT_EQ(std::count_if(map_after.begin(), map_after.end(), [&](const MapPlane& x) { return x.id == g; }), 1);
    EXPECT_EQ(m->merged_into, l);
    EXPECT_FALSE(m->in_state);
    EXPECT_EQ((m->n * m->d - r->n * r->d).norm(), 0.0);
  }
  EXPECT_TRUE(rig.planes.global_map(rig.state, 10).empty());
  for (int k = 0; k < 5; ++k) {
    const PlaneUpdateStats s = rig.frame(true);
    EXPECT_EQ(s.associated, 6);
    EXPECT_EQ(s.candidates, 0);
  }
  EXPECT_EQ(rig.drift.log().detections.size(), 1u);  // a reference is applied once
}

TEST(DriftStage, APlaneSeenAMomentAgoIsNoReference) {
  // The room out of sight for 12 frames only, then seen again drifted: its walls return as
  // ghosts, yet they are matched only once the old walls have been unseen for `revisit_frames`.
  Rig rig;
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
  for (int k = 0; k < 6; ++k) rig.frame(true);
  for (int k = 0; k < 12; ++k) rig.frame(false);
  EXPECT_EQ(rig.planes.global_map(rig.state, 10).size(), 6u);  // the paper's global map holds them
  EXPECT_TRUE(rig.planes.global_map(rig.state, kRevisit).empty());
  // The old walls are recent, so a ghost within the duplicate fusion's gates (0.3 m) would be
  // fused with its wall at once: the drift puts every ghost 0.44-0.52 m from its wall at the view
  // (the 0.5 m shift of the other tests leaves the walls facing ±y 0.29 and 0.31 m off there, and
  // with `duplicate_distance_at_patches` two of them were fused).
  const Mat3 R_T = exp_so3(Vec3(0, 0, 5 * kDeg));
  const Vec3 t_T = (Mat3::Identity() - R_T) * rig.p_IinG_true + Vec3(0.5, -0.45, 0.0);
  rig.set_pose(rig.R_GtoI_true * R_T.transpose(), R_T * rig.p_IinG_true + t_T, 6 * kDeg, 0.4);
  bool detected = false;
  int seen = 0;
  while (!detected && seen < kRevisit) {
    rig.frame(true, &detected);
    ++seen;
  }
  ASSERT_TRUE(detected);
  // The old walls were last updated in frame 6; the detection runs in frame 6 + kRevisit.
  EXPECT_EQ(6 + 12 + seen, 6 + kRevisit);
  EXPECT_EQ(rig.drift.log().detections[0].pairs.size(), 4u);
}

TEST(DriftStage, ADuplicateOfAPlaneSeenAMomentAgoIsFusedWithIt) {
  // The room tracked, then the estimate jumps 0.25 m along x (the pose's σ says 0.4 m): the walls
  // facing ±x no longer pass the association gate (0.15 m) and start second landmarks while the
  // first ones were seen a frame ago. The drift stage fuses each pair (Π_a − Π_b = 0), which
  // pulls the pose back, and merges the newer into the older.
  Rig rig;
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
  for (int k = 0; k < 6; ++k) rig.frame(true);
  ASSERT_EQ(rig.state.planes().size(), 6u);
  std::set<long> old_ids;
  for (const auto& [id, p] : rig.state.planes()) old_ids.insert(id);
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true + Vec3(0.25, 0.0, 0.0), 1e-3, 0.4);
  long added = 0;
  for (int k = 0; k < 8; ++k) added += rig.frame(true).added;
  EXPECT_EQ(added, 2);  // the two walls facing ±x, entered again
  EXPECT_EQ(rig.drift.log().duplicates_merged, 2);
  EXPECT_TRUE(rig.drift.log().detections.empty());  // no drift detection: no global map
  const double err = (rig.state.imu().p_IinG - rig.p_IinG_true).norm();
  std::printf("pose error after the fusion %.4f m (0.25 m before)\n", err);
  EXPECT_LT(err, 0.03);
  // The newer landmarks are merged into the older ones and leave the state.
  std::set<long> in_state;
  for (const auto& [id, p] : rig.state.planes()) in_state.insert(id);
  EXPECT_EQ(in_state, old_ids);
  int merged = 0;
  for (const MapPlane& m : rig.planes.plane_map(rig.state))
    if (m.merged_into >= 0) {
      ++merged;
      EXPECT_TRUE(old_ids.count(m.merged_into)) << m.id;
      EXPECT_FALSE(old_ids.count(m.id)) << m.id;
    }
  EXPECT_EQ(merged, 2);
}

TEST(DriftStage, ARoomThirtyMetresOutIsNotEnteredAgainWhenTheYawIsOneDegreeOff) {
  // The room 30 m along x from the origin of {G}, mapped from the true pose; then the estimate is
  // turned 1° about the IMU (σ 2°) and only the floor, the ceiling and the walls facing ±y are in
  // view. At the views those walls are where their landmarks are (the turn moves a patch 3 m away
  // by 5 cm along it): they associate and their updates take the yaw back. About the origin of
  // {G} they are 30·sin 1° = 0.52 m from their landmarks, past the 0.15 m gate: the old
  // association (`distance_at_patch: false`) entered them again.
  for (const bool at_patch : {true, false}) {
    PlaneUpdaterOptions po = Rig::plane_options();
    po.distance_at_patch = at_patch;
    Rig rig(po);
    rig.place_room(Vec3(30.0, 0.0, 0.0));
    rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
    for (int k = 0; k < 6; ++k) rig.frame(true);
    ASSERT_EQ(rig.state.planes().size(), 6u);
    rig.hidden = {2, 3};  // the walls facing ±x
    const Mat3 R_T = exp_so3(Vec3(0, 0, 1 * kDeg));
    rig.set_pose(rig.R_GtoI_true * R_T.transpose(), rig.p_IinG_true, 2 * kDeg, 1e-3);
    long added = 0;
    for (int k = 0; k < 8; ++k) added += rig.frame(true).added;
    const double yaw_deg = log_so3(rig.state.imu().R_GtoI * rig.R_GtoI_true.transpose()).norm() / kDeg;
    std::printf("%s: %ld landmarks added, yaw error %.3f deg (1 before)\n",
                at_patch ? "gap at the patch" : "gap about the origin", added, yaw_deg);
    if (at_patch) {
      EXPECT_EQ(added, 0);
      EXPECT_EQ(rig.state.planes().size(), 6u);
      EXPECT_LT(yaw_deg, 0.3);
    } else {
      EXPECT_GE(added, 2);  // both walls at least (6 here: copies of copies as the yaw moves)
    }
  }
}

TEST(DriftStage, DuplicatesAreLeftAloneWhenTurnedOff) {
  // The same jump without the fusion: the second landmarks stay and so does the pose's error.
  DriftSuppressionOptions d = Rig::drift_options();
  d.merge_duplicates = false;
  Rig rig;
  rig.drift = DriftStage(d, stand_in);
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
  for (int k = 0; k < 6; ++k) rig.frame(true);
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true + Vec3(0.25, 0.0, 0.0), 1e-3, 0.4);
  for (int k = 0; k < 8; ++k) rig.frame(true);
  EXPECT_EQ(rig.drift.log().duplicates_merged, 0);
  EXPECT_EQ(rig.state.planes().size(), 8u);
  EXPECT_GT((rig.state.imu().p_IinG - rig.p_IinG_true).norm(), 0.2);
}

TEST(DriftStage, TheDetectorFindsTheGhostRoom) {
  // The same ghost with Algorithm 1 itself (default options) instead of the stand-in, on patches
  // of 2 m x 2 m about each plane's closest point to the camera.
  DriftSuppressionOptions o = Rig::drift_options();
  auto detector = std::make_shared<DriftDetector>(o.detector);
  Rig rig(Rig::plane_options(), [detector](const std::vector<PlanePatch>& l, const std::vector<PlanePatch>& g,
                                           const Vec3& up, DriftCheckCounts* c) { return detector->detect(l, g, up, c); });
  rig.half_width = 1.0;
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
  for (int k = 0; k < 6; ++k) rig.frame(true);
  for (int k = 0; k < kUnseen; ++k) rig.frame(false);
  const Mat3 R_T = exp_so3(Vec3(0, 0, 5 * kDeg));
  const Vec3 t_T = (Mat3::Identity() - R_T) * rig.p_IinG_true + Vec3(0.4, -0.3, 0.0);
  rig.set_pose(rig.R_GtoI_true * R_T.transpose(), R_T * rig.p_IinG_true + t_T, 6 * kDeg, 0.4);
  bool detected = false;
  for (int k = 0; k < 10 && !detected; ++k) rig.frame(true, &detected);
  const DriftCheckCounts& c = rig.drift.log().checks;
  std::printf("attempts %ld: too few %ld, no candidates %ld, matcher %ld, overlap %ld, binary %ld, accepted %ld\n",
              c.attempts, c.too_few_local, c.no_candidates, c.matcher_empty, c.overlap, c.binary, c.accepted);
  ASSERT_TRUE(detected);
  const DriftRecord& d = rig.drift.log().detections[0];
  EXPECT_GE(d.pairs.size(), 3u);
  EXPECT_LT((rig.state.imu().p_IinG - rig.p_IinG_true).norm(), 0.05);
}

TEST(DriftStage, NormalSpreadIsTheAngleOfTheMeanResultant) {
  // 21 normals 1° apart from −10° to +10° about z (a cylinder's facet seen along an arc of views):
  // acos(R̄) is very nearly their rms angle about the mean, √(Σ k² / 21) = √(770 / 21) = 6.06°.
  Vec3 sum = Vec3::Zero();
  double mean_cos = 0.0;
  for (int k = -10; k <= 10; ++k) {
    sum += exp_so3(Vec3(0, 0, k * kDeg)) * Vec3::UnitX();
    mean_cos += std::cos(k * kDeg) / 21.0;
  }
  EXPECT_NEAR(normal_spread_deg(sum, 21), std::acos(mean_cos) / kDeg, 1e-9);
  EXPECT_NEAR(normal_spread_deg(sum, 21), std::sqrt(770.0 / 21.0), 0.01);
  EXPECT_EQ(normal_spread_deg(Vec3::UnitX(), 1), 0.0);
  EXPECT_EQ(normal_spread_deg(2.0 * Vec3::UnitX(), 2), 0.0);
}

TEST(DriftStage, ARoomOfPlanesSpreadsByItsNoiseOnly) {
  // The walls seen 6 times with σ = kSigma per axis of Π_C at ~1-3 m: their normals spread by
  // about kSigma / d rad, far below the stage's 2° bound.
  Rig rig;
  rig.set_pose(rig.R_GtoI_true, rig.p_IinG_true, 1e-3, 1e-3);
  for (int k = 0; k < 6; ++k) rig.frame(true);
  const std::vector<MapPlane> map = rig.planes.plane_map(rig.state);
  ASSERT_EQ(map.size(), 6u);
  for (const MapPlane& m : map) {
    EXPECT_GT(m.normal_spread_deg, 0.0) << m.id;
    EXPECT_LT(m.normal_spread_deg, 3.0 * kSigma / m.d / kDeg) << m.id;
  }
}

TEST(DriftStage, PatchHullIsCounterClockwiseAboutTheNormalWithItsArea) {
  MapPlane m;
  m.n = Vec3(0, 0, 1);
  m.d = 2.0;
  m.outline = {Vec3(0, 0, 2), Vec3(0, 1, 2), Vec3(2, 1, 2), Vec3(2, 0, 2)};  // clockwise about +z
  const PlanePatch p = to_patch(m);
  EXPECT_NEAR(p.area, 2.0, 1e-12);
  double s = 0.0;
  for (std::size_t i = 0; i < p.hull.size(); ++i) s += m.n.dot(p.hull[i].cross(p.hull[(i + 1) % p.hull.size()]));
  EXPECT_GT(s, 0.0);
}

}  // namespace
}  // namespace pgdvio
