// How the large true planes (the floor, the ceiling, the long walls) become landmarks over a run:
// how many, when each was created, last observed and marginalized, and how far apart their
// offsets are, measured against the simulator's ground truth.
//
//   build/tests/drift/plane_history --dataset D --config config/sim.yaml [--mode planes|full]
//                                   [--min-area A] [--bin S] [--trace FROM TO]
//
// D is a `pgdvio simulate` folder. The estimator runs over D in the given mode (default planes);
// after every frame the plane map is read, and for every landmark the tool keeps the time it first
// appeared, the last frame that added an observation, and the time it left the state. At the end
// each landmark (its last estimate and outline) is moved to the simulation's frame by the ground
// truth's correction at the time it was last observed (so the drift of then is undone) and given
// the true plane it lies on by eval-map's rules (pgdvio/eval/plane_map_eval.hpp).
//
// Per true plane of at least --min-area m² (default 20) it prints one line per landmark:
//   id, first / last observed / marginalized (s after the first frame), observations,
//   "offset then": the landmark's signed offset from the true plane once moved by the correction
//     of when it was last seen (the plane as the filter held it against the pose of then: small
//     when landmark and pose drift together),
//   "offset from start": the same moved by the correction of the first frame only (where the copy
//     lies in the frame the run started in: copies of one plane at different offsets are ghosts).
// Then, in bins of --bin seconds (default 10), the share of frames in which some landmark of the
// floor was observed, the ids observed, and the estimate's errors in the start frame (height,
// horizontal distance, yaw about gravity). In full mode each merged landmark is listed with its true
// plane and that of the landmark it was merged into. --trace prints every frame of a window: the landmarks
// observed in it (with their true planes) and the height error.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "pgdvio/drift/plane_patch.hpp"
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

struct Args {
  std::string dataset, config, mode = "planes";
  double min_area = 20.0;
  double bin = 10.0;
  double trace_from = 1e18, trace_to = -1.0;  ///< --trace FROM TO: every frame in [FROM, TO] s
};

using test::Correction;
using test::nearest;

struct History {
  Timestamp first = 0, last_obs = 0, left = -1;
  int observations = 0;
  MapPlane last;  ///< the entry as last read (its estimate and outline)
};

EstimatedPlane moved(const MapPlane& m, const Correction& c) {
  EstimatedPlane e;
  e.id = m.id;
  e.n = c.R * m.n;
  e.d = m.d + e.n.dot(c.t);
  for (const Vec3& x : m.outline) e.outline.push_back(c.R * x + c.t);
  return e;
}

/// Signed offset of plane e from true plane tp along the true normal, at e's outline centroid.
double offset_from(const EstimatedPlane& e, const TruePlane& tp) {
  if (e.outline.empty()) return std::abs(e.d) - std::abs(tp.d);
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : e.outline) c += x;
  c /= static_cast<double>(e.outline.size());
  return tp.n.dot(c) - tp.d;
}

int run(const Args& a) {
  const test::SimRun sim = test::load_sim_run(a.dataset, a.config, a.mode);
  const Config& config = sim.config;
  const EstimatorOptions& opts = sim.opts;
  const std::vector<TruePlane>& truth = sim.truth;
  const Trajectory& gt = sim.gt;

  auto source = open_dataset(a.dataset, config);
  Estimator est(opts, source->calibration());
  std::map<long, History> hist;
  std::vector<std::pair<Timestamp, std::vector<long>>> observed;  // per frame: the ids observed in it
  Trajectory est_traj;
  Timestamp t_frame = 0, t_first = -1;
  while (auto ev = source->next()) {
    const auto* f = std::get_if<RgbdFrame>(&*ev);
    if (f) {
      t_frame = f->t;
      if (t_first < 0) t_first = f->t;
    }
    for (const PoseEstimate& p : est.process(*ev))
      est_traj.push_back(p.t, p.p_CinG, Eigen::Quaterniond(p.R_GtoC.transpose()));
    if (!f) continue;
    std::vector<long> seen;
    for (const MapPlane& m : est.plane_map()) {
      auto [it, fresh] = hist.try_emplace(m.id);
      History& h = it->second;
      if (fresh) h.first = t_frame;
      if (m.observations > h.observations) {
        h.observations = m.observations;
        h.last_obs = t_frame;
        seen.push_back(m.id);
      }
      if (!m.in_state && h.left < 0) h.left = t_frame;
      h.last = m;
    }
    observed.emplace_back(t_frame, std::move(seen));
  }
  if (est_traj.empty()) {
    std::cerr << "the filter never initialized\n";
    return 1;
  }
  const auto correction_at = [&](Timestamp t) { return test::correction_at(est_traj, gt, t); };
  const Correction c0 = correction_at(est_traj.stamps.front());
  const auto sec = [&](Timestamp t) { return ns_to_seconds(t - t_first); };

  // Each landmark's true plane, from its last estimate moved by the correction of when it was last seen.
  std::map<long, std::vector<long>> by_true;
  std::map<long, long> true_of;
  for (const auto& [id, h] : hist) {
    if (h.last.outline.size() < 3 || h.last.merged_into >= 0) continue;
    const PlaneMapEvalResult r = evaluate_plane_map(truth, {moved(h.last, correction_at(h.last_obs))}, PlaneMapEvalOptions{});
    for (const TruePlaneResult& tp : r.planes)
      if (!tp.covering.empty()) {
        by_true[tp.id].push_back(id);
        true_of[id] = tp.id;
      }
  }
  std::set<long> floor_ids;
  for (const TruePlane& tp : truth) {
    PlaneMapEvalResult one = evaluate_plane_map({tp}, {}, PlaneMapEvalOptions{});
    const double area = one.planes.empty() ? 0.0 : one.planes.front().area;
    if (tp.kind == "floor")
      for (long id : by_true[tp.id]) floor_ids.insert(id);
    if (area < a.min_area) continue;
    const std::vector<long>& ids = by_true[tp.id];
    std::cout << fmt::format("true plane {} ({}, {:.0f} m2, n ({:.2f}, {:.2f}, {:.2f}), d {:.2f}): {} landmarks\n", tp.id,
                             tp.kind, area, tp.n.x(), tp.n.y(), tp.n.z(), tp.d, ids.size());
    for (long id : ids) {
      const History& h = hist.at(id);
      const double off_then = offset_from(moved(h.last, correction_at(h.last_obs)), tp);
      const double off_start = offset_from(moved(h.last, c0), tp);
      std::cout << fmt::format("  {:>5}: first {:6.1f} s, last observed {:6.1f} s, left {:>8}, {:4d} obs, "
                               "offset then {:+.3f} m, from start {:+.3f} m\n",
                               id, sec(h.first), sec(h.last_obs), h.left < 0 ? std::string("in state") : fmt::format("{:.1f} s", sec(h.left)),
                               h.observations, off_then, off_start);
    }
  }
  std::cout << fmt::format("landmarks {} (with an outline and a true plane {})\n", hist.size(), true_of.size());

  // Merged landmarks (full mode): each with its true plane and that of the landmark it went into.
  const auto true_plane_of = [&](const History& h) -> long {
    if (h.last.outline.size() < 3) return -1;
    MapPlane m = h.last;
    m.merged_into = -1;
    const PlaneMapEvalResult r = evaluate_plane_map(truth, {moved(m, correction_at(h.last_obs))}, PlaneMapEvalOptions{});
    for (const TruePlaneResult& tp : r.planes)
      if (!tp.covering.empty()) return tp.id;
    return -1;
  };
  for (const auto& [id, h] : hist) {
    if (h.last.merged_into < 0) continue;
    const auto into = hist.find(h.last.merged_into);
    const long t_from = true_plane_of(h), t_into = into == hist.end() ? -1 : true_plane_of(into->second);
    std::cout << fmt::format("merged {} (true {}, first {:.1f} s, last observed {:.1f} s, {} obs) into {} (true {}){}\n", id,
                             t_from, sec(h.first), sec(h.last_obs), h.observations, h.last.merged_into, t_into,
                             t_from == t_into && t_from >= 0 ? "" : "  DIFFERENT");
  }

  // The floor over time.
  std::cout << fmt::format("floor over time (bins of {:.0f} s): frames with a floor observation, floor ids observed, "
                           "errors of the estimate in the start frame: height (min / max), horizontal (max), yaw (min / max)\n", a.bin);
  std::size_t k = 0;
  for (double b0 = 0.0; k < observed.size(); b0 += a.bin) {
    int frames = 0, with_floor = 0;
    std::set<long> ids;
    double zmin = 1e9, zmax = -1e9, hmax = 0.0, ymin = 1e9, ymax = -1e9;
    for (; k < observed.size() && sec(observed[k].first) < b0 + a.bin; ++k) {
      ++frames;
      bool any = false;
      for (long id : observed[k].second)
        if (floor_ids.count(id)) any = true, ids.insert(id);
      with_floor += any;
      const std::size_t i = nearest(est_traj, observed[k].first), j = nearest(gt, observed[k].first);
      if (std::abs(est_traj.stamps[i] - observed[k].first) > seconds_to_ns(0.05)) continue;
      const Vec3 e = c0.R * est_traj.p_BinW[i] + c0.t - gt.p_BinW[j];
      zmin = std::min(zmin, e.z()), zmax = std::max(zmax, e.z());
      hmax = std::max(hmax, e.head<2>().norm());
      // The yaw error about gravity in the start frame.
      const Mat3 dR = c0.R * est_traj.q_BtoW[i].toRotationMatrix() * gt.q_BtoW[j].toRotationMatrix().transpose();
      const double yaw = std::atan2(dR(1, 0), dR(0, 0)) * 180.0 / M_PI;
      ymin = std::min(ymin, yaw), ymax = std::max(ymax, yaw);
    }
    std::string s;
    for (long id : ids) s += fmt::format(" {}", id);
    std::cout << fmt::format("  {:5.1f}-{:5.1f} s: {:3d}/{:3d} frames;{} ; dz {:+.2f} / {:+.2f} m, horizontal <= {:.2f} m, "
                             "yaw {:+.2f} / {:+.2f} deg\n", b0, b0 + a.bin, with_floor, frames, s.empty() ? " -" : s, zmin, zmax,
                             hmax, ymin, ymax);
  }
  for (const auto& [t, ids] : observed) {
    if (sec(t) < a.trace_from || sec(t) > a.trace_to) continue;
    const std::size_t i = nearest(est_traj, t), j = nearest(gt, t);
    const Vec3 e = c0.R * est_traj.p_BinW[i] + c0.t - gt.p_BinW[j];
    std::string s;
    for (long id : ids) {
      const auto tp = true_of.find(id);
      s += tp == true_of.end() ? fmt::format(" {}(-)", id) : fmt::format(" {}({})", id, tp->second);
    }
    std::cout << fmt::format("  {:7.2f} s: error ({:+.3f}, {:+.3f}, {:+.3f}) m; observed{}\n", sec(t), e.x(), e.y(), e.z(), s);
  }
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
    else if (k == "--mode") a.mode = value();
    else if (k == "--min-area") a.min_area = std::stod(value());
    else if (k == "--bin") a.bin = std::stod(value());
    else if (k == "--trace") {
      a.trace_from = std::stod(value());
      a.trace_to = std::stod(value());
    }
    else {
      std::cerr << "usage: plane_history --dataset D [--config C] [--mode planes|full] [--min-area A] [--bin S] [--trace FROM TO]\n";
      return 2;
    }
  }
  if (a.dataset.empty()) {
    std::cerr << "--dataset is required\n";
    return 2;
  }
  return run(a);
}
