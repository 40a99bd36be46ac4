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
#include <set>
#include <string>
#include <vector>

#include "pgdvio/drift/drift_detector.hpp"
#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/patch_relations.hpp"
#include "pgdvio/estimator/drift_stage.hpp"
#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/eval/plane_map_eval.hpp"
#include "pgdvio/io/config.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/io/trajectory.hpp"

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
};

/// x_true = R x_est + t: the ground truth's correction of the estimate at one time.
struct Correction {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

struct Attempt {
  Timestamp t = 0;
  std::vector<PlanePatch> local, global;
  std::vector<MapPlane> map;  // the whole plane map after the frame
  std::string outcome;
};

/// The pose of `traj` nearest to `t` (frames are the stamps of both).
std::size_t nearest(const Trajectory& traj, Timestamp t) {
  const auto it = std::lower_bound(traj.stamps.begin(), traj.stamps.end(), t);
  if (it == traj.stamps.end()) return traj.size() - 1;
  const std::size_t i = it - traj.stamps.begin();
  if (i > 0 && t - traj.stamps[i - 1] < *it - t) return i - 1;
  return i;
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

int run(const Args& a) {
  const Config config = a.config.empty() ? Config{} : load_config(a.config);
  EstimatorOptions opts;
  load_estimator_options(config, opts);
  opts.mode = "full";
  const std::vector<TruePlane> truth = read_true_planes(fs::path(a.dataset) / "planes_gt.json");
  TrajectoryReadOptions ro;
  ro.keep_first_duplicate = true;
  const Trajectory gt = read_trajectory(fs::path(a.dataset) / "groundtruth.txt", ro);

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

  auto correction_at = [&](Timestamp t) {
    const std::size_t i = nearest(est_traj, t), j = nearest(gt, t);
    Correction c;
    c.R = gt.q_BtoW[j].toRotationMatrix() * est_traj.q_BtoW[i].toRotationMatrix().transpose();
    c.t = gt.p_BinW[j] - c.R * est_traj.p_BinW[i];
    return c;
  };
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
    if (shown) {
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
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << k << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--dataset") a.dataset = value();
    else if (k == "--config") a.config = value();
    else if (k == "--from") a.from = std::stod(value());
    else if (k == "--to") a.to = std::stod(value());
    else {
      std::cerr << "usage: drift_revisit_diagnosis --dataset D [--config C] [--from S] [--to S]\n";
      return 2;
    }
  }
  if (a.dataset.empty()) {
    std::cerr << "--dataset is required\n";
    return 2;
  }
  return run(a);
}
