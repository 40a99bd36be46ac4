// Why drift detection does not fire at a revisit, measured against the simulator's ground truth.
//
//   build/tests/drift/drift_revisit_diagnosis --dataset D --config config/sim.yaml [--from S] [--to S]
//
// D is a `pgdvio simulate` folder (groundtruth.txt and planes_gt.json beside the frames). The tool
// runs the estimator in `full` mode over D with the real detector, and at every detection attempt
// between --from and --to (seconds after the first frame) it takes each local patch, finds the
// true plane it lies on, and looks for the older map planes on the same true plane: those the
// detector got (the global map) with the unary check's quantities (θ, d, the in-plane gap) and
// which of its gates turns them away, and those the drift stage left out (seen a moment ago, a
// spread of normals, merged). A local plane whose true plane has no older copy at all was either
// new, or its own landmark is the old one (re-associated by the plane updates: no ghost to find).
//
// A patch is moved to the simulation's {G} by the ground truth's correction at the time it was
// last seen (T_gt(t) · T_est(t)⁻¹ of the camera), so the drift of then is undone; it lies on the
// true plane it covers by eval-map's rules (pgdvio/eval/plane_map_eval.hpp). An older plane is a
// copy of the local one when, both moved to the truth, they lie on one true plane and within 0.3 m
// of each other (the other pieces of a long wall are left out).
//
// Output: one line per (attempt, local plane) with a verdict, then totals over the window.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pgdvio/drift/de_drift_update.hpp"
#include "pgdvio/drift/drift_detector.hpp"
#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/patch_relations.hpp"
#include "pgdvio/estimator/drift_stage.hpp"
#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/eval/plane_map_eval.hpp"
#include "pgdvio/io/config.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "sim_truth.hpp"

namespace fs = std::filesystem;
using namespace pgdvio;

namespace {

constexpr double kDeg = 180.0 / M_PI;
/// Two patches of one true plane closer than this, once moved to the truth, are copies of one piece, m.
constexpr double kSamePiece = 0.3;

struct Args {
  std::string dataset, config;
  double from = 0.0, to = 1e18;
  bool verbose = false;
  bool accepted_only = false;  ///< --accepted: only the accepted detections, with their pairs' true planes
  std::string dump;            ///< --dump FILE: the accepted detections' patches and pose, as C++ (twin_rooms_run.hpp)
};

using test::Correction;
using test::nearest;

/// What the filter's covariance says about an accepted detection's correction, before it is applied.
struct CorrectionCheck {
  double yaw_deg = 0.0;        ///< the alignment's yaw (align_planes of the pairs)
  Vec3 dp = Vec3::Zero();      ///< how far it moves the IMU position, m
  double sigma_yaw_deg = 0.0;  ///< the IMU pose's yaw σ in {G}
  double sigma_x = 0.0, sigma_y = 0.0;  ///< its position σ in {G}, m
  double mahalanobis2 = 0.0;   ///< [ψ, δp_x, δp_y]ᵀ C⁻¹ [...] with C the pose's covariance of those
  double mahalanobis2_4 = 0.0; ///< the same with δp_z (4 dof)
  double sigma_z = 0.0;
  double plane_chi2 = 0.0;     ///< the de-drift gate's χ² of the pairs' offsets (3 per pair)
  double plane_gate = 0.0;     ///< its 99.9 % threshold
  Vec3 p_IinG = Vec3::Zero();
  Mat3 R_GtoI = Mat3::Identity();
  Eigen::Matrix<double, 6, 6> P_pose = Eigen::Matrix<double, 6, 6>::Zero();  ///< [δθ, δp]
  std::vector<std::pair<long, Vec3>> Pi_local;  ///< the paired local landmarks' Π in the state
};

struct Attempt {
  Timestamp t = 0;
  std::vector<PlanePatch> local, global;
  std::vector<MapPlane> map;  // the whole plane map after the frame
  std::string outcome;
  std::optional<DriftDetection> det;
  CorrectionCheck check;
};

/// The accepted detection's correction against the current pose covariance (see CorrectionCheck).
CorrectionCheck check_correction(const State& st, const std::vector<MapPlane>& map, const DriftDetection& det,
                                 const Vec3& up, const DriftSuppressionOptions& opts) {
  CorrectionCheck c;
  std::map<long, const MapPlane*> by_id;
  for (const MapPlane& m : map) by_id[m.id] = &m;
  std::vector<Vec3> from, to;
  std::vector<DeDriftPair> pairs;
  for (const auto& [l, g] : det.pairs) {
    const PlaneLandmark* pl = st.plane(l);
    const auto r = by_id.find(g);
    if (!pl || r == by_id.end()) continue;
    from.push_back(pl->Pi_G);
    c.Pi_local.emplace_back(l, pl->Pi_G);
    to.push_back(r->second->n * r->second->d);
    pairs.push_back({l, to.back(), r->second->in_state ? g : -1, r->second->cov_Pi});
  }
  if (from.empty()) return c;
  const RigidMotion T = align_planes(from, to, up, 10);
  const Vec3 p = st.imu().p_IinG;
  c.dp = T.R * p + T.t - p;
  c.yaw_deg = std::atan2(T.R(1, 0), T.R(0, 0)) * kDeg;
  // Global yaw of the body-frame error δθ: e_zᵀ R_ItoG δθ (docs/conventions.md).
  const MatX P = st.covariance_of({&st.imu_pose_var()});
  c.p_IinG = p;
  c.R_GtoI = st.imu().R_GtoI;
  c.P_pose = P;
  Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
  J.block<1, 3>(0, 0) = up.transpose() * st.imu().R_GtoI.transpose();
  J(1, 3) = 1.0;
  J(2, 4) = 1.0;
  const Mat3 C = J * P * J.transpose();
  c.sigma_yaw_deg = std::sqrt(C(0, 0)) * kDeg;
  c.sigma_x = std::sqrt(C(1, 1));
  c.sigma_y = std::sqrt(C(2, 2));
  const Vec3 v(c.yaw_deg / kDeg, c.dp.x(), c.dp.y());
  c.mahalanobis2 = v.dot(C.ldlt().solve(v));
  Eigen::Matrix<double, 4, 6> J4 = Eigen::Matrix<double, 4, 6>::Zero();
  J4.topRows<3>() = J;
  J4(3, 5) = 1.0;
  const Eigen::Matrix4d C4 = J4 * P * J4.transpose();
  const Eigen::Vector4d v4(v(0), v(1), v(2), c.dp.z());
  c.mahalanobis2_4 = v4.dot(C4.ldlt().solve(v4));
  c.sigma_z = std::sqrt(C4(3, 3));
  State copy = st;
  DeDriftOptions gate = opts.update;
  gate.gate_confidence = 0.999;
  const DeDriftResult res = de_drift_update(copy, pairs, {}, up, gate);
  c.plane_chi2 = res.innovation_chi2;
  c.plane_gate = res.gate;
  return c;
}

PlanePatch moved(const PlanePatch& p, const Correction& c) {
  PlanePatch q = p;
  q.n = c.R * p.n;
  for (Vec3& x : q.hull) x = c.R * x + c.t;
  q.d = q.n.dot(q.hull.front());
  if (q.d < 0) q.d = -q.d, q.n = -q.n;
  return q;
}

/// The true plane `p` (already in the simulation's frame) covers, by eval-map's assignment; -1: none.
long true_plane(const std::vector<TruePlane>& truth, const PlanePatch& p) {
  EstimatedPlane e;
  e.id = p.id;
  e.n = p.n;
  e.d = p.d;
  e.outline = p.hull;
  const PlaneMapEvalResult r = evaluate_plane_map(truth, {e}, PlaneMapEvalOptions{});
  for (const TruePlaneResult& tp : r.planes)
    if (!tp.covering.empty()) return tp.id;
  return -1;
}

std::string why_unary(const PlanePatch& l, const PlanePatch& g, const DriftDetectorOptions& o, double* theta_out,
                      double* d_out, double* gap_out) {
  const double theta = normal_angle(l.n, g.n);
  const double d = patch_distance(l, g);
  const double gap = -projected_overlap(l, g, theta, d, o.relations);
  *theta_out = theta * kDeg;
  *d_out = d;
  *gap_out = gap;
  std::string why;
  if (!(theta < o.unary_angle_deg / kDeg)) why += "angle ";
  if (!(d < o.unary_distance)) why += "distance ";
  if (!(d < o.unary_gap || gap < o.unary_gap)) why += "gap ";
  if (l.id == g.id) why += "same-id ";
  return why.empty() ? "candidate" : why;
}

template <class CorrectionAt>
void print_accepted(const Attempt& at, double s, const std::vector<TruePlane>& truth, const CorrectionAt& correction_at,
                    const std::map<long, Timestamp>& last_seen, const DriftDetectorOptions& o) {
  const DriftDetection& det = *at.det;
  const DriftMargins& m = det.margins;
  const CorrectionCheck& c = at.check;
  std::cout << fmt::format(
      "t {:.2f} s: accepted {} pairs; IoU {:.3f} (>= {:.2f}), J {:.3f}, information {:.3f} (weakest {:.2e}; >= {:.2f})\n"
      "  margins: unary theta {:.2f}/{:.0f} deg, d {:.3f}/{:.2f} m; binary dtheta {:.2f}/{:.1f} deg, dd {:.3f}/{:.2f} m, "
      "do {:.3f}/{:.2f} m, yaw {:.2f}/{:.1f} deg\n"
      "  correction: yaw {:.2f} deg, dp ({:.3f}, {:.3f}, {:.3f}) m; pose sigma yaw {:.2f} deg, x {:.3f}, y {:.3f} m; "
      "mahalanobis^2 {:.1f} (3 dof), {:.1f} (4 dof, sigma z {:.3f} m); plane gate chi2 {:.1f} / {:.1f}\n",
      s, det.pairs.size(), det.overlap_ratio, o.min_overlap_ratio, det.score, det.information, det.weakest_information,
      o.min_correction_information, m.unary_angle_deg, o.unary_angle_deg, m.unary_distance, o.unary_distance,
      m.edge_angle_deg, o.binary_angle_deg, m.edge_distance, o.binary_distance, m.edge_overlap, o.binary_overlap,
      m.yaw_deg, o.binary_yaw_deg, c.yaw_deg, c.dp.x(), c.dp.y(), c.dp.z(), c.sigma_yaw_deg, c.sigma_x, c.sigma_y,
      c.mahalanobis2, c.mahalanobis2_4, c.sigma_z, c.plane_chi2, c.plane_gate);
  const auto find = [](const std::vector<PlanePatch>& v, long id) -> const PlanePatch* {
    for (const PlanePatch& p : v)
      if (p.id == id) return &p;
    return nullptr;
  };
  for (const auto& [l, g] : det.pairs) {
    const PlanePatch* pl = find(at.local, l);
    const PlanePatch* pg = find(at.global, g);
    if (!pl || !pg) continue;
    const auto ls = last_seen.find(g);
    const Correction cg = correction_at(ls == last_seen.end() ? at.t : ls->second);
    const PlanePatch lt = moved(*pl, correction_at(at.t)), gt_ = moved(*pg, cg);
    const long tl = true_plane(truth, lt), tg = true_plane(truth, gt_);
    const auto kind = [&](long id) -> std::string {
      for (const TruePlane& t : truth)
        if (t.id == id) return t.kind;
      return "none";
    };
    std::cout << fmt::format(
        "  {} -> {}: true {} ({}) -> {} ({}){}; n_l ({:.3f}, {:.3f}, {:.3f}) d {:.3f}, n_g ({:.3f}, {:.3f}, {:.3f}) d {:.3f}; "
        "area {:.2f} / {:.2f} m2; theta {:.2f} deg, d {:.3f} m; in truth apart {:.3f} m\n",
        l, g, tl, kind(tl), tg, kind(tg), tl == tg ? "" : "  WRONG", pl->n.x(), pl->n.y(), pl->n.z(), pl->d, pg->n.x(),
        pg->n.y(), pg->n.z(), pg->d, pl->area, pg->area, normal_angle(pl->n, pg->n) * kDeg, patch_distance(*pl, *pg),
        patch_distance(lt, gt_));
  }
}

/// The patches the detector got at an accepted attempt (every local one, and the map patches that
/// can be a unary candidate of one: normal within δθ, distance within δd; the detector drops every
/// other map column before matching), the IMU pose and its covariance, as C++ initializers.
void dump_accepted(std::FILE* f, const Attempt& at, double s, const DriftDetectorOptions& o) {
  const auto patch = [&](const PlanePatch& p) {
    std::fprintf(f, "  {%ld, {%.9f, %.9f, %.9f}, %.9f, {", p.id, p.n.x(), p.n.y(), p.n.z(), p.d);
    for (std::size_t k = 0; k < p.hull.size(); ++k)
      std::fprintf(f, "%s%.6f, %.6f, %.6f", k ? ", " : "", p.hull[k].x(), p.hull[k].y(), p.hull[k].z());
    std::fprintf(f, "}},\n");
  };
  std::fprintf(f, "// %.3f s: accepted pairs", s);
  for (const auto& [l, g] : at.det->pairs) std::fprintf(f, " %ld->%ld", l, g);
  std::fprintf(f, "\ninline const std::vector<RunPatch> kLocal_%d = {\n", static_cast<int>(s * 100));
  for (const PlanePatch& p : at.local) patch(p);
  std::fprintf(f, "};\ninline const std::vector<RunPatch> kMap_%d = {\n", static_cast<int>(s * 100));
  for (const PlanePatch& g : at.global) {
    bool near = false;
    for (const PlanePatch& l : at.local)
      near = near || (normal_angle(l.n, g.n) < o.unary_angle_deg / kDeg && patch_distance(l, g) < o.unary_distance);
    if (near && g.hull.size() >= 3) patch(g);
  }
  const CorrectionCheck& c = at.check;
  std::fprintf(f, "};\n// IMU pose: p_IinG, R_GtoI (row-major), covariance of [dtheta, dp] (row-major)\n");
  std::fprintf(f, "inline const double kPose_%d[3 + 9 + 36] = {", static_cast<int>(s * 100));
  for (int k = 0; k < 3; ++k) std::fprintf(f, "%.9g, ", c.p_IinG(k));
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) std::fprintf(f, "%.12g, ", c.R_GtoI(r, k));
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 6; ++k) std::fprintf(f, "%.9g%s", c.P_pose(r, k), r == 5 && k == 5 ? "" : ", ");
  std::fprintf(f, "};\n// The paired local landmarks' closest points in the state (the de-drift alignment's input)\n");
  std::fprintf(f, "inline const std::vector<RunPi> kPi_%d = {", static_cast<int>(s * 100));
  for (const auto& [id, P] : c.Pi_local) std::fprintf(f, "{%ld, {%.9f, %.9f, %.9f}}, ", id, P.x(), P.y(), P.z());
  std::fprintf(f, "};\n\n");
}

int run(const Args& a) {
  const test::SimRun sim = test::load_sim_run(a.dataset, a.config, "full");
  const Config& config = sim.config;
  const EstimatorOptions& opts = sim.opts;
  const std::vector<TruePlane>& truth = sim.truth;
  const Trajectory& gt = sim.gt;

  auto source = open_dataset(a.dataset, config);
  Estimator est(opts, source->calibration());
  const DriftDetector detector(opts.drift.detector);
  std::vector<Attempt> attempts;
  Timestamp t_frame = 0, t_first = -1;
  bool in_window = false;
  est.set_drift_detector([&](const std::vector<PlanePatch>& local, const std::vector<PlanePatch>& global,
                             const Vec3& up, DriftCheckCounts* counts) {
    const DriftCheckCounts before = *counts;
    auto det = detector.detect(local, global, up, counts);
    Attempt at;
    at.t = t_frame;
    at.local = local;
    const DriftCheckCounts& c = *counts;
    at.outcome = c.too_few_local > before.too_few_local   ? "too_few_local"
                 : c.no_candidates > before.no_candidates ? "no_candidates"
                 : c.matcher_empty > before.matcher_empty ? "matcher_empty"
                 : c.overlap > before.overlap             ? "overlap"
                 : c.binary > before.binary               ? "binary"
                 : c.unconstrained > before.unconstrained ? "unconstrained"
                                                          : "accepted";
    // The global map is kept only inside the window (it is the bulk of the memory).
    if (in_window) at.global = global;
    if (det) {
      at.det = det;
      at.check = check_correction(*est.state(), est.plane_map(), *det, up, opts.drift);
    }
    attempts.push_back(std::move(at));
    return det;
  });

  Trajectory est_traj;  // camera poses of the estimate
  while (auto ev = source->next()) {
    if (const auto* f = std::get_if<RgbdFrame>(&*ev)) {
      t_frame = f->t;
      if (t_first < 0) t_first = f->t;
      const double s = ns_to_seconds(f->t - t_first);
      in_window = s >= a.from && s <= a.to;
    }
    const std::size_t n_before = attempts.size();
    for (const PoseEstimate& p : est.process(*ev))
      est_traj.push_back(p.t, p.p_CinG, Eigen::Quaterniond(p.R_GtoC.transpose()));
    if (attempts.size() > n_before && in_window) attempts.back().map = est.plane_map();
  }
  if (est_traj.empty()) {
    std::cerr << "the filter never initialized\n";
    return 1;
  }

  const auto correction_at = [&](Timestamp t) { return test::correction_at(est_traj, gt, t); };
  std::FILE* dump = a.dump.empty() ? nullptr : std::fopen(a.dump.c_str(), "w");
  // When each plane was last and first in a local map (the attempts see every observed plane).
  std::map<long, Timestamp> last_seen, first_seen;
  std::map<std::string, long> verdicts, outcomes;
  const DriftDetectorOptions& o = opts.drift.detector;
  for (const Attempt& at : attempts) {
    const double s = ns_to_seconds(at.t - t_first);
    const bool shown = s >= a.from && s <= a.to;
    for (const PlanePatch& p : at.local) {
      if (!first_seen.count(p.id)) first_seen[p.id] = at.t;
    }
    if (shown && at.det && dump) dump_accepted(dump, at, s, o);
    if (shown && a.accepted_only) {
      if (at.det) print_accepted(at, s, truth, correction_at, last_seen, o);
    } else if (shown) {
      ++outcomes[at.outcome];
      const Correction now = correction_at(at.t);
      // The drift: the estimate's error in the frame of its start (the first correction undone).
      const Correction c0 = correction_at(est_traj.stamps.front());
      const Mat3 dR = c0.R.transpose() * now.R;
      const std::size_t k = nearest(est_traj, at.t), j = nearest(gt, at.t);
      const Vec3 err = est_traj.p_BinW[k] - c0.R.transpose() * (gt.p_BinW[j] - c0.t);
      const double yaw = std::atan2(dR(1, 0), dR(0, 0)) * kDeg;
      std::cout << fmt::format("t {:.1f} s: {} local, {} global; drift: yaw {:.2f} deg, position ({:.2f}, {:.2f}, {:.2f}) m; {}\n",
                               s, at.local.size(), at.global.size(), -yaw, err.x(), err.y(), err.z(), at.outcome);
      std::set<long> given;
      for (const PlanePatch& g : at.global) given.insert(g.id);
      for (const PlanePatch& l : at.local) given.insert(l.id);
      for (const PlanePatch& l : at.local) {
        const PlanePatch l_true = moved(l, now);
        const long tl = true_plane(truth, l_true);
        std::string line = fmt::format("  local {} (first seen {:.1f} s): true {}", l.id,
                                       ns_to_seconds(first_seen[l.id] - t_first), tl);
        std::string verdict;
        if (tl < 0) {
          verdict = "no true plane";
        } else {
          bool any_candidate = false, any_copy = false;
          std::vector<std::string> rejections;
          for (const PlanePatch& g : at.global) {
            const auto ls = last_seen.find(g.id);
            const Correction cg = correction_at(ls == last_seen.end() ? at.t : ls->second);
            const PlanePatch g_true = moved(g, cg);
            if (true_plane(truth, g_true) != tl) continue;
            // A copy of the same piece: the two patches meet once the drift of each is undone
            // (other pieces of a long wall are no ghost of this one).
            if (patch_distance(l_true, g_true) > kSamePiece) continue;
            any_copy = true;
            double th, d, gap;
            const std::string why = why_unary(l, g, o, &th, &d, &gap);
            any_candidate = any_candidate || why == "candidate";
            line += fmt::format("\n    global {} (last seen {:.1f} s): theta {:.2f} deg, d {:.3f} m, gap {:.3f} m -> {}", g.id,
                                ls == last_seen.end() ? -1.0 : ns_to_seconds(ls->second - t_first), th, d, gap, why);
            if (why != "candidate") rejections.push_back(why);
          }
          for (const MapPlane& m : at.map) {
            if (given.count(m.id)) continue;
            const auto ls = last_seen.find(m.id);
            const Correction cg = correction_at(ls == last_seen.end() ? at.t : ls->second);
            const PlanePatch mp = to_patch(m);
            if (mp.hull.size() < 3) continue;
            const PlanePatch m_true = moved(mp, cg);
            if (true_plane(truth, m_true) != tl || patch_distance(l_true, m_true) > kSamePiece) continue;
            const std::string why = m.merged_into >= 0                                        ? "merged"
                                    : m.normal_spread_deg > opts.drift.max_normal_spread_deg ? "curved"
                                                                                              : "recent";
            line += fmt::format("\n    left out {} (last seen {:.1f} s, spread {:.2f} deg, {}): {}", m.id,
                                ls == last_seen.end() ? -1.0 : ns_to_seconds(ls->second - t_first), m.normal_spread_deg,
                                m.in_state ? "in state" : "marginalized", why);
            any_copy = true;
            rejections.push_back("left out: " + why);
          }
          const bool old_landmark = at.t - first_seen[l.id] > seconds_to_ns(30.0);
          verdict = any_candidate ? "candidate"
                    : any_copy    ? "rejected: " + rejections.front()
                    : old_landmark ? "no copy: its own landmark is old (re-associated)"
                                   : "no copy";
        }
        ++verdicts[verdict];
        std::cout << line << "\n    => " << verdict << "\n";
      }
    }
    for (const PlanePatch& p : at.local) last_seen[p.id] = at.t;
  }
  if (dump) std::fclose(dump);
  std::cout << "attempts in the window by outcome:";
  for (const auto& [k, v] : outcomes) std::cout << fmt::format(" {} {};", k, v);
  std::cout << "\nlocal planes by verdict:";
  for (const auto& [k, v] : verdicts) std::cout << fmt::format(" {} {};", k, v);
  std::cout << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto value = [&] { return test::option_value(argc, argv, i); };
    if (k == "--dataset") a.dataset = value();
    else if (k == "--config") a.config = value();
    else if (k == "--from") a.from = std::stod(value());
    else if (k == "--to") a.to = std::stod(value());
    else if (k == "--accepted") a.accepted_only = true;
    else if (k == "--dump") a.dump = value();
    else {
      std::cerr << "usage: drift_revisit_diagnosis --dataset D [--config C] [--from S] [--to S] [--accepted] [--dump FILE]\n";
      return 2;
    }
  }
  if (a.dataset.empty()) {
    std::cerr << "--dataset is required\n";
    return 2;
  }
  return run(a);
}
