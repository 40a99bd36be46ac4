// Algorithm 1 end to end: a ghost of a room is found with the right pairs; twin rooms 10 m apart
// are never matched; each check turns away what it should.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "pgdvio/core/options.hpp"
#include <boost/math/distributions/chi_squared.hpp>

#include "pgdvio/drift/constraint_check.hpp"
#include "pgdvio/drift/curved_surface_check.hpp"
#include "pgdvio/drift/patch_relations.hpp"
#include "pgdvio/drift/de_drift_update.hpp"
#include "pgdvio/drift/drift_detector.hpp"
#include "pgdvio/drift/ground_overlap.hpp"
#include "pgdvio/drift/unary_check.hpp"
#include "plane_scenes.hpp"
#include "run_detections.hpp"
#include "twin_rooms_run.hpp"

namespace pgdvio {
namespace {

const Vec3 kUp = Vec3::UnitZ();

// The local map: `room` as a ghost, moved by `R`, `t` about the room's centre, with ids + 1000.
std::vector<PlanePatch> ghost(const std::vector<PlanePatch>& room, const Mat3& R, const Vec3& t,
                              const Vec3& pivot = Vec3(3.0, 2.5, 0.0)) {
  std::vector<PlanePatch> out;
  for (const PlanePatch& p : room) {
    out.push_back(test::moved(p, R, t, pivot));
    out.back().id = p.id + 1000;
  }
  return out;
}

TEST(DriftDetector, FindsTheGhostOfARoomWithTheRightPairs) {
  long id = 1;
  const std::vector<PlanePatch> map = test::room(id, 0.0);
  const std::vector<PlanePatch> local = ghost(map, test::yaw(5.0), Vec3(0.5, 0.0, 0.0));
  const DriftDetector detector{DriftDetectorOptions{}};
  DriftCheckCounts n;
  const auto det = detector.detect(local, map, kUp, &n);
  ASSERT_TRUE(det.has_value()) << "unary " << n.no_candidates << " matcher " << n.matcher_empty << " overlap "
                               << n.overlap << " binary " << n.binary;
  EXPECT_EQ(n.accepted, 1);
  for (const auto& [l, g] : det->pairs) EXPECT_EQ(l, g + 1000);
  EXPECT_GE(det->pairs.size(), 0.9 * map.size());
  EXPECT_GT(det->overlap_ratio, 0.6);
  std::printf("ghost: %zu of %zu planes paired, overlap ratio %.3f, J %.2f, information %.2f\n", det->pairs.size(),
              map.size(), det->overlap_ratio, det->score, det->information);
}

TEST(DriftDetector, FindsTheGhostOfOneOfTheTwinRooms) {
  // The map of scenes/twin-rooms.yaml; the local planes are room A again, 0.5 m and 5° off, as
  // new planes: they must pair with room A, not with its twin.
  const std::vector<PlanePatch> map = test::twin_rooms();
  std::vector<PlanePatch> room_a;
  for (const PlanePatch& p : map)
    if ((p.hull[0].x() + p.hull[2].x()) / 2 < 6.5) room_a.push_back(p);
  const auto det = DriftDetector(DriftDetectorOptions{}).detect(ghost(room_a, test::yaw(5.0), Vec3(0.5, 0, 0)), map, kUp);
  ASSERT_TRUE(det.has_value());
  for (const auto& [l, g] : det->pairs) EXPECT_EQ(l, g + 1000);
  EXPECT_GE(det->pairs.size(), 0.9 * room_a.size());
}

TEST(DriftDetector, FindsANoisyGhostWithMissingPlanes) {
  long id = 1;
  const std::vector<PlanePatch> map = test::room(id, 0.0);
  std::mt19937 rng(17);
  std::vector<PlanePatch> local;
  for (const PlanePatch& p : ghost(map, test::yaw(-4.0), Vec3(-0.3, 0.4, 0.0)))
    if (p.id % 5 != 0) local.push_back(test::noisy(p, rng, 1.0, 0.01));
  DriftCheckCounts n;
  const auto det = DriftDetector(DriftDetectorOptions{}).detect(local, map, kUp, &n);
  ASSERT_TRUE(det.has_value());
  for (const auto& [l, g] : det->pairs) EXPECT_EQ(l, g + 1000);
  EXPECT_GE(det->pairs.size(), 0.8 * local.size());
}

// The local map of one room of the twin-rooms scene as seen now: its own planes (their ids are in
// the map too), perturbed, some missing, with a small drift. Nothing in the map is a ghost of it.
std::vector<PlanePatch> twin_local(const std::vector<PlanePatch>& map, bool room_b, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), coin(0.0, 1.0);
  const Mat3 R = test::yaw(2.0 * u(rng));
  const Vec3 t(0.2 * u(rng), 0.2 * u(rng), 0.0), pivot(room_b ? 13.0 : 3.0, 2.5, 0.0);
  std::vector<PlanePatch> local;
  for (const PlanePatch& p : map) {
    const double cx = (p.hull[0].x() + p.hull[2].x()) / 2;
    if ((cx > 8.0) != room_b || (cx > 6.0 && cx < 10.0) || coin(rng) < 0.2) continue;
    local.push_back(test::noisy(test::moved(p, R, t, pivot), rng, 1.0, 0.01));
  }
  return local;
}

// The map while the camera enters room B for the first time: room A and the corridor; room B's
// planes are all local (new ids, not in the map).
std::vector<PlanePatch> twin_map_before_b(const std::vector<PlanePatch>& map) {
  std::vector<PlanePatch> out;
  for (const PlanePatch& p : map)
    if ((p.hull[0].x() + p.hull[2].x()) / 2 < 10.0) out.push_back(p);
  return out;
}

TEST(DriftDetector, DoesNotFireOnTwinRooms) {
  const std::vector<PlanePatch> map = test::twin_rooms();
  std::mt19937 rng(1);
  const DriftDetector detector{DriftDetectorOptions{}};
  DriftCheckCounts n;
  EXPECT_FALSE(detector.detect(twin_local(map, true, rng), map, kUp, &n));
  EXPECT_FALSE(detector.detect(twin_local(map, false, rng), map, kUp, &n));
  EXPECT_FALSE(detector.detect(twin_local(map, true, rng), twin_map_before_b(map), kUp, &n));
  EXPECT_EQ(n.accepted, 0);
}

TEST(DriftDetector, NoFalseMatchOverAHundredPerturbedTwinRoomMaps) {
  DriftCheckCounts n;
  const DriftDetector detector{DriftDetectorOptions{}};
  for (int seed = 0; seed < 100; ++seed) {
    std::mt19937 rng(seed);
    std::vector<PlanePatch> map;
    for (const PlanePatch& p : test::twin_rooms()) map.push_back(test::noisy(p, rng, 1.0, 0.01));
    const bool room_b = seed % 2 == 0;
    const std::vector<PlanePatch> local = twin_local(map, room_b, rng);
    // Room B's planes against the whole map, and against the map of room A and the corridor only.
    const auto det = detector.detect(local, seed % 4 == 0 ? twin_map_before_b(map) : map, kUp, &n);
    EXPECT_FALSE(det.has_value()) << "seed " << seed << ": " << det->pairs.size() << " pairs";
  }
  std::printf("twin rooms, 100 maps: %ld attempts, %ld too few local, %ld no candidates, %ld matcher, "
              "%ld overlap, %ld binary, %ld accepted\n",
              n.attempts, n.too_few_local, n.no_candidates, n.matcher_empty, n.overlap, n.binary, n.accepted);
  EXPECT_EQ(n.accepted, 0);
}

// The patches of a real run as the detector gets them (area from the hull, as the drift stage does).
std::vector<PlanePatch> run_patches(const std::vector<test::RunPatch>& in) {
  std::vector<PlanePatch> out;
  for (const test::RunPatch& r : in) {
    PlanePatch p;
    p.id = r.id;
    p.n = Vec3(r.n[0], r.n[1], r.n[2]);
    p.d = r.d;
    for (std::size_t k = 0; k + 2 < r.hull.size(); k += 3) p.hull.emplace_back(r.hull[k], r.hull[k + 1], r.hull[k + 2]);
    double twice_area = 0.0;
    for (std::size_t i = 0; i < p.hull.size(); ++i) twice_area += p.n.dot(p.hull[i].cross(p.hull[(i + 1) % p.hull.size()]));
    p.area = 0.5 * std::abs(twice_area);
    out.push_back(p);
  }
  return out;
}

// The false detections of `pgdvio run --mode full` on scenes/twin-rooms.yaml (640×480, no drift),
// the patches as the detector got them. At 100.0 s: a table's side and two landmarks of a
// cabinet's front, all facing ±y (normals within 1°), paired with older landmarks of the same
// faces. With the map planes' whole outlines in the binary check, Algorithm 1 accepted exactly
// these pairs. Compared where the current view sees them, the table's side and the cabinet's
// front are 3.49 m apart in the view and 3.67 m on the map (the older landmark of the front
// covers 1.96 of the 2.33 m² seen now), beyond δd', and the binary check turns the set away.
// The three fix the yaw and the translation along y and nothing along x, as the walls of a
// corridor do, so the constraint check would have let them through (the update leaves x alone);
// the drift stage keeps these planes from the detector anyway (the references were seen a moment
// before: DriftStage.APlaneSeenAMomentAgoIsNoReference).
TEST(DriftDetector, TwinRoomsRunMatchOfParallelFacesFixesTheYawAndTheTranslationAcrossThem) {
  const std::vector<PlanePatch> local = run_patches(test::kTwinRooms100sLocal), map = run_patches(test::kTwinRooms100sMap);
  DriftCheckCounts n;
  EXPECT_FALSE(DriftDetector(DriftDetectorOptions{}).detect(local, map, kUp, &n));
  EXPECT_EQ(n.binary, 1) << "overlap " << n.overlap << " matcher " << n.matcher_empty;
  std::vector<const PlanePatch*> run_local;
  for (long id : {835L, 891L, 898L})
    for (const PlanePatch& p : local)
      if (p.id == id) run_local.push_back(&p);
  ASSERT_EQ(run_local.size(), 3u);
  const Vec3 eig = correction_information(run_local, kUp);
  std::printf("twin-rooms run, 100.0 s: the run's 3 local planes: information %.2f (weakest %.2e)\n", eig(1), eig(0));
  EXPECT_LT(eig(0), 1e-3);
  EXPECT_GE(eig(1), DriftDetectorOptions{}.min_correction_information);
}

// Planes that all face up (a floor, a table top, a shelf) fix none of the yaw and the horizontal
// translation: their ghost, moved across gravity, is turned away by the constraint check.
TEST(DriftDetector, ConstraintCheckRejectsAMatchOfHorizontalPlanesOnly) {
  std::vector<PlanePatch> map;
  const auto flat = [&](long id, double z, double x0, double y0, double x1, double y1) {
    PlanePatch p;
    p.id = id;
    p.n = Vec3::UnitZ();
    p.d = z;
    p.hull = {Vec3(x0, y0, z), Vec3(x1, y0, z), Vec3(x1, y1, z), Vec3(x0, y1, z)};
    p.area = (x1 - x0) * (y1 - y0);
    map.push_back(p);
  };
  flat(1, 0.05, 0.0, 0.0, 4.0, 3.0);
  flat(2, 0.75, 1.0, 1.0, 2.5, 1.8);
  flat(3, 1.40, 3.0, 0.2, 3.8, 1.2);
  DriftCheckCounts n;
  EXPECT_FALSE(DriftDetector(DriftDetectorOptions{}).detect(ghost(map, Mat3::Identity(), Vec3(0.2, 0.1, 0.0)), map, kUp, &n));
  EXPECT_EQ(n.unconstrained, 1) << "overlap " << n.overlap << " binary " << n.binary << " matcher " << n.matcher_empty;
}

// At 135.8 s: two plane fits to the facets of a cylinder (r = 0.25 m) and the table's side, all
// vertical, against older fits of the same faces (one of them 0.7 s old). The set fixes the yaw
// and the horizontal translation, and with the map planes' whole outlines the relations agreed
// within δθ', δd', δo': Algorithm 1 accepted exactly the run's pairs. What is wrong is the
// cylinder itself (fits whose normals turn with the viewpoint: the pairs' yaws differ by 4.7°,
// 0.1° and 2.0°). The curved-surface check now leaves the fits out of both maps: the two local
// ones cross each other at 5.7°, the map's fan holds a dozen at 6-27°. The table's side and the
// large walls the map's fits cross keep their place. Without the check, the binary check turns
// the run's match away (it compares the map planes where the view sees them, moved by the
// matches' median yaw, and asks the survivors to agree on that yaw).
TEST(DriftDetector, TwinRoomsRunMatchOfCylinderFacetsIsTurnedAway) {
  const std::vector<PlanePatch> local = run_patches(test::kTwinRooms135sLocal), map = run_patches(test::kTwinRooms135sMap);
  const auto flagged = [](const std::vector<PlanePatch>& v) {
    const std::vector<bool> f = curved_facets(v, DriftDetectorOptions{});
    std::vector<long> ids;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (f[k]) ids.push_back(v[k].id);
    return ids;
  };
  const std::vector<long> fl = flagged(local), fm = flagged(map);
  EXPECT_EQ(fl, (std::vector<long>{1328, 1335}));
  for (long id : {1318L, 591L}) EXPECT_NE(std::find(fm.begin(), fm.end(), id), fm.end()) << id;
  // The table's side (1331, and its older landmark 590) and the walls (20: 14.9 m², 640: 74 m²).
  for (long id : {590L, 20L, 640L}) EXPECT_EQ(std::find(fm.begin(), fm.end(), id), fm.end()) << id;
  DriftCheckCounts n;
  const auto det = DriftDetector(DriftDetectorOptions{}).detect(local, map, kUp, &n);
  EXPECT_EQ(n.curved_facets, static_cast<long>(fl.size() + fm.size()));
  if (det)
    for (const auto& [l, g] : det->pairs) EXPECT_TRUE(l != 1328 && l != 1335) << l << " -> " << g;

  DriftDetectorOptions off;
  off.facet_max_angle_deg = 0.0;
  DriftCheckCounts m;
  EXPECT_FALSE(DriftDetector(off).detect(local, map, kUp, &m));
  EXPECT_EQ(m.curved_facets, 0);
  EXPECT_EQ(m.binary, 1) << "overlap " << m.overlap << " matcher " << m.matcher_empty;
}

// A detection of a run with the IMU pose and its covariance then (run_detections.hpp).
struct RunDetection {
  const char* what;
  const std::vector<test::RunPatch>& local;
  const std::vector<test::RunPatch>& map;
  const double* pose;  // p_IinG, R_GtoI, covariance of [δθ, δp] (row-major)
  const std::vector<test::RunPi>& Pi;  // the paired local landmarks' Π in the state
  std::vector<std::pair<long, long>> pairs;  // what the run accepted
};

// The correction gate of the de-drift update (DeDriftOptions::correction_confidence) on a
// detection: the rigid alignment of the pairs' local planes onto their map planes, as the pose
// change it implies, against the run's pose covariance widened by κ; returns cᵀ (κ C)⁻¹ c. The
// alignment moves the local landmarks' estimates (not their latest views) onto the map planes.
double correction_gate_value(const RunDetection& r, const DriftDetection& det, const std::vector<PlanePatch>& map,
                             const DeDriftOptions& o) {
  std::vector<Vec3> from, to;
  for (const auto& [l, g] : det.pairs) {
    const auto pl = std::find_if(r.Pi.begin(), r.Pi.end(), [&](const test::RunPi& x) { return x.id == l; });
    const auto pg = std::find_if(map.begin(), map.end(), [&](const PlanePatch& p) { return p.id == g; });
    if (pl == r.Pi.end() || pg == map.end()) {
      ADD_FAILURE() << r.what << ": pair " << l << " -> " << g << " not in the run's data";
      return 0.0;
    }
    from.emplace_back(pl->Pi[0], pl->Pi[1], pl->Pi[2]);
    to.push_back(pg->n * pg->d);
  }
  const RigidMotion T = align_planes(from, to, kUp, o.max_align_iterations);
  const Vec3 p(r.pose[0], r.pose[1], r.pose[2]);
  const Mat3 R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.pose + 3);
  const Eigen::Matrix<double, 6, 6> P = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(r.pose + 12);
  const PoseCorrection pc = pose_correction(p, R, P, T, kUp);
  std::printf("%s: correction yaw %.2f deg, dp (%.3f, %.3f, %.3f) m; pose sigma yaw %.2f deg, x %.3f y %.3f m; "
              "c'C^-1c %.1f, /kappa %.1f\n",
              r.what, pc.c(0) * 180.0 / M_PI, pc.c(1), pc.c(2), pc.c(3), std::sqrt(pc.C(0, 0)) * 180.0 / M_PI,
              std::sqrt(pc.C(1, 1)), std::sqrt(pc.C(2, 2)), pc.mahalanobis2(1.0),
              pc.mahalanobis2(o.correction_covariance_scale));
  return pc.mahalanobis2(o.correction_covariance_scale);
}

// The detector as the run had it: `curved` false leaves the curved-surface check out, which came
// after these runs.
DriftDetection accepted_as_in_the_run(const RunDetection& r, const std::vector<PlanePatch>& local,
                                      const std::vector<PlanePatch>& map, bool curved = true) {
  DriftDetectorOptions o;
  if (!curved) o.facet_max_angle_deg = 0.0;
  DriftCheckCounts n;
  const auto det = DriftDetector(o).detect(local, map, kUp, &n);
  EXPECT_TRUE(det) << r.what << ": overlap " << n.overlap << " binary " << n.binary << " matcher " << n.matcher_empty;
  if (!det) return {};
  std::vector<std::pair<long, long>> pairs = det->pairs, expected = r.pairs;
  std::sort(pairs.begin(), pairs.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(pairs, expected) << r.what;
  const DriftMargins& m = det->margins;
  std::printf("%s: IoU %.2f; unary theta %.2f deg, d %.3f m; binary dtheta %.2f deg, dd %.3f m, do %.3f m, yaw %.2f deg\n",
              r.what, det->overlap_ratio, m.unary_angle_deg, m.unary_distance, m.edge_angle_deg, m.edge_distance,
              m.edge_overlap, m.yaw_deg);
  return *det;
}

// Twin-rooms at 640×480 (no drift) applied five false detections before the correction gate. The
// first two, as the detector got them: room B's planes of the second lap against those of the
// first, with fits to the cylinder's facets (no true plane: their normals follow the viewpoint)
// and, at 97 s, room B's back wall against the one landmark of the back walls of both rooms
// (coplanar, 4 m apart: the plane stage took the second for the first). Every check of Algorithm 1
// passes them well inside its thresholds (the printed margins), since what differs is within the
// weak unary window and the rigid relations agree. They ask for a correction of 0.7° / 0.05 m and
// 2.2° / 0.2 m where the filter's pose σ is 0.08° and 1 cm: far outside what the covariance
// allows, even widened by κ, and the gate refuses them.
TEST(DriftDetector, TwinRoomsRunMatchesPassAlgorithm1ButAskForACorrectionTheCovarianceRulesOut) {
  const DeDriftOptions o;
  const double gate = boost::math::quantile(boost::math::chi_squared(4), o.correction_confidence);
  const RunDetection runs[] = {
      {"twin-rooms 96.1 s", test::kTwinRooms96sLocal, test::kTwinRooms96sMap, test::kTwinRooms96sPose, test::kTwinRooms96sPi,
       {{542, 96}, {852, 97}, {853, 555}, {855, 111}, {856, 102}}},
      {"twin-rooms 97.1 s", test::kTwinRooms97sLocal, test::kTwinRooms97sMap, test::kTwinRooms97sPose, test::kTwinRooms97sPi,
       {{853, 98}, {861, 74}, {866, 120}, {869, 115}}},
  };
  for (const RunDetection& r : runs) {
    const std::vector<PlanePatch> local = run_patches(r.local), map = run_patches(r.map);
    const DriftDetection det = accepted_as_in_the_run(r, local, map, /*curved=*/false);
    EXPECT_GT(correction_gate_value(r, det, map, o), gate) << r.what;
  }
}

// The same two detections with the curved-surface check. The pairs that made them were fits to
// the cylinder of room B (no true plane by eval-map's rules; drift_revisit_diagnosis --accepted):
// 855 and 856 at 96.1 s cross at 8.7°, their map partners 111 and 102 at 9.6°; at 97.1 s the
// local 855/862 and 866/869 at 4.0° and 4.6°, the map's 112, 115, 120, 124 at 4-16°. The check
// leaves them out. At 97.1 s nothing is left to match (no candidates); at 96.1 s what is left is
// room B's wall and the two faces of its table against their landmarks of the first lap, the
// same true planes 0.000-0.055 m apart (a revisit of room B, with a correction the gate allows).
TEST(DriftDetector, CurvedSurfaceCheckLeavesOutTheCylinderFitsOfTheTwinRoomsRun) {
  const auto ids = [](const std::vector<PlanePatch>& v) {
    const std::vector<bool> f = curved_facets(v, DriftDetectorOptions{});
    std::vector<long> out;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (f[k]) out.push_back(v[k].id);
    std::sort(out.begin(), out.end());
    return out;
  };
  const std::vector<PlanePatch> l96 = run_patches(test::kTwinRooms96sLocal), m96 = run_patches(test::kTwinRooms96sMap);
  const std::vector<PlanePatch> l97 = run_patches(test::kTwinRooms97sLocal), m97 = run_patches(test::kTwinRooms97sMap);
  EXPECT_EQ(ids(l96), (std::vector<long>{855, 856}));
  EXPECT_EQ(ids(m96), (std::vector<long>{102, 111}));
  EXPECT_EQ(ids(l97), (std::vector<long>{855, 862, 866, 869}));
  EXPECT_EQ(ids(m97), (std::vector<long>{112, 115, 120, 124}));

  DriftCheckCounts n97;
  EXPECT_FALSE(DriftDetector(DriftDetectorOptions{}).detect(l97, m97, kUp, &n97));
  EXPECT_EQ(n97.no_candidates, 1);
  EXPECT_EQ(n97.curved_facets, 8);

  const RunDetection r{"twin-rooms 96.1 s, curved-surface check", test::kTwinRooms96sLocal, test::kTwinRooms96sMap,
                       test::kTwinRooms96sPose, test::kTwinRooms96sPi, {{542, 96}, {852, 97}, {853, 555}}};
  const DriftDetection det = accepted_as_in_the_run(r, l96, m96);
  const DeDriftOptions o;
  EXPECT_LT(correction_gate_value(r, det, m96, o), boost::math::quantile(boost::math::chi_squared(4), o.correction_confidence));
}

// The check on made-up geometry. A fan of fits to a 0.25 m cylinder (1.2 m tall), each the
// 0.34 m chord that faces the viewpoint it was made from, 7° apart: every one is a facet. Not
// facets: the planes of a room with its furniture (faces meet edge to edge at 90°), two landmarks
// of one wall 1° apart (the fit's noise, below δ_min), a wall and a plane that crosses it at 45°
// (beyond δ_max), a wall crossed by a small fit at 10° (the fit is a facet, the 15 m² wall keeps
// its place: facet_area_ratio). And a ghost room is still found with every pair right.
TEST(DriftDetector, CurvedSurfaceCheckFindsTheFitsOfACylinderAndNoFlatPlane) {
  const DriftDetectorOptions o;
  const Vec3 c(2.0, 4.0, 0.0);
  std::vector<PlanePatch> fan;
  for (int k = 0; k < 4; ++k) {
    const double phi = (200.0 + 7.0 * k) * M_PI / 180.0;
    const Vec3 radial(std::cos(phi), std::sin(phi), 0.0), along(-std::sin(phi), std::cos(phi), 0.0);
    const Vec3 corner = c + 0.25 * radial - 0.17 * along;
    fan.push_back(test::rect_patch(100 + k, corner, 0.34 * along, Vec3(0, 0, 1.2)));
  }
  for (bool f : curved_facets(fan, o)) EXPECT_TRUE(f);

  long id = 1;
  const std::vector<PlanePatch> room = test::room(id, 0.0);
  for (bool f : curved_facets(room, o)) EXPECT_FALSE(f);

  const PlanePatch wall = test::wall(1, 0.0, 5.0, 6.0, 5.0, 0.0, 2.5);
  const PlanePatch again = test::moved(wall, test::yaw(1.0), Vec3::Zero(), Vec3(3.0, 5.0, 0.0));
  EXPECT_FALSE(facets_of_one_surface(wall, again, o));
  const PlanePatch steep = test::moved(test::wall(2, 2.0, 5.0, 4.0, 5.0, 0.0, 2.5), test::yaw(45.0), Vec3::Zero(),
                                       Vec3(3.0, 5.0, 0.0));
  EXPECT_FALSE(facets_of_one_surface(wall, steep, o));
  const PlanePatch fit = test::moved(test::wall(3, 2.6, 5.0, 3.4, 5.0, 0.2, 1.4), test::yaw(10.0), Vec3::Zero(),
                                     Vec3(3.0, 5.0, 0.0));
  EXPECT_TRUE(facets_of_one_surface(wall, fit, o));
  EXPECT_EQ(curved_facets({wall, fit}, o), (std::vector<bool>{false, true}));

  std::vector<PlanePatch> map = room;
  map.insert(map.end(), fan.begin(), fan.end());
  DriftCheckCounts n;
  const auto det = DriftDetector(o).detect(ghost(room, test::yaw(5.0), Vec3(0.5, 0.0, 0.0)), map, kUp, &n);
  ASSERT_TRUE(det.has_value());
  EXPECT_EQ(n.curved_facets, 4);
  for (const auto& [l, g] : det->pairs) EXPECT_EQ(l, g + 1000);
  EXPECT_GE(det->pairs.size(), 0.9 * room.size());
}


// The right correction at the revisit of figure-eight-handheld seed 2 (320×240): the estimate is
// 3° off in yaw, the filter's pose σ 0.38° and 9 cm; the same gate lets it through.
TEST(DriftDetector, ARevisitAfterDriftAsksForACorrectionTheCovarianceAllows) {
  const DeDriftOptions o;
  const double gate = boost::math::quantile(boost::math::chi_squared(4), o.correction_confidence);
  const RunDetection r{"figure-eight-handheld seed 2, 101.7 s", test::kHandheldRevisitLocal, test::kHandheldRevisitMap,
                       test::kHandheldRevisitPose, test::kHandheldRevisitPi, {{170, 24}, {191, 0}, {192, 1}}};
  const std::vector<PlanePatch> local = run_patches(r.local), map = run_patches(r.map);
  const DriftDetection det = accepted_as_in_the_run(r, local, map);
  EXPECT_LT(correction_gate_value(r, det, map, o), gate);
}

TEST(DriftDetector, UnaryCheckRejectsAGhostBeyondItsThresholds) {
  long id = 1;
  const std::vector<PlanePatch> map = test::room(id, 0.0);
  DriftCheckCounts n;
  const DriftDetector detector{DriftDetectorOptions{}};
  // Far beyond δd: no candidates at all.
  EXPECT_FALSE(detector.detect(ghost(map, Mat3::Identity(), Vec3(4.0, 6.0, 0.0)), map, kUp, &n));
  EXPECT_EQ(n.no_candidates, 1);
  // Pair by pair: the wall y = 0 (index 0) moved 0.6 m along x stays its own candidate (d = 0),
  // the wall x = 0 (index 2) moved 0.6 m along x as well, but not against the wall x = 6 (5.4 m);
  // turned by 20° (> δθ = 15°) the walls are nobody's candidates, the floor (index 5) still is.
  const DriftDetectorOptions o;
  const Candidates c = unary_check(ghost(map, Mat3::Identity(), Vec3(0.6, 0.0, 0.0)), map, o);
  EXPECT_TRUE(c.Ct(0, 0));
  EXPECT_TRUE(c.Ct(2, 2));
  EXPECT_FALSE(c.Ct(2, 3));
  EXPECT_NEAR(c.AM.d(2, 2), 0.6, 1e-9);
  const Candidates r = unary_check(ghost(map, test::yaw(20.0), Vec3::Zero()), map, o);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(r.Ct.row(i).any()) << i;
  EXPECT_TRUE(r.Ct(5, 5));
}

TEST(DriftDetector, SameIdentityNeverMatchesItself) {
  long id = 1;
  const std::vector<PlanePatch> map = test::room(id, 0.0);
  std::vector<PlanePatch> local = ghost(map, test::yaw(2.0), Vec3(0.3, 0.0, 0.0));
  for (PlanePatch& p : local) p.id -= 1000;  // the map's own planes, as seen now
  DriftCheckCounts n;
  const DriftDetector detector{DriftDetectorOptions{}};
  EXPECT_FALSE(detector.detect(local, map, kUp, &n));
  EXPECT_EQ(n.no_candidates, 1);
  // One global plane shares an id with a local one: it is never paired, the rest are.
  local = ghost(map, test::yaw(2.0), Vec3(0.3, 0.0, 0.0));
  local[3].id = map[0].id;
  const auto det = detector.detect(local, map, kUp, &n);
  ASSERT_TRUE(det.has_value());
  for (const auto& [l, g] : det->pairs) EXPECT_NE(g, map[0].id);
}

TEST(DriftDetector, OverlapCheckRejectsAGhostThatCoversLittleOfTheSameGround) {
  // A table (1.5 × 0.8 m) and its ghost 0.9 m along its length. The view is the ghost table, so
  // the map's footprint counts inside the ghost's: IoU 0.48 / 1.2 = 0.4 (0.48 / 1.92 = 0.25 with
  // the map's whole footprint, the paper's).
  std::vector<PlanePatch> map;
  long id = 1;
  test::add_box(map, id, Vec3(1.0, 0.5, 0.0), Vec3(2.5, 1.3, 0.75));
  const DriftDetector detector{DriftDetectorOptions{}};
  DriftCheckCounts n;
  EXPECT_FALSE(detector.detect(ghost(map, Mat3::Identity(), Vec3(0.9, 0.0, 0.0)), map, kUp, &n));
  EXPECT_EQ(n.overlap, 1);
  // 0.2 m: IoU 1.04 / 1.2.
  const auto det = detector.detect(ghost(map, Mat3::Identity(), Vec3(0.2, 0.0, 0.0)), map, kUp, &n);
  ASSERT_TRUE(det.has_value());
  EXPECT_NEAR(det->overlap_ratio, 1.04 / 1.2, 1e-9);
}

// The false match of the perturbed twin-rooms maps that a looser overlap check let through (how
// much of the smaller footprint lies on the larger): a room seen now, its own planes (their ids
// are in the map) but for the ceiling and the two walls of the corner by the cabinet, which it
// does not see. The cabinet's top and two sides have the ceiling and those walls as candidates
// (0.9, 0.1 and 0.5 m away) and nothing else, and their relations are those of the corner: the
// top touches both sides as the ceiling touches both walls. Only the ground tells them apart:
// the view covers the room, the cabinet 0.6 m² of it, and the ceiling and walls the whole room.
TEST(DriftDetector, OverlapCheckRejectsACabinetMatchedToTheCornerOfTheRoomAroundIt) {
  long id = 1;
  const std::vector<PlanePatch> map = test::room(id, 0.0);
  // room(): walls y = 0, y = 5, x = 0, the two pieces of x = 6, floor, ceiling, the table's five
  // faces, the cabinet's (top, y = 4.3, x = 5.5, y = 4.9, x = 4.5).
  std::vector<PlanePatch> local;
  for (std::size_t k = 0; k < map.size(); ++k)
    if (k != 1 && k != 4 && k != 6) local.push_back(map[k]);
  DriftCheckCounts n;
  EXPECT_FALSE(DriftDetector(DriftDetectorOptions{}).detect(local, map, kUp, &n));
  EXPECT_EQ(n.overlap, 1) << "candidates " << n.no_candidates << " matcher " << n.matcher_empty << " binary " << n.binary;
  // The cabinet's faces against the corner, with the ground left out: they would be accepted.
  DriftDetectorOptions no_ground;
  no_ground.min_overlap_ratio = 0.0;
  const auto det = DriftDetector(no_ground).detect(local, map, kUp);
  ASSERT_TRUE(det.has_value());
  for (const auto& [l, g] : det->pairs) EXPECT_TRUE(g == map[1].id || g == map[4].id || g == map[6].id) << l << " " << g;
}

// A view of a corridor (the pieces of its walls, floor and ceiling a camera sees ahead of it)
// against the map of the corridor, whose planes are the outlines of every frame that saw them,
// 30 m long; the view is 0.3 m / 0.4 m off and turned by 3°. The paper's ground IoU (the map's
// whole footprint) is a view's area over the corridor's, and the map's walls overlap each other
// over 30 m where the view's do over 4; inside the view the map is the view, and the ghost is found.
TEST(DriftDetector, AcceptsAViewOfACorridorAgainstItsAccumulatedOutline) {
  long id = 1;
  std::vector<PlanePatch> map = {test::wall(id++, 0, 0, 30, 0, 0, test::kCeiling),
                                 test::wall(id++, 30, 2.4, 0, 2.4, 0, test::kCeiling),
                                 test::slab(id++, 0, 0, 30, 2.4, 0.0), test::slab(id++, 0, 0, 30, 2.4, test::kCeiling)};
  // A door frame's side (0.2 m deep, facing +x) on the wall y = 0 at x = 14.
  map.push_back(test::wall(id++, 14, 0, 14, 0.2, 0, 2.1));
  const std::vector<PlanePatch> view_now = {test::wall(1, 11, 0, 15, 0, 0.2, test::kCeiling),
                                            test::wall(2, 16, 2.4, 11.5, 2.4, 0, test::kCeiling),
                                            test::slab(3, 11.8, 0, 16, 2.4, 0.0), test::slab(4, 12.5, 0, 16, 2.4, test::kCeiling),
                                            test::wall(5, 14, 0, 14, 0.2, 0.3, 2.1)};
  const std::vector<PlanePatch> local = ghost(view_now, test::yaw(3.0), Vec3(0.3, 0.4, 0.0), Vec3(13.0, 1.2, 0.0));
  DriftCheckCounts n;
  const auto det = DriftDetector(DriftDetectorOptions{}).detect(local, map, kUp, &n);
  ASSERT_TRUE(det.has_value()) << "candidates " << n.no_candidates << " matcher " << n.matcher_empty << " overlap "
                               << n.overlap << " binary " << n.binary << " unconstrained " << n.unconstrained;
  EXPECT_EQ(det->pairs.size(), local.size());
  for (const auto& [l, g] : det->pairs) EXPECT_EQ(l, g + 1000);
  std::vector<const PlanePatch*> A, M;
  for (const PlanePatch& p : local) A.push_back(&p);
  for (const PlanePatch& p : map) M.push_back(&p);
  std::vector<const PlanePatch*> both = A;
  both.insert(both.end(), M.begin(), M.end());
  const double paper = ground_overlap(A, M, both, kUp).ratio();  // M inside A ∪ M: M whole
  std::printf("corridor view: %zu pairs, ground IoU %.3f inside the view, %.3f with the map's whole footprint\n",
              det->pairs.size(), det->overlap_ratio, paper);
  EXPECT_GT(det->overlap_ratio, 0.8);
  EXPECT_LT(paper, DriftDetectorOptions{}.min_overlap_ratio);
}

TEST(DriftDetector, BinaryCheckRejectsBothMatchesOfAnInconsistentPair) {
  // Two walls of a corner, the floor and a table top; in the local map the table top sits 0.25 m
  // higher than in the map: its distance to the floor disagrees (> δd' = 0.15 m).
  long id = 1;
  const std::vector<PlanePatch> room = test::room(id, 0.0);
  const std::vector<PlanePatch> map = {room[0], room[2], room[5], room[7]};  // wall y=0, wall x=0, floor, table top
  std::vector<PlanePatch> local = ghost(map, Mat3::Identity(), Vec3(0.3, 0.2, 0.0));
  local[3] = test::moved(local[3], Mat3::Identity(), Vec3(0, 0, 0.25));
  const DriftDetector detector{DriftDetectorOptions{}};
  DriftCheckCounts n;
  EXPECT_FALSE(detector.detect(local, map, kUp, &n));
  EXPECT_EQ(n.binary, 1) << "matcher " << n.matcher_empty << " overlap " << n.overlap;
  // In the whole room the same fault costs the table top and one partner; the rest is accepted.
  std::vector<PlanePatch> full = ghost(room, Mat3::Identity(), Vec3(0.3, 0.2, 0.0));
  full[7] = test::moved(full[7], Mat3::Identity(), Vec3(0, 0, 0.25));
  const auto det = detector.detect(full, room, kUp, &n);
  ASSERT_TRUE(det.has_value());
  EXPECT_EQ(det->pairs.size(), room.size() - 2);
  for (const auto& [l, g] : det->pairs) {
    EXPECT_EQ(l, g + 1000);
    EXPECT_NE(l, full[7].id);
  }
}

// The yaw agreement: two walls, the floor, the table's top and two faces of the cabinet, seen
// 0.2° and 0.1 m off; on the map the cabinet's side x = 5.5 is turned by 3° about its middle (a
// badly fitted landmark). Every angle between planes differs by at most 3° (< δθ' = 5°) and its
// edges move by 1.6 cm, so the binary check's edges pass it, but its yaw is 3° from the others'
// (> δψ' = 2.5°): that match is rejected and the other five are accepted. The office scene had
// such a wall, which turned a correction by 2.5° where the estimate was 0.14° off.
TEST(DriftDetector, YawAgreementRejectsAMatchWhoseMapPlaneIsTurned) {
  long id = 1;
  const std::vector<PlanePatch> room = test::room(id, 0.0);
  std::vector<PlanePatch> map;
  for (int k : {0, 2, 5, 7, 13, 14}) map.push_back(room[k]);
  const std::vector<PlanePatch> local = ghost(map, test::yaw(0.2), Vec3(0.1, 0.05, 0.0));
  map[5] = test::moved(map[5], test::yaw(3.0), Vec3::Zero(), Vec3(5.5, 4.6, 0.0));
  DriftCheckCounts n;
  const auto det = DriftDetector(DriftDetectorOptions{}).detect(local, map, kUp, &n);
  ASSERT_TRUE(det.has_value()) << "overlap " << n.overlap << " binary " << n.binary << " matcher " << n.matcher_empty;
  EXPECT_EQ(det->pairs.size(), map.size() - 1);
  for (const auto& [l, g] : det->pairs) {
    EXPECT_EQ(l, g + 1000);
    EXPECT_NE(g, map[5].id);
  }
  // Without it the turned wall is paired as well.
  DriftDetectorOptions no_yaw;
  no_yaw.binary_yaw_deg = 180.0;
  const auto all = DriftDetector(no_yaw).detect(local, map, kUp);
  ASSERT_TRUE(all.has_value());
  EXPECT_EQ(all->pairs.size(), map.size());
}

TEST(DriftDetector, TooFewLocalPlanes) {
  long id = 1;
  const std::vector<PlanePatch> map = test::room(id, 0.0);
  std::vector<PlanePatch> local = ghost(map, Mat3::Identity(), Vec3(0.3, 0.0, 0.0));
  local.resize(2);
  DriftCheckCounts n;
  EXPECT_FALSE(DriftDetector(DriftDetectorOptions{}).detect(local, map, kUp, &n));
  EXPECT_EQ(n.too_few_local, 1);
  EXPECT_EQ(n.attempts, 1);
}

TEST(DriftDetectorOptions, EveryFieldIsListedWithItsDoc) {
  const std::vector<OptionField> fields = list_options(DriftDetectorOptions{});
  EXPECT_EQ(fields.size(), 17u + 2u + 5u + 3u + 2u);  // detector, relations, affinity, fgm, spectral
  for (const OptionField& f : fields) EXPECT_FALSE(f.doc.empty()) << f.path;
  const auto has = [&](const std::string& path) {
    return std::any_of(fields.begin(), fields.end(), [&](const OptionField& f) { return f.path == path; });
  };
  EXPECT_TRUE(has("unary_distance"));
  EXPECT_TRUE(has("min_correction_information"));
  EXPECT_TRUE(has("binary_yaw_deg"));
  EXPECT_TRUE(has("facet_min_angle_deg"));
  EXPECT_TRUE(has("facet_area_ratio"));
  EXPECT_TRUE(has("relations.parallel_angle_deg"));
  EXPECT_TRUE(has("affinity.edge_sigma_distance"));
  EXPECT_TRUE(has("fgm.alpha_steps"));
  EXPECT_TRUE(has("spectral.max_iterations"));
}

}  // namespace
}  // namespace pgdvio
