#include "pgdvio/points/point_updater.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <boost/math/distributions/chi_squared.hpp>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/points/point_projection.hpp"
#include "pgdvio/points/stage_clock.hpp"

namespace pgdvio {

/// One feature's linearized measurements r ≈ H_x δx + H_f δf + n (Eq. 13), stacked over views.
struct PointUpdater::System {
  std::vector<const Variable*> vars;  ///< active variables, in the column order of H_x
  MatX H_x;
  MatX H_f;
  VecX r;
  Vec3 p_FinG = Vec3::Zero();
  Vec3 p_FinG_lin = Vec3::Zero();  ///< the point the Jacobians were evaluated at
};

namespace {

/// The estimated camera-model variables, in a fixed order after the clone columns.
std::vector<const Variable*> camera_vars(const State& s) {
  std::vector<const Variable*> out;
  for (const Variable* v : {&s.extrinsic_rot_var(), &s.extrinsic_pos_var(), &s.intrinsics_var(),
                            &s.depth_scale_var()})
    if (v->active()) out.push_back(v);
  return out;
}

/// The depth scale's column in a row laid out as camera_vars from `calib_col` (it comes last).
int depth_scale_col(const State& s, int calib_col) {
  int c = calib_col;
  for (const Variable* v : {&s.extrinsic_rot_var(), &s.extrinsic_pos_var(), &s.intrinsics_var()})
    if (v->active()) c += v->size;
  return c;
}

/// Writes one view's 2-row Jacobian: clone pose at `clone_col`, the camera variables after
/// `calib_col` (in camera_vars order).
void fill_rows(const State& s, const PointProjectionJacobians& J, int row, int clone_col,
               int calib_col, MatX& H) {
  H.block<2, 6>(row, clone_col) = J.d_pose;
  int c = calib_col;
  if (s.extrinsic_rot_var().active()) {
    H.block<2, 3>(row, c) = J.d_ext_rot;
    c += 3;
  }
  if (s.extrinsic_pos_var().active()) {
    H.block<2, 3>(row, c) = J.d_ext_pos;
    c += 3;
  }
  if (s.intrinsics_var().active()) H.block<2, CameraModel::kNumIntrinsics>(row, c) = J.d_intrinsics;
}

/// Removes the feature from r ≈ H_x δx + H_f δf + n by projecting onto the left nullspace of H_f
/// (the last m − 3 columns of Q in H_f = QR). Q is orthonormal, so the noise stays σ² I.
void nullspace_project(MatX& H_x, MatX& H_f, VecX& r) {
  const Eigen::Index m = H_f.rows();
  const Eigen::HouseholderQR<MatX> qr(H_f);
  H_x.applyOnTheLeft(qr.householderQ().adjoint());
  r.applyOnTheLeft(qr.householderQ().adjoint());
  H_x = H_x.bottomRows(m - 3).eval();
  r = r.tail(m - 3).eval();
  H_f.resize(0, 3);
}

/// Measurement compression: with n ~ N(0, σ² I) the EKF update of r ≈ H δx + n depends on H and r
/// only through HᵀH and Hᵀr (K r = P (HᵀH P + σ² I)⁻¹ Hᵀ r, and likewise the covariance), so any
/// H', r' with H'ᵀH' = HᵀH and H'ᵀr' = Hᵀr and at most as many rows as columns give the same
/// update, as the QR form R1, Q1ᵀ r does. Forming HᵀH takes half the flops of a Householder QR of
/// the tall stack, at better speed per flop (the largest cost of a frame where many tracks end).
/// With the pivoted factorization Π HᵀH Πᵀ = L D Lᵀ: H' = D^½ Lᵀ Π, r' = D^-½ L⁻¹ Π Hᵀ r. Pivots at
/// round-off level (directions no row sees, e.g. the global position and yaw of every clone at
/// once) carry no information and are dropped.
void compress(MatX& H, VecX& r) {
  if (H.rows() <= H.cols()) return;
  constexpr double kRelativePivot = 1e-12;  // pivots below this fraction of the largest: none
  const Eigen::Index n = H.cols();
  MatX M = MatX::Zero(n, n);
  M.selfadjointView<Eigen::Lower>().rankUpdate(H.transpose());
  const VecX b = H.transpose() * r;
  const Eigen::LDLT<MatX, Eigen::Lower> ldlt(M);
  VecX y = ldlt.transpositionsP() * b;
  ldlt.matrixL().solveInPlace(y);
  const MatX PtL = ldlt.transpositionsP().transpose() * MatX(ldlt.matrixL());  // Πᵀ L
  const VecX& d = ldlt.vectorD();
  const double cutoff = kRelativePivot * d.maxCoeff();
  Eigen::Index rows = 0;
  for (Eigen::Index i = 0; i < n; ++i) rows += d(i) > cutoff;
  H.resize(rows, n);
  r.resize(rows);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(d(i) > cutoff)) continue;
    const double s = std::sqrt(d(i));
    H.row(k) = s * PtL.col(i).transpose();
    r(k) = y(i) / s;
    ++k;
  }
}

/// Stacks several systems into one over the union of their variables.
void stack(const std::vector<MatX>& Hs, const std::vector<VecX>& rs,
           const std::vector<std::vector<const Variable*>>& vars, std::vector<const Variable*>& all,
           MatX& H, VecX& r) {
  std::map<const Variable*, int> col;
  int cols = 0, rows = 0;
  for (size_t k = 0; k < Hs.size(); ++k) {
    rows += static_cast<int>(Hs[k].rows());
    for (const Variable* v : vars[k])
      if (col.emplace(v, cols).second) {
        all.push_back(v);
        cols += v->size;
      }
  }
  H = MatX::Zero(rows, cols);
  r.resize(rows);
  int row = 0;
  for (size_t k = 0; k < Hs.size(); ++k) {
    int src = 0;
    for (const Variable* v : vars[k]) {
      H.block(row, col[v], Hs[k].rows(), v->size) = Hs[k].middleCols(src, v->size);
      src += v->size;
    }
    r.segment(row, Hs[k].rows()) = rs[k];
    row += static_cast<int>(Hs[k].rows());
  }
}

// Per-feature systems that passed the gate, stacked into one EKF update over the union of their
// variables and QR-compressed; MSCKF and SLAM features are applied the same way.
struct UpdateBatch {
  std::vector<MatX> Hs;
  std::vector<VecX> rs;
  std::vector<std::vector<const Variable*>> vars;

  void add(MatX&& H, VecX&& r, std::vector<const Variable*>&& v) {
    Hs.push_back(std::move(H));
    rs.push_back(std::move(r));
    vars.push_back(std::move(v));
  }
  int size() const { return static_cast<int>(Hs.size()); }
  /// Applies the stacked update; returns the number of rows after compression (0 when empty).
  int apply(State& state, double pixel_sigma2) const {
    if (Hs.empty()) return 0;
    std::vector<const Variable*> all;
    MatX H;
    VecX r;
    stack(Hs, rs, vars, all, H, r);
    compress(H, r);
    state.update(all, H, r, pixel_sigma2);
    return static_cast<int>(r.size());
  }
};

}  // namespace

InnovationBiasTest::InnovationBiasTest(int window, double confidence)
    : window_(window), threshold_(boost::math::quantile(boost::math::chi_squared(2), confidence)) {
  PGDVIO_ASSERT(window > 0 && confidence > 0.0 && confidence < 1.0);
}

bool InnovationBiasTest::add(const Vec2& w) {
  w_.push_back(w);
  if (static_cast<int>(w_.size()) > window_) w_.pop_front();
  return static_cast<int>(w_.size()) == window_ && statistic() > threshold_;
}

double InnovationBiasTest::statistic() const {
  if (w_.empty()) return 0.0;
  Vec2 sum = Vec2::Zero();
  for (const Vec2& x : w_) sum += x;
  return sum.squaredNorm() / static_cast<double>(w_.size());
}

PointUpdater::PointUpdater(const PointUpdaterOptions& options)
    : options_(options), noise_(options.noise), tri_(options.triangulation) {
  PGDVIO_ASSERT(options_.min_track_length >= 2 && options_.pixel_sigma > 0.0);
  PGDVIO_ASSERT(options_.chi2_confidence > 0.0 && options_.chi2_confidence < 1.0);
}

double PointUpdater::chi2_threshold(int dof) {
  PGDVIO_ASSERT(dof > 0);
  auto it = chi2_table_.find(dof);
  if (it == chi2_table_.end()) {
    const boost::math::chi_squared dist(dof);
    it = chi2_table_.emplace(dof, boost::math::quantile(dist, options_.chi2_confidence)).first;
  }
  return options_.chi2_multiplier * it->second;
}

MatX PointUpdater::innovation_covariance(const State& state, const System& sys) const {
  // S = H P_vv Hᵀ + σ² I over the feature's own variables only: much cheaper than going
  // through the full covariance, and the gate runs once per feature.
  const MatX P = state.covariance_of(sys.vars);
  MatX S = sys.H_x * P.selfadjointView<Eigen::Lower>() * sys.H_x.transpose();
  S.diagonal().array() += pixel_sigma() * pixel_sigma();
  return S;
}

bool PointUpdater::gate(const State& state, const System& sys, PointUpdateStats& s) {
  return gate(innovation_covariance(state, sys), sys.r, s);
}

bool PointUpdater::gate(const MatX& S, const VecX& r, PointUpdateStats& s) {
  const Eigen::LLT<MatX> llt(S);
  if (llt.info() != Eigen::Success) return false;
  const double chi2 = r.dot(llt.solve(r));
  const int dof = static_cast<int>(r.size());
  const bool pass = chi2 <= chi2_threshold(dof);
  (pass ? s.chi2_accepted : s.chi2_rejected).push_back(chi2 / dof);
  return pass;
}

std::vector<TriangulationView> PointUpdater::track_views(const State& state,
                                                         const FeatureTrack& track,
                                                         std::vector<const Clone*>* clones,
                                                         std::vector<Vec2>* pixels,
                                                         bool at_linearization) const {
  std::vector<TriangulationView> views;
  const CameraModel& cam = state.camera();
  for (size_t i = 0; i < track.size(); ++i) {
    const Clone* c = state.clone_at(track.times[i]);
    if (!c) continue;
    const CameraPose pose = at_linearization
                                ? camera_pose(c->R_GtoI_lin, c->p_IinG_lin, state.R_ItoC(), state.p_IinC())
                                : camera_pose(c->R_GtoI, c->p_IinG, state.R_ItoC(), state.p_IinC());
    const PointObservation& o = track.observations[i];
    // Undistort with the current intrinsics: they may have been refined since tracking, so
    // the pixel may have no inverse any more; that view is left out.
    const std::optional<Vec2> uv = cam.try_undistort(o.pixel);
    if (!uv) continue;
    // The depth image reads depth_scale() times the true depth: triangulate with the true one.
    views.push_back({pose.R_GtoC, pose.p_CinG, *uv, o.depth / state.depth_scale()});
    if (clones) clones->push_back(c);
    if (pixels) pixels->push_back(o.pixel);
  }
  return views;
}

bool PointUpdater::linearize_track(const State& state, const FeatureTrack& track, System& sys,
                                   PointUpdateStats& s, bool sample) {
  std::vector<const Clone*> clones;
  std::vector<Vec2> pixels;
  std::vector<TriangulationView> views = track_views(state, track, &clones, &pixels);
  const CameraModel& cam = state.camera();
  if (static_cast<int>(views.size()) < options_.min_track_length) {
    ++s.msckf_too_short;
    return false;
  }
  // Depths that disagree with the rest of the track are dropped here, for the depth rows too.
  std::vector<double> depths;
  for (const TriangulationView& v : views) depths.push_back(v.depth);
  int dropped = 0;
  std::optional<Vec3> solved;
  const auto f = triangulate_consistent(views, cam.fx, tri_, &dropped, &solved);
  s.depth_outliers += dropped;
  if (sample && solved) sample_noise(views, depths, *solved, cam.fx);
  if (!f) {
    ++s.msckf_no_triangulation;
    return false;
  }
  sys.p_FinG = *f;
  // The Jacobians are evaluated at the clones' linearization poses (first estimates) with the
  // point triangulated from those same poses: one consistent configuration, whose rows see
  // nothing of a global yaw or translation. The residual uses the current poses and point. (With
  // the point triangulated from the current poses instead, the mixed configuration gave the
  // depth-mode NEES test 5.3 instead of 3.4 for position.)
  std::optional<Vec3> f_lin = f;
  if (state.options().first_estimate_jacobians) {
    std::vector<TriangulationView> lin_views = track_views(state, track, nullptr, nullptr, true);
    for (size_t k = 0; k < lin_views.size(); ++k) lin_views[k].depth = views[k].depth;
    f_lin = triangulate(lin_views, cam.fx, tri_);
    if (!f_lin) {
      ++s.msckf_no_triangulation;
      return false;
    }
  }
  sys.p_FinG_lin = *f_lin;
  sys.vars.clear();
  for (const Clone* c : clones) sys.vars.push_back(&c->var);
  const std::vector<const Variable*> calib = camera_vars(state);
  sys.vars.insert(sys.vars.end(), calib.begin(), calib.end());
  int cols = 0;
  for (const Variable* v : sys.vars) cols += v->size;
  const int m = static_cast<int>(views.size());
  std::vector<int> depth_views;
  if (use_depth_rows())
    for (int k = 0; k < m; ++k)
      if (views[k].depth > 0.0) depth_views.push_back(k);
  const int rows = 2 * m + static_cast<int>(depth_views.size());
  sys.H_x = MatX::Zero(rows, cols);
  sys.H_f.resize(rows, 3);
  sys.r.resize(rows);
  for (int k = 0; k < m; ++k) {
    // Residual at the current estimate, Jacobians at the linearization point.
    PointProjectionJacobians J;
    const auto z = project_point(clones[k]->R_GtoI, clones[k]->p_IinG, state.R_ItoC(),
                                 state.p_IinC(), cam, *f);
    const auto z_lin = project_point(clones[k]->R_GtoI_lin, clones[k]->p_IinG_lin, state.R_ItoC(),
                                     state.p_IinC(), cam, *f_lin, &J);
    if (!z || !z_lin) {
      ++s.msckf_no_triangulation;
      return false;
    }
    sys.r.segment<2>(2 * k) = pixels[k] - *z;
    fill_rows(state, J, 2 * k, 6 * k, 6 * m, sys.H_x);
    sys.H_f.block<2, 3>(2 * k, 0) = J.d_feature;
  }
  for (size_t i = 0; i < depth_views.size(); ++i) {
    const int k = depth_views[i];
    add_depth_row(state, *clones[k], *f, *f_lin, views[k].depth * state.depth_scale(), 2 * m + static_cast<int>(i), 6 * k,
                  6 * m, sys);
  }
  return true;
}

void PointUpdater::add_depth_row(const State& state, const Clone& clone, const Vec3& p_FinG,
                                 const Vec3& p_FinG_lin, double depth, int row, int clone_col,
                                 int calib_col, System& sys) const {
  // Whitened so that every row of the system has the pixel noise σ². The image reads `depth`,
  // predicted as s z with the depth scale s (1 unless estimated): d(s z) = s dz + z ds.
  const double w = pixel_sigma() / depth_sigma(depth, tri_);
  const double scale = state.depth_scale();
  PointDepthJacobians J;
  const double z = predict_depth(clone.R_GtoI, clone.p_IinG, state.R_ItoC(), state.p_IinC(), p_FinG);
  const double z_lin =
      predict_depth(clone.R_GtoI_lin, clone.p_IinG_lin, state.R_ItoC(), state.p_IinC(), p_FinG_lin, &J);
  sys.r(row) = w * (depth - scale * z);
  const double ws = w * scale;
  sys.H_x.block<1, 6>(row, clone_col) = ws * J.d_pose;
  int c = calib_col;
  if (state.extrinsic_rot_var().active()) {
    sys.H_x.block<1, 3>(row, c) = ws * J.d_ext_rot;
    c += 3;
  }
  if (state.extrinsic_pos_var().active()) sys.H_x.block<1, 3>(row, c) = ws * J.d_ext_pos;
  if (state.depth_scale_var().active()) sys.H_x(row, depth_scale_col(state, calib_col)) = w * z_lin;
  sys.H_f.row(row) = ws * J.d_feature;
}

namespace {

/// Observations of `track` that fall on a clone of the window.
int clones_seen(const State& state, const FeatureTrack& track) {
  int n = 0;
  for (Timestamp t : track.times) n += state.clone_at(t) != nullptr;
  return n;
}

/// Clones of the window over which `track` has held its current anchor (PointObservation::anchor).
int clones_anchored(const State& state, const FeatureTrack& track) {
  const PointObservation& last = track.observations.back();
  if (!last.anchor || last.anchor_lost) return 0;
  int n = 0;
  for (size_t i = 0; i < track.size(); ++i) {
    const PointObservation& o = track.observations[i];
    n += o.anchor && !o.anchor_lost && o.anchor->epoch == last.anchor->epoch && state.clone_at(track.times[i]) != nullptr;
  }
  return n;
}

/// `o` as its SLAM point sees it: at its anchor's pixel and depth (PointObservation::anchor).
PointObservation at_anchor(const PointObservation& o) {
  PointObservation a = o;
  a.pixel = o.anchor->pixel;
  a.uv_norm = o.anchor->uv_norm;
  a.depth = o.anchor->depth;
  return a;
}

}  // namespace

const FeatureTrack& PointUpdater::slam_view(const FeatureTrack& track, FeatureTrack& scratch) {
  if (track.observations.empty() || !track.observations.back().anchor) return track;
  // The tracker holds tracks to anchors (TrackerOptions::reference_anchor; with anchor_klt_pixel
  // apart from KLT's pixel): the SLAM point is the current anchor's, seen where it was aligned.
  FeatureTrack& out = scratch;
  out = FeatureTrack{};
  out.id = track.id;
  const std::uint32_t epoch = track.observations.back().anchor->epoch;
  if (track.observations.back().anchor_lost) return out;
  for (size_t i = 0; i < track.size(); ++i) {
    const PointObservation& o = track.observations[i];
    if (!o.anchor || !o.anchor->valid || o.anchor->epoch != epoch || o.anchor_lost) continue;
    out.times.push_back(track.times[i]);
    out.observations.push_back(at_anchor(o));
  }
  return out;
}

PointUpdateStats PointUpdater::update(State& state, const FrameObservations& frame,
                                      std::optional<Timestamp> marginalizing) {
  PointUpdateStats s;
  refresh_noise();
  db_.add(frame);
  // Observations older than the window can no longer be linearized.
  if (const auto oldest = state.oldest_clone()) db_.erase_before(*oldest);
  {
    const ScopedCpuTimer timer(s.slam_ms);
    marginalize_lost_slam(state, frame, s);
  }

  std::vector<FeatureId> msckf, promote_ids;
  {
    const ScopedCpuTimer timer(s.promotion_ms);  // the promotion checks run here
    choose_tracks(state, frame, marginalizing, msckf, promote_ids, s);
  }
  // Tracks left over by the cap stay for a later frame, lost ones too: their observations on the
  // window's clones still hold information, so a frame where many tracks end at once spreads
  // them over the next frames instead of dropping the rest. A leftover track shrinks as its
  // clones leave the window and is erased once it is too short to use.
  double t0 = thread_cpu_ms();
  for (FeatureId id : msckf_update(state, msckf, s)) db_.erase(id);
  s.msckf_ms = thread_cpu_ms() - t0;
  t0 = thread_cpu_ms();
  slam_update(state, frame, s);
  s.slam_ms += thread_cpu_ms() - t0;
  t0 = thread_cpu_ms();
  promote(state, promote_ids, s);
  s.promotion_ms += thread_cpu_ms() - t0;
  return s;
}

void PointUpdater::choose_tracks(const State& state, const FrameObservations& frame,
                                 std::optional<Timestamp> marginalizing,
                                 std::vector<FeatureId>& msckf, std::vector<FeatureId>& promote_ids,
                                 PointUpdateStats& s) const {
  // MSCKF: lost tracks, and live tracks about to lose their oldest clone unless they qualify as
  // SLAM points; SLAM candidates: live tracks spanning slam_track_length clones.
  std::vector<std::pair<int, FeatureId>> promotable;
  std::set<FeatureId> unanchored;  // not promoted (marginalize_lost_slam)
  for (const PointObservation& o : frame.points)
    if (o.anchor_lost) unanchored.insert(o.id);
  for (const auto& [id, track] : db_.tracks()) {
    if (slam_.count(id)) continue;
    if (track.last_seen() < frame.t) {
      msckf.push_back(id);
      continue;
    }
    const int n = clones_seen(state, track);
    // With anchors (PointObservation::anchor): what counts is how many clones the current anchor
    // spans (the frames its alignment missed included).
    const bool separate = track.observations.back().anchor.has_value();
    const int n_slam = separate ? clones_anchored(state, track) : n;
    if (options_.use_slam && n_slam >= options_.slam_track_length && !unanchored.count(id))
      promotable.emplace_back(n_slam, id);
    else if (marginalizing && track.times.front() <= *marginalizing) msckf.push_back(id);
  }
  // Longest tracks first (id breaks ties, so the choice is deterministic).
  std::sort(promotable.begin(), promotable.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  // A candidate is promoted only if its own views pin the point down (well_constrained); the
  // others, like those beyond the cap, stay MSCKF tracks.
  const int free_slots = options_.max_slam_points - static_cast<int>(slam_.size());
  FeatureTrack view;  // slam_view's scratch, used with anchors only
  for (const auto& [n, id] : promotable) {
    const FeatureTrack& track = *db_.find(id);
    if (static_cast<int>(promote_ids.size()) < free_slots && well_constrained(state, slam_view(track, view))) {
      promote_ids.push_back(id);
    } else {
      if (static_cast<int>(promote_ids.size()) < free_slots) ++s.slam_not_constrained;
      if (marginalizing && track.times.front() <= *marginalizing) msckf.push_back(id);
    }
  }
}

void PointUpdater::marginalize_lost_slam(State& state, const FrameObservations& frame,
                                         PointUpdateStats& s) {
  // A track no longer held to its first window (PointObservation::anchor_lost) ends as a SLAM
  // point too: its pixel error adds up from frame to frame, which the SLAM update, using every
  // frame's pixel as if its error were new, would take for information. Its track starts over
  // as an MSCKF track.
  // With anchors (PointObservation::anchor), a SLAM point is its anchor's: it ends with that
  // anchor (a new one after reanchor included), and its track goes on as an MSCKF track.
  std::set<FeatureId> seen;
  for (const PointObservation& o : frame.points) {
    if (o.anchor_lost) continue;
    const auto e = slam_epoch_.find(o.id);
    if (o.anchor && e != slam_epoch_.end() && e->second != o.anchor->epoch) continue;
    seen.insert(o.id);
  }
  for (auto it = slam_.begin(); it != slam_.end();) {
    if (seen.count(*it)) {
      ++it;
      continue;
    }
    if (state.point(static_cast<long>(*it))) state.marginalize_point(static_cast<long>(*it));
    db_.erase(*it);
    slam_epoch_.erase(*it);
    slam_bias_.erase(*it);
    ++s.slam_lost;
    it = slam_.erase(it);
  }
}

std::vector<FeatureId> PointUpdater::msckf_update(State& state, const std::vector<FeatureId>& ids,
                                                  PointUpdateStats& s) {
  s.msckf_candidates = static_cast<int>(ids.size());
  // Longest tracks carry the most information: use those first when capped.
  std::vector<std::pair<size_t, FeatureId>> order;
  for (FeatureId id : ids) order.emplace_back(db_.find(id)->size(), id);
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  UpdateBatch batch;
  std::vector<FeatureId> attempted;
  for (const auto& [len, id] : order) {
    if (batch.size() >= options_.max_msckf_features) break;
    attempted.push_back(id);
    System sys;
    if (!linearize_track(state, *db_.find(id), sys, s, /*sample=*/true)) continue;
    nullspace_project(sys.H_x, sys.H_f, sys.r);  // Eq. (13) without the feature
    if (!gate(state, sys, s)) {
      ++s.msckf_rejected;
      continue;
    }
    batch.add(std::move(sys.H_x), std::move(sys.r), std::move(sys.vars));
  }
  s.msckf_used = batch.size();
  s.rows += batch.apply(state, pixel_sigma() * pixel_sigma());
  return attempted;
}

void PointUpdater::slam_update(State& state, const FrameObservations& frame, PointUpdateStats& s) {
  const Clone* clone = state.clone_at(frame.t);
  if (!clone || slam_.empty()) return;
  const std::vector<const Variable*> calib = camera_vars(state);
  UpdateBatch batch;
  // A SLAM point that the estimate (or the Jacobians' linearization point) places out of the
  // image, or nearer the camera than a triangulation may (triangulation.min_distance), is not what
  // its track sees: the track has slid onto another surface, as at the end of a near wall in front
  // of a far one, or the point is leaving the view. Near the camera plane the projection is close
  // to its singularity: its Jacobian grows as 1/z², the gate's H P Hᵀ with it, so a residual of
  // thousands of pixels passes the gate, and an update with such a Jacobian leaves the covariance
  // numerically singular (twin-rooms at 320x240, docs/robustness.md). Such a point is
  // marginalized and its track starts over. The image is widened by the gate's reach for the
  // pixel noise alone: a prediction that far beyond the border may still be a feature at the border.
  std::vector<FeatureId> out_of_view, biased;
  const double reach = -std::sqrt(chi2_threshold(2)) * pixel_sigma();
  for (const PointObservation& frame_o : frame.points) {
    if (!slam_.count(frame_o.id)) continue;
    // With anchors: the SLAM point is seen at its anchor's pixel, and not at all in a frame
    // where the alignment missed it.
    if (frame_o.anchor && !frame_o.anchor->valid) continue;
    const PointObservation o = frame_o.anchor ? at_anchor(frame_o) : frame_o;
    const SlamPoint* p = state.point(static_cast<long>(o.id));
    if (!p) continue;
    System sys;
    sys.vars = {&clone->var};
    sys.vars.insert(sys.vars.end(), calib.begin(), calib.end());
    sys.vars.push_back(&p->var);
    int cols = 0;
    for (const Variable* v : sys.vars) cols += v->size;
    PointProjectionJacobians J;
    const auto z = project_point(clone->R_GtoI, clone->p_IinG, state.R_ItoC(), state.p_IinC(),
                                 state.camera(), p->p_FinG, nullptr, tri_.min_distance);
    const auto z_lin = project_point(clone->R_GtoI_lin, clone->p_IinG_lin, state.R_ItoC(),
                                     state.p_IinC(), state.camera(), p->p_FinG_lin, &J, tri_.min_distance);
    if (!z || !z_lin || !state.camera().in_image(*z, reach) || !state.camera().in_image(*z_lin, reach)) {
      out_of_view.push_back(o.id);
      continue;
    }
    if (options_.slam_drift_px > 0.0) {
      const Vec3 p_C = state.R_ItoC() * (clone->R_GtoI * (p->p_FinG - clone->p_IinG)) + state.p_IinC();
      const double s = options_.slam_drift_px * std::max(p_C.z(), 0.0) / state.camera().fx;
      state.add_noise(p->var, s * s);
    }
    const bool depth_row = use_depth_rows() && o.has_depth();
    sys.H_x = MatX::Zero(depth_row ? 3 : 2, cols);
    fill_rows(state, J, 0, 0, 6, sys.H_x);
    sys.H_x.topRightCorner<2, 3>() = J.d_feature;
    sys.r.resize(sys.H_x.rows());
    sys.r.head<2>() = o.pixel - *z;
    if (depth_row) {
      sys.H_f.resize(3, 3);
      add_depth_row(state, *clone, p->p_FinG, p->p_FinG_lin, o.depth, 2, 0, 6, sys);
      sys.H_x.bottomRightCorner<1, 3>() = sys.H_f.row(2);
    }
    const MatX S = innovation_covariance(state, sys);  // the gate's, and the bias test's
    if (!gate(S, sys.r, s)) {
      ++s.slam_rejected;
      continue;
    }
    if (options_.slam_bias_window > 0 && bias_test(o.id, S, sys.r)) {
      biased.push_back(o.id);
      continue;
    }
    batch.add(std::move(sys.H_x), std::move(sys.r), std::move(sys.vars));
  }
  s.slam_updated = batch.size();
  s.rows += batch.apply(state, pixel_sigma() * pixel_sigma());
  // A biased point ends as one out of view does: its track starts over as an MSCKF track.
  const auto end = [&](const std::vector<FeatureId>& ids, int& count) {
    for (FeatureId id : ids) {
      state.marginalize_point(static_cast<long>(id));
      db_.erase(id);
      slam_.erase(id);
      slam_epoch_.erase(id);
      slam_bias_.erase(id);
      ++count;
    }
  };
  end(out_of_view, s.slam_out_of_view);
  end(biased, s.slam_biased);
}

bool PointUpdater::bias_test(FeatureId id, const MatX& S, const VecX& r) {
  // The pixel rows of the prior innovation covariance S = H P Hᵀ + σ²I, and w = L⁻¹ r with S = L Lᵀ.
  const Eigen::LLT<Eigen::Matrix2d> llt(Eigen::Matrix2d(S.topLeftCorner<2, 2>()));
  if (llt.info() != Eigen::Success) return false;
  const Vec2 w = llt.matrixL().solve(Vec2(r.head<2>()));
  auto it = slam_bias_.try_emplace(id, options_.slam_bias_window, options_.slam_bias_confidence).first;
  return it->second.add(w);
}

void PointUpdater::refresh_noise() {
  noise_.refresh();
  const double ps = noise_.pixel_scale(), ds = noise_.depth_scale();
  tri_ = options_.triangulation;
  tri_.pixel_sigma *= ps;
  tri_.max_reprojection *= ps;  // the bound is a multiple of the noise
  tri_.depth_sigma_base *= ds;
  tri_.depth_sigma_quadratic *= ds;
}

void PointUpdater::sample_noise(const std::vector<TriangulationView>& views,
                                const std::vector<double>& depths, const Vec3& f, double focal_px) {
  // Residuals at the nominal σ: the estimator measures the factor by which they understate them.
  const double inv_sigma = focal_px / options_.pixel_sigma;
  double chi2 = 0.0;
  int used_depths = 0;
  for (size_t k = 0; k < views.size(); ++k) {
    const TriangulationView& v = views[k];
    const Vec3 p_C = v.R_GtoC * (f - v.p_CinG);
    if (!(p_C.z() > 0.0)) return;
    chi2 += (inv_sigma * (v.uv_norm - p_C.head<2>() / p_C.z())).squaredNorm();
    if (depths[k] > 0.0) noise_.add_depth((depths[k] - p_C.z()) / depth_sigma(depths[k], options_.triangulation));
    used_depths += v.depth > 0.0;
  }
  // The point's 3 parameters absorb residual in proportion to each kind's share of the rows.
  const double px_rows = 2.0 * static_cast<double>(views.size());
  const double dof = px_rows - 3.0 * px_rows / (px_rows + used_depths);
  noise_.add_pixel(chi2, dof);
}

bool PointUpdater::well_constrained(const State& state, const FeatureTrack& track) const {
  const double bound = options_.triangulation.use_depth ? options_.slam_max_relative_sigma
                                                        : options_.mono_slam_max_relative_sigma;
  if (bound <= 0.0) return true;
  const std::vector<TriangulationView> views = track_views(state, track, nullptr, nullptr);
  if (static_cast<int>(views.size()) < options_.min_track_length) return false;
  // With depth rows, every update measures the point's depth again: its linearization stays
  // good. Without, only the parallax of its own views places it along its ray.
  if (use_depth_rows())
    for (const TriangulationView& v : views)
      if (v.depth > 0.0) return true;
  const double focal = state.camera().fx;
  const auto f = triangulate(views, focal, tri_);
  if (!f) return false;
  const auto sigma = point_sigma(views, *f, focal, tri_);
  const double range = (*f - views.back().p_CinG).norm();
  return sigma && *sigma <= bound * range;
}

void PointUpdater::promote(State& state, const std::vector<FeatureId>& ids, PointUpdateStats& s) {
  const double sigma2 = pixel_sigma() * pixel_sigma();
  FeatureTrack view;  // slam_view's scratch, used with anchors only
  for (FeatureId id : ids) {
    System sys;
    PointUpdateStats scratch;  // a failed promotion is not an MSCKF failure
    const FeatureTrack& track = slam_view(*db_.find(id), view);
    if (!linearize_track(state, track, sys, scratch)) {
      ++s.slam_add_failed;
      continue;
    }
    // State::add_point gates the m − 3 rows independent of the point against its 95% quantile;
    // the multiplier turns that into this updater's gate.
    const int dof = static_cast<int>(sys.r.size()) - 3;
    const double multiplier = dof > 0 ? chi2_threshold(dof) / State::chi2_quantile95(dof) : 1.0;
    const UpdateResult res = state.add_point(static_cast<long>(id), sys.p_FinG, sys.vars, sys.H_x,
                                             sys.H_f, sys.r, sigma2, multiplier, sys.p_FinG_lin);
    if (!res.accepted) {
      ++s.slam_add_failed;
      continue;
    }
    slam_.insert(id);
    if (const auto& a = track.observations.back().anchor) slam_epoch_[id] = a->epoch;
    ++s.slam_added;
  }
}

}  // namespace pgdvio
