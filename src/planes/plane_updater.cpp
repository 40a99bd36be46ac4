#include "pgdvio/planes/plane_updater.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/core/camera_pose.hpp"
#include "pgdvio/planes/plane_measurement.hpp"

#include <opencv2/imgproc.hpp>

namespace pgdvio {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

/// The estimated calibration a plane measurement depends on: the extrinsics and the depth scale
/// (intrinsics do not enter).
std::vector<const Variable*> extrinsic_vars(const State& s) {
  std::vector<const Variable*> out;
  for (const Variable* v : {&s.extrinsic_rot_var(), &s.extrinsic_pos_var(), &s.depth_scale_var()})
    if (v->active()) out.push_back(v);
  return out;
}

int columns(const std::vector<const Variable*>& vars) {
  int n = 0;
  for (const Variable* v : vars) n += v->size;
  return n;
}

/// A plane seen from clone `c` (Π_C and its hull in {C}) moved to {G} at the clone's estimate:
/// into `Pi_G` (left as it is when the plane cannot be moved) and `hull_G`.
/// Both are as the depth image reads them: divided by the depth scale first.
void patch_in_global(const State& s, const Clone& c, const Vec3& Pi_C, const std::vector<Vec3>& hull_C,
                     Vec3& Pi_G, std::vector<Vec3>& hull_G) {
  const CameraPose cam = camera_pose(c.R_GtoI, c.p_IinG, s.R_ItoC(), s.p_IinC());
  const double scale = s.depth_scale();
  Pi_G = plane_in_global(c.R_GtoI, c.p_IinG, s.R_ItoC(), s.p_IinC(), Pi_C / scale).value_or(Pi_G);
  hull_G.clear();
  for (const Vec3& x_C : hull_C) hull_G.push_back(cam.R_GtoC.transpose() * (x_C / scale) + cam.p_CinG);
}

/// Where an observation lies, in {C}: the extractor's centroid of its points, else its hull's mean,
/// else (an observation with neither) its closest point to the camera; moved onto its plane.
Vec3 patch_point_in_camera(const PlaneObservation& p) {
  Vec3 x = p.Pi_C;
  if (p.num_points > 0) {
    x = p.centroid;
  } else if (!p.hull.empty()) {
    x.setZero();
    for (std::size_t i = 0; i < p.hull.size(); ++i) x += p.hull_point(i);
    x /= static_cast<double>(p.hull.size());
  }
  const double d = p.Pi_C.norm();
  if (d <= 0.0) return x;
  const Vec3 n = p.Pi_C / d;
  return x - (n.dot(x) - d) * n;
}

}  // namespace

double plane_gap_at(const Vec3& Pi_a, const Vec3& Pi_b, const Vec3& x) {
  const double d_a = Pi_a.norm(), d_b = Pi_b.norm();
  if (d_a <= 0.0 || d_b <= 0.0) return std::numeric_limits<double>::infinity();
  return std::abs((Pi_a.dot(x) / d_a - d_a) - (Pi_b.dot(x) / d_b - d_b));
}

PlaneUpdater::PlaneUpdater(const PlaneUpdaterOptions& options) : options_(options) {
  PGDVIO_ASSERT(options_.min_observations >= 1 && options_.sigma_scale > 0.0);
  PGDVIO_ASSERT(options_.chi2_confidence > 0.0 && options_.chi2_confidence < 1.0);
  PGDVIO_ASSERT(options_.max_unseen_frames >= 0);
}

Mat3 PlaneUpdater::measurement_covariance(const PlaneObservation& p) const {
  // The extractor's covariance comes from thousands of points with independent noise; real depth
  // errors are correlated across the plane, hence the floor. It also holds the bias of fits at
  // grazing incidence, which the Cramér-Rao bound leaves out (tests/planes/test_plane_grazing.cpp).
  const double k = options_.sigma_scale * options_.sigma_scale;
  return k * p.cov_Pi + options_.sigma_floor * options_.sigma_floor * Mat3::Identity();
}

std::optional<PlaneUpdater::Observation> PlaneUpdater::prepare(const PlaneObservation& p, Timestamp t) const {
  const Eigen::LLT<Mat3> llt(measurement_covariance(p));
  if (llt.info() != Eigen::Success) return std::nullopt;
  Observation o;
  o.t = t;
  o.Pi_C = p.Pi_C;
  o.L_inv = llt.matrixL().solve(Mat3::Identity());
  for (std::size_t i = 0; i < p.hull.size(); ++i) o.hull_C.push_back(p.hull_point(i));
  return o;
}

std::optional<long> PlaneUpdater::associate(const std::map<long, Vec3>& planes_G, const Vec3& Pi_G,
                                            const Vec3& at_G) const {
  const Vec3 n = Pi_G.normalized();
  const Vec3 origin = Vec3::Zero();
  const Vec3& x = options_.distance_at_patch ? at_G : origin;
  const double max_angle = options_.max_normal_angle_deg * kDegToRad;
  std::optional<long> best;
  double best_cost = 0.0;
  for (const auto& [id, P] : planes_G) {
    const double angle = std::acos(std::clamp(n.dot(P.normalized()), -1.0, 1.0));
    const double dd = plane_gap_at(Pi_G, P, x);
    if (angle > max_angle || dd > options_.max_distance) continue;
    const double cost = angle / max_angle + dd / options_.max_distance;
    if (!best || cost < best_cost) {
      best = id;
      best_cost = cost;
    }
  }
  return best;
}

bool PlaneUpdater::linearize(const State& state, const PlaneLandmark* plane, const Vec3& Pi_G,
                             const Observation& o, std::vector<const Variable*>& vars, MatX& H_x,
                             VecX& r, MatX* H_f) const {
  const Clone* c = state.clone_at(o.t);
  if (!c) return false;
  // Residual at the current estimate, Jacobians at the linearization points (first estimates).
  // The depth image reads s Π_C with the depth scale s (1 unless estimated): d(s Π_C) = s dΠ_C + Π_C ds.
  const Vec3 z = predict_plane(c->R_GtoI, c->p_IinG, state.R_ItoC(), state.p_IinC(), Pi_G);
  PlaneMeasurementJacobians J;
  const Vec3 z_lin = predict_plane(c->R_GtoI_lin, c->p_IinG_lin, state.R_ItoC(), state.p_IinC(),
                                   plane ? plane->Pi_G_lin : Pi_G, &J);
  const double scale = state.depth_scale();
  const Mat3 Ls = scale * o.L_inv;
  vars = {&c->var};
  const std::vector<const Variable*> ext = extrinsic_vars(state);
  vars.insert(vars.end(), ext.begin(), ext.end());
  H_x = MatX::Zero(3, 6 + columns(ext));
  H_x.leftCols<6>() = Ls * J.d_pose;
  int col = 6;
  if (state.extrinsic_rot_var().active()) {
    H_x.middleCols<3>(col) = Ls * J.d_ext_rot;
    col += 3;
  }
  if (state.extrinsic_pos_var().active()) {
    H_x.middleCols<3>(col) = Ls * J.d_ext_pos;
    col += 3;
  }
  if (state.depth_scale_var().active()) H_x.col(col) = o.L_inv * z_lin;
  if (H_f) *H_f = Ls * J.d_plane;
  r = o.L_inv * (o.Pi_C - scale * z);
  return true;
}

double PlaneUpdater::gate_multiplier(int dof) const {
  const boost::math::chi_squared dist(dof);
  return boost::math::quantile(dist, options_.chi2_confidence) / State::chi2_quantile95(dof);
}

bool PlaneUpdater::update_landmark(State& state, long id, const Observation& o) {
  const PlaneLandmark* plane = state.plane(id);
  PGDVIO_ASSERT(plane != nullptr);
  std::vector<const Variable*> vars;
  MatX H_x, H_f;
  VecX r;
  if (!linearize(state, plane, plane->Pi_G, o, vars, H_x, r, &H_f)) return false;
  MatX H(3, H_x.cols() + 3);
  H << H_x, H_f;
  vars.push_back(&plane->var);
  const MatX I = MatX::Identity(3, 3);  // whitened
  if (!state.chi2_test(vars, H, r, I, gate_multiplier(3)).accepted) return false;
  state.update(vars, H, r, I);
  return true;
}

bool PlaneUpdater::add_landmark(State& state, long id, const Candidate& c) {
  // Every observation of the candidate on the window's clones, stacked: the first 3 rows (after
  // QR) initialize the plane, the rest are gated and update the state (State::add_plane).
  std::vector<const Variable*> vars;
  std::vector<MatX> Hs;
  std::vector<MatX> Hfs;
  std::vector<VecX> rs;
  for (const Observation& o : c.obs) {
    std::vector<const Variable*> v;
    MatX H_x, H_f;
    VecX r;
    if (!linearize(state, nullptr, c.Pi_G, o, v, H_x, r, &H_f)) continue;
    vars.push_back(v.front());  // the clone; the extrinsics go last
    Hs.push_back(std::move(H_x));
    Hfs.push_back(std::move(H_f));
    rs.push_back(std::move(r));
  }
  const int m = static_cast<int>(Hs.size());
  if (m == 0) return false;
  const std::vector<const Variable*> ext = extrinsic_vars(state);
  vars.insert(vars.end(), ext.begin(), ext.end());
  const int ext_cols = columns(ext);
  MatX H_x = MatX::Zero(3 * m, 6 * m + ext_cols), H_f(3 * m, 3);
  VecX r(3 * m);
  for (int k = 0; k < m; ++k) {
    H_x.block<3, 6>(3 * k, 6 * k) = Hs[k].leftCols<6>();
    if (ext_cols > 0) H_x.block(3 * k, 6 * m, 3, ext_cols) = Hs[k].rightCols(ext_cols);
    H_f.middleRows<3>(3 * k) = Hfs[k];
    r.segment<3>(3 * k) = rs[k];
  }
  const int dof = 3 * m - 3;
  const double multiplier = dof > 0 ? gate_multiplier(dof) : 1.0;
  return state.add_plane(id, c.Pi_G, vars, H_x, H_f, r, 1.0, multiplier, c.Pi_G).accepted;
}

void PlaneUpdater::marginalize_lost(State& state, PlaneUpdateStats& s) {
  std::vector<long> drop;
  for (const auto& [id, plane] : state.planes()) {
    const auto l = landmarks_.find(id);
    if (l == landmarks_.end() || frame_ - l->second.last_seen <= options_.marginalize_after_frames) continue;
    if (l->second.max_area >= options_.permanent_area &&
        l->second.observations >= options_.permanent_observations)
      continue;
    drop.push_back(id);
  }
  for (long id : drop) {
    retired_.push_back(map_entry(state, id, *state.plane(id)));
    retired_.back().in_state = false;
    retired_seen_.push_back(landmarks_.at(id).last_seen);
    state.marginalize_plane(id);
    landmarks_.erase(id);
    ++s.marginalized;
  }
}

PlaneUpdateStats PlaneUpdater::update(State& state, const std::vector<PlaneObservation>& planes,
                                      Timestamp t_clone) {
  ++frame_;
  PlaneUpdateStats s;
  s.observations = static_cast<int>(planes.size());
  const Clone* clone = state.clone_at(t_clone);
  PGDVIO_ASSERT(clone != nullptr);
  marginalize_merged(state, s);
  std::map<long, Vec3> landmarks_G, candidates_G;
  for (const auto& [id, p] : state.planes()) {
    const auto l = landmarks_.find(id);
    if (options_.max_unseen_frames > 0 && l != landmarks_.end() &&
        frame_ - std::max(l->second.last_seen, l->second.last_absorbed) > options_.max_unseen_frames)
      continue;
    landmarks_G[id] = p.Pi_G;
  }
  for (const auto& [id, c] : candidates_) candidates_G[id] = c.Pi_G;
  std::vector<long> taken, candidates_taken;
  // Largest first: when two patches of one plane are seen, the larger one is used.
  std::vector<const PlaneObservation*> order;
  for (const PlaneObservation& p : planes) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(),
                   [](const PlaneObservation* a, const PlaneObservation* b) { return a->area > b->area; });
  for (const PlaneObservation* pp : order) {
    const PlaneObservation& p = *pp;
    if (p.area < options_.min_area) {
      ++s.too_small;
      continue;
    }
    const auto o = prepare(p, t_clone);
    const double scale = state.depth_scale();  // the extractor's plane is as the depth image reads it
    const auto Pi_G =
        plane_in_global(clone->R_GtoI, clone->p_IinG, state.R_ItoC(), state.p_IinC(), p.Pi_C / scale);
    if (!o || !Pi_G) {
      ++s.degenerate;
      continue;
    }
    const CameraPose cam = camera_pose(clone->R_GtoI, clone->p_IinG, state.R_ItoC(), state.p_IinC());
    const Vec3 at_G = cam.R_GtoC.transpose() * (patch_point_in_camera(p) / scale) + cam.p_CinG;
    const auto taken_already = [](const std::vector<long>& ids, long id) {
      return std::find(ids.begin(), ids.end(), id) != ids.end();
    };
    if (const auto id = associate(landmarks_G, *Pi_G, at_G)) {
      // A second patch of the same plane in one frame (split by an occluder, or two coplanar
      // surfaces) is not a new plane: only the largest is used.
      if (taken_already(taken, *id)) {
        ++s.coplanar;
        continue;
      }
      ++s.associated;
      taken.push_back(*id);
      if (!update_landmark(state, *id, *o)) {
        ++s.rejected;
        continue;
      }
      ++s.updated;
      record(state, *id, state.plane(*id)->Pi_G, *o, p.area);
      continue;
    }
    const auto cid = associate(candidates_G, *Pi_G, at_G);
    if (cid && taken_already(candidates_taken, *cid)) {
      ++s.coplanar;
      continue;
    }
    const long key = cid ? *cid : next_id_++;
    candidates_taken.push_back(key);
    Candidate& c = candidates_[key];
    c.Pi_G = *Pi_G;
    c.obs.push_back(*o);
    c.max_area = std::max(c.max_area, p.area);
  }
  promote_candidates(state, s);
  marginalize_lost(state, s);
  s.candidates = static_cast<int>(candidates_.size());
  return s;
}

void PlaneUpdater::promote_candidates(State& state, PlaneUpdateStats& s) {
  for (auto it = candidates_.begin(); it != candidates_.end();) {
    Candidate& c = it->second;
    // Observations on clones that left the window can no longer be linearized.
    c.obs.erase(std::remove_if(c.obs.begin(), c.obs.end(),
                               [&](const Observation& o) { return state.clone_at(o.t) == nullptr; }),
                c.obs.end());
    if (c.obs.empty()) {
      it = candidates_.erase(it);
      continue;
    }
    if (static_cast<int>(c.obs.size()) < options_.min_observations ||
        static_cast<int>(state.planes().size()) >= options_.max_planes) {
      ++it;
      continue;
    }
    if (add_landmark(state, it->first, c)) {
      ++s.added;
      for (const Observation& o : c.obs) record(state, it->first, state.plane(it->first)->Pi_G, o, 0.0);
      landmarks_[it->first].max_area = c.max_area;
    } else {
      ++s.add_failed;
    }
    it = candidates_.erase(it);  // a refused candidate starts over rather than retry each frame
  }
}

void PlaneUpdater::record(const State& state, long id, const Vec3& Pi_G, const Observation& o, double area) {
  Landmark& ol = landmarks_[id];
  ol.last_seen = frame_;
  ol.max_area = std::max(ol.max_area, area);
  const Clone* c = state.clone_at(o.t);
  if (!c) return;
  if (ol.observations == 0) {  // the in-plane basis is fixed by the first estimate
    const Vec3 n = Pi_G.normalized();
    ol.origin = Pi_G;
    ol.axis_u = n.unitOrthogonal();
    ol.axis_v = n.cross(ol.axis_u);
  }
  ++ol.observations;
  ol.latest = o;
  ol.latest_Pi_G = Pi_G;
  patch_in_global(state, *c, o.Pi_C, o.hull_C, ol.latest_Pi_G, ol.latest_hull_G);
  ol.sum_n_G += ol.latest_Pi_G.normalized();
  ++ol.normals;
  if (o.hull_C.empty()) return;
  extend_outline(ol, ol.latest_hull_G);
}

void PlaneUpdater::extend_outline(Landmark& ol, const std::vector<Vec3>& x_G) {
  std::vector<cv::Point2f> uv;
  for (const Eigen::Vector2d& h : ol.hull) uv.emplace_back(static_cast<float>(h.x()), static_cast<float>(h.y()));
  for (const Vec3& x_in_G : x_G) {
    const Vec3 x = x_in_G - ol.origin;
    uv.emplace_back(static_cast<float>(x.dot(ol.axis_u)), static_cast<float>(x.dot(ol.axis_v)));
  }
  if (uv.empty()) return;
  std::vector<cv::Point2f> hull;
  cv::convexHull(uv, hull, /*clockwise=*/false);
  ol.hull.clear();
  for (const cv::Point2f& p : hull) ol.hull.emplace_back(p.x, p.y);
}

std::vector<Vec3> PlaneUpdater::outline_points(const Landmark& ol, const Vec3& Pi_G) const {
  // The outline's corners, moved onto the plane as estimated now.
  const Vec3 n = Pi_G.normalized();
  std::vector<Vec3> out;
  for (const Eigen::Vector2d& h : ol.hull) {
    const Vec3 x = ol.origin + h.x() * ol.axis_u + h.y() * ol.axis_v;
    out.push_back(x - (n.dot(x) - Pi_G.norm()) * n);
  }
  return out;
}

MapPlane PlaneUpdater::map_entry(const State& state, long id, const PlaneLandmark& p) const {
  MapPlane m;
  m.id = id;
  m.d = p.Pi_G.norm();
  m.n = p.Pi_G / m.d;
  m.cov_Pi = state.covariance().block<3, 3>(p.var.offset, p.var.offset);
  if (const auto l = landmarks_.find(id); l != landmarks_.end()) {
    m.area = l->second.max_area;
    m.observations = l->second.observations;
    m.outline = outline_points(l->second, p.Pi_G);
    m.merged_into = l->second.merge_into;
    m.normal_spread_deg = normal_spread_deg(l->second.sum_n_G, l->second.normals);
  }
  return m;
}

std::vector<MapPlane> PlaneUpdater::plane_map(const State& state) const {
  std::vector<MapPlane> out = retired_;
  for (const auto& [id, p] : state.planes()) out.push_back(map_entry(state, id, p));
  return out;
}

MapPlane PlaneUpdater::latest_entry(const State& state, long id, const Landmark& l) const {
  MapPlane m = map_entry(state, id, *state.plane(id));
  Vec3 Pi_G = l.latest_Pi_G;
  m.outline = l.latest_hull_G;
  if (const Clone* c = state.clone_at(l.latest->t)) {
    // The clone is still in the window: its current estimate places the patch.
    patch_in_global(state, *c, l.latest->Pi_C, l.latest->hull_C, Pi_G, m.outline);
  }
  m.d = Pi_G.norm();
  m.n = Pi_G / m.d;
  for (Vec3& x : m.outline) x -= (m.n.dot(x) - m.d) * m.n;  // onto the plane
  return m;
}

std::vector<MapPlane> PlaneUpdater::local_map(const State& state, int frames) const {
  std::vector<MapPlane> out;
  for (const auto& [id, p] : state.planes()) {
    const auto l = landmarks_.find(id);
    if (l == landmarks_.end() || !l->second.latest || l->second.merge_into >= 0) continue;
    if (frame_ - l->second.last_seen < frames) out.push_back(latest_entry(state, id, l->second));
  }
  return out;
}

std::vector<MapPlane> PlaneUpdater::global_map(const State& state, int frames) const {
  std::vector<MapPlane> out;
  for (std::size_t i = 0; i < retired_.size(); ++i)
    if (retired_[i].merged_into < 0 && frame_ - retired_seen_[i] >= frames) out.push_back(retired_[i]);
  for (const auto& [id, p] : state.planes()) {
    const auto l = landmarks_.find(id);
    if (l != landmarks_.end() && (l->second.merge_into >= 0 || (l->second.latest && frame_ - l->second.last_seen < frames)))
      continue;
    out.push_back(map_entry(state, id, p));
  }
  return out;
}

void PlaneUpdater::merge(long drifting, long reference) {
  const auto d = landmarks_.find(drifting);
  PGDVIO_ASSERT(d != landmarks_.end());
  if (const auto r = landmarks_.find(reference); r != landmarks_.end()) {
    d->second.merge_into = reference;
    r->second.last_absorbed = frame_;
    return;
  }
  for (MapPlane& m : retired_)
    if (m.id == reference && m.merged_into < 0) {
      m.merged_into = drifting;
      extend_outline(d->second, m.outline);
    }
}

void PlaneUpdater::marginalize_merged(State& state, PlaneUpdateStats& s) {
  std::vector<long> drop;
  for (const auto& [id, l] : landmarks_)
    if (l.merge_into >= 0 && state.plane(id)) drop.push_back(id);
  for (long id : drop) {
    const Landmark& l = landmarks_.at(id);
    const PlaneLandmark& p = *state.plane(id);
    retired_.push_back(map_entry(state, id, p));
    retired_.back().in_state = false;
    retired_.back().merged_into = l.merge_into;
    retired_seen_.push_back(l.last_seen);
    if (const auto r = landmarks_.find(l.merge_into); r != landmarks_.end())
      extend_outline(r->second, outline_points(l, p.Pi_G));
    state.marginalize_plane(id);
    landmarks_.erase(id);
    ++s.merged;
  }
}

}  // namespace pgdvio
