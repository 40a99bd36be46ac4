// Algorithm 1 (Sec. III-F): unary check → candidate subgraphs → graph matching → overlap check →
// binary check, then a constraint check of the survivors (not in the paper; docs/drift.md). Each
// step is a function below; detect() runs them in the paper's order and counts what each one
// turns away.
#include "pgdvio/drift/drift_detector.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/drift/affinity.hpp"
#include "pgdvio/drift/constraint_check.hpp"
#include "pgdvio/drift/curved_surface_check.hpp"
#include "pgdvio/drift/de_drift_update.hpp"  // RigidMotion
#include "pgdvio/drift/fgm_matcher.hpp"
#include "pgdvio/drift/ground_overlap.hpp"
#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/patch_graph.hpp"
#include "pgdvio/drift/patch_relations.hpp"
#include "pgdvio/drift/spectral_matcher.hpp"
#include "pgdvio/drift/unary_check.hpp"

namespace pgdvio {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::vector<int> nonempty(const BoolMatrix& Ct, bool rows) {
  std::vector<int> idx;
  const Eigen::Index n = rows ? Ct.rows() : Ct.cols();
  for (Eigen::Index k = 0; k < n; ++k)
    if (rows ? Ct.row(k).any() : Ct.col(k).any()) idx.push_back(static_cast<int>(k));
  return idx;
}

template <class M>
M select(const M& m, const std::vector<int>& rows, const std::vector<int>& cols) {
  M out(rows.size(), cols.size());
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = 0; b < cols.size(); ++b) out(a, b) = m(rows[a], cols[b]);
  return out;
}

std::vector<PlanePatch> pick(const std::vector<PlanePatch>& v, const std::vector<int>& idx) {
  std::vector<PlanePatch> out;
  for (int k : idx) out.push_back(v[k]);
  return out;
}

Matching run_matcher(const MatchProblem& p, const DriftDetectorOptions& o) {
  if (o.matcher == "spectral") return SpectralMatcher(o.spectral).match(p);
  PGDVIO_ASSERT(o.matcher == "fgm");
  return FgmMatcher(o.fgm).match(p);
}

// A matched pair (local subgraph vertex a → global subgraph vertex ja).
struct Match {
  int a = 0, ja = 0;
  int jm = -1;  ///< in the binary check's matches (ja a seen part): the map subgraph vertex
};

// o as a length, m: √o for an overlap area, o (minus the gap) otherwise; continuous and increasing.
// Δo compares these, so that δo' is one length for areas and gaps. An area's error grows with the
// patch: projecting onto plane j along a normal that is off by φ shifts patch i by d_ij·tan φ, so
// two 6 m-apart walls with 1° of noise differ by 0.4 m² of a 5.4 m² overlap (0.09 m in √o).
double overlap_length(double o) { return o >= 0.0 ? std::sqrt(o) : o; }

// The matched map planes where the current view sees them (seen_parts()). The binary check
// compares one pair of them at a time, each pair at most once, so their relations are computed
// only for the pairs it reaches and only as far as it goes: θ from the normals (a part keeps its
// plane's), then d; never the category, which it does not use. The values are those of a
// PatchGraph of the parts (the lower index first), without the graph's n(n − 1)/2 distances.
class SeenParts {
 public:
  int add(PlanePatch part) {
    parts_.push_back(std::move(part));
    return size() - 1;
  }
  void reserve(std::size_t n) { parts_.reserve(n); }
  int size() const { return static_cast<int>(parts_.size()); }
  const PlanePatch& patch(int k) const { return parts_[k]; }
  double theta(int x, int y) const { return normal_angle(parts_[std::min(x, y)].n, parts_[std::max(x, y)].n); }
  double d(int x, int y) const {
    PGDVIO_ASSERT(x != y);
    return patch_distance(parts_[std::min(x, y)], parts_[std::max(x, y)]);
  }

 private:
  std::vector<PlanePatch> parts_;
};

// Whether the edges (a→b) and (ja→jb), in both directions, have similar relations.
bool edges_agree(const PatchGraph& A, const SeenParts& S, const Match& x, const Match& y,
                 const DriftDetectorOptions& o) {
  const PatchRelation& ra = A.relation(x.a, y.a);
  const double theta_m = S.theta(x.ja, y.ja);
  if (!(std::abs(ra.theta - theta_m) < o.binary_angle_deg * kDegToRad)) return false;
  const double d_m = S.d(x.ja, y.ja);
  if (!(std::abs(ra.d - d_m) < o.binary_distance)) return false;
  const auto o_diff = [&](int a, int b, int ja, int jb) {
    const PatchRelation& r1 = A.relation(a, b);
    return std::abs(overlap_length(projected_overlap(A.patch(a), A.patch(b), r1.theta, r1.d, o.relations)) -
                    overlap_length(projected_overlap(S.patch(ja), S.patch(jb), theta_m, d_m, o.relations)));
  };
  const double parallel = o.relations.parallel_angle_deg * kDegToRad;
  if (!(ra.theta > parallel && theta_m > parallel))
    return o_diff(x.a, y.a, x.ja, y.ja) < o.binary_overlap && o_diff(y.a, x.a, y.ja, x.ja) < o.binary_overlap;
  // Between non-parallel patches o = −gap with 0 ≤ gap ≤ d (patch_relations.hpp): when both d are
  // below δo', so is Δo, and no clipping is needed. Else the cheap bounds L ≤ gap ≤ U
  // (projected_gap_bounds, U ≤ d) may settle a direction: Δo ≤ max(U_A − L_S, U_S − L_A). This
  // only skips work; the outcome is that of the exact Δo.
  if (std::max(ra.d, d_m) < o.binary_overlap) return true;
  const auto settled = [&](int a, int b, int ja, int jb) {
    // A margin far above rounding (m): the bounds and the exact gaps are computed apart.
    constexpr double kMargin = 1e-9;
    const DistanceBounds ba = projected_gap_bounds(A.patch(a), A.patch(b));
    const DistanceBounds bs = projected_gap_bounds(S.patch(ja), S.patch(jb));
    const double upper_a = std::min(ba.upper, ra.d), upper_s = std::min(bs.upper, d_m);
    return std::max(upper_a - bs.lower, upper_s - ba.lower) < o.binary_overlap - kMargin;
  };
  const auto agree = [&](int a, int b, int ja, int jb) {
    return settled(a, b, ja, jb) || o_diff(a, b, ja, jb) < o.binary_overlap;
  };
  return agree(x.a, y.a, x.ja, y.ja) && agree(y.a, x.a, y.ja, x.ja);
}

// The binary check: pairs of matches in order; a failing pair rejects both of its matches
// (X_i1j1 = X_i2j2 = 0), and a rejected match takes part in no further comparison.
std::vector<Match> binary_check(const PatchGraph& A, const SeenParts& M, const std::vector<Match>& matches,
                                const DriftDetectorOptions& o) {
  std::vector<bool> rejected(matches.size(), false);
  for (std::size_t x = 0; x < matches.size(); ++x) {
    for (std::size_t y = x + 1; y < matches.size() && !rejected[x]; ++y) {
      if (rejected[y]) continue;
      if (!edges_agree(A, M, matches[x], matches[y], o)) rejected[x] = rejected[y] = true;
    }
  }
  std::vector<Match> kept;
  for (std::size_t x = 0; x < matches.size(); ++x)
    if (!rejected[x]) kept.push_back(matches[x]);
  return kept;
}

// The yaw of a match about `a` (unit, up): the signed angle from the local plane's horizontal
// normal to its partner's, radians; NaN for planes within 30° of horizontal, whose normals say
// little about a yaw.
double match_yaw(const PlanePatch& l, const PlanePatch& g, const Vec3& a) {
  const Vec3 hi = l.n - a * a.dot(l.n);
  Vec3 hj = g.n - a * a.dot(g.n);
  if (l.n.dot(g.n) < 0.0) hj = -hj;
  constexpr double kMinHorizontal = 0.5;  // sin 30°
  if (hi.norm() < kMinHorizontal || hj.norm() < kMinHorizontal) return std::numeric_limits<double>::quiet_NaN();
  return std::atan2(a.dot(hi.cross(hj)), hi.dot(hj));
}

// The yaw about `a` (unit, up) that turns the matched local planes onto their map partners. A
// drift turns every plane of the view by one yaw, so it is the median of the matches' yaws
// (match_yaw; 0 without a steep plane), robust to a pair that is off.
double median_match_yaw(const PatchGraph& A, const PatchGraph& M, const std::vector<Match>& matches, const Vec3& a) {
  std::vector<double> finite;
  for (const Match& x : matches) {
    const double y = match_yaw(A.patch(x.a), M.patch(x.ja), a);
    if (std::isfinite(y)) finite.push_back(y);
  }
  if (finite.empty()) return 0.0;
  std::sort(finite.begin(), finite.end());
  const std::size_t h = finite.size() / 2;
  return finite.size() % 2 ? finite[h] : 0.5 * (finite[h - 1] + finite[h]);
}

// The yaw `psi` about `a` (median_match_yaw()) and the translation that move the matched local
// planes onto their map partners: t from the offsets, (R n_i)ᵀ t = d_j − d_i, in least squares;
// directions the planes do not fix (information below 0.05, as in the de-drift alignment: along
// the walls of a corridor) are left at 0. In (n, d) rather than the closest point Π = n d that
// align_planes (de_drift_update.hpp) works on, since a patch's plane may pass through the origin
// of {G}, where Π is 0 whatever the normal.
RigidMotion align_matches(const PatchGraph& A, const PatchGraph& M, const std::vector<Match>& matches, const Vec3& a,
                          double psi) {
  RigidMotion T;
  T.R = Eigen::AngleAxisd(psi, a).toRotationMatrix();
  Mat3 N = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (const Match& x : matches) {
    const PlanePatch &pi = A.patch(x.a), &pj = M.patch(x.ja);
    const Vec3 m = T.R * pi.n;
    const double dj = m.dot(pj.n) < 0.0 ? -pj.d : pj.d;
    N += m * m.transpose();
    b += m * (dj - pi.d);
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(N);
  for (int k = 0; k < 3; ++k) {
    const double l = es.eigenvalues()(k);
    if (l < 0.05) continue;
    const Vec3 v = es.eigenvectors().col(k);
    T.t += v * (v.dot(b) / l);
  }
  return T;
}

// The map planes of the matches where the current view sees them. The matched local planes are
// moved onto their partners by T (align_matches()), and each map plane is clipped to its partner's
// projection onto it (part_seen). A map plane is the outline accumulated over every frame that saw it, a local plane
// the plane as seen in its latest frame; between whole outlines the gap of a wall to a plane
// beside it, or the overlap of two facing walls, depends on how much of each has been seen, not
// on whether the two configurations are one (docs/drift.md, step 7). The relations are rigid, so
// those of the clipped parts are the local ones where the map covers the view and the planes
// agree. `kept` gets the matches, their `ja` the part in the returned set; a match whose map
// plane has nothing where its partner is seen is left out.
SeenParts seen_parts(const PatchGraph& A, const PatchGraph& M, const std::vector<Match>& matches, const RigidMotion& T,
                     std::vector<Match>& kept) {
  SeenParts parts;
  parts.reserve(matches.size());
  kept.clear();
  for (const Match& x : matches) {
    PlanePatch part = part_seen(M.patch(x.ja), moved_patch(A.patch(x.a), T.R, T.t));
    if (part.hull.size() < 3) continue;
    kept.push_back({x.a, parts.add(std::move(part)), x.ja});
  }
  return parts;
}

// The yaw agreement (not in the paper): a drift turns every plane of the view by one yaw, so a
// match whose own yaw (match_yaw) is more than δψ' (`binary_yaw_deg`) from the yaw of the
// alignment `psi` is rejected. The binary check compares angles between planes, which a single
// pair's normal a few degrees off passes; with the yaw fixed by a single wall such a pair would
// turn the whole correction (the office scene: docs/drift.md, step 7).
std::vector<Match> yaw_agreement(const PatchGraph& A, const SeenParts& S, const std::vector<Match>& matches,
                                 double psi, const Vec3& a, const DriftDetectorOptions& o) {
  std::vector<Match> kept;
  for (const Match& x : matches) {
    const double y = match_yaw(A.patch(x.a), S.patch(x.ja), a);
    // A wrapped difference; NaN (a plane within 30° of horizontal) is kept.
    if (!(std::abs(std::remainder(y - psi, 2.0 * M_PI)) > o.binary_yaw_deg * kDegToRad)) kept.push_back(x);
  }
  return kept;
}

// The largest value each check saw among the accepted matches (DriftMargins), computed exactly
// (none of the binary check's shortcuts): how far inside its thresholds a detection was.
DriftMargins margins_of(const PatchGraph& A, const CrossRelations& AM, const SeenParts& S,
                        const std::vector<Match>& kept, double psi, const Vec3& up, const DriftDetectorOptions& o) {
  constexpr double kRadToDeg = 180.0 / M_PI;
  DriftMargins g;
  for (std::size_t x = 0; x < kept.size(); ++x) {
    const Match& mx = kept[x];
    g.unary_angle_deg = std::max(g.unary_angle_deg, AM.theta(mx.a, mx.jm) * kRadToDeg);
    g.unary_distance = std::max(g.unary_distance, AM.d(mx.a, mx.jm));
    const double y = match_yaw(A.patch(mx.a), S.patch(mx.ja), up);
    if (std::isfinite(y)) g.yaw_deg = std::max(g.yaw_deg, std::abs(std::remainder(y - psi, 2.0 * M_PI)) * kRadToDeg);
    for (std::size_t z = x + 1; z < kept.size(); ++z) {
      const Match& my = kept[z];
      const PatchRelation& ra = A.relation(mx.a, my.a);
      const double theta_m = S.theta(mx.ja, my.ja), d_m = S.d(mx.ja, my.ja);
      g.edge_angle_deg = std::max(g.edge_angle_deg, std::abs(ra.theta - theta_m) * kRadToDeg);
      g.edge_distance = std::max(g.edge_distance, std::abs(ra.d - d_m));
      for (int dir = 0; dir < 2; ++dir) {
        const Match& p = dir ? my : mx;
        const Match& q = dir ? mx : my;
        const double oa = projected_overlap(A.patch(p.a), A.patch(q.a), ra.theta, ra.d, o.relations);
        const double os = projected_overlap(S.patch(p.ja), S.patch(q.ja), theta_m, d_m, o.relations);
        g.edge_overlap = std::max(g.edge_overlap, std::abs(overlap_length(oa) - overlap_length(os)));
      }
    }
  }
  return g;
}

// The patches with an area (degenerate ones counted), less the fits to a curved surface
// (curved_surface_check.hpp, counted).
std::vector<PlanePatch> usable(const std::vector<PlanePatch>& v, const DriftDetectorOptions& o, long& degenerate,
                               long& curved) {
  std::vector<PlanePatch> flat;
  for (const PlanePatch& p : v) {
    if (p.hull.size() >= 3) flat.push_back(p);
    else ++degenerate;
  }
  const std::vector<bool> facet = curved_facets(flat, o);
  std::vector<PlanePatch> out;
  for (std::size_t k = 0; k < flat.size(); ++k) {
    if (facet[k]) ++curved;
    else out.push_back(std::move(flat[k]));
  }
  return out;
}

}  // namespace

DriftDetector::DriftDetector(const DriftDetectorOptions& options) : options_(options) {
  PGDVIO_ASSERT(options_.min_matches >= 1 && options_.min_local_planes >= 1);
  PGDVIO_ASSERT(options_.matcher == "fgm" || options_.matcher == "spectral");
}

DriftDetector::~DriftDetector() = default;

std::optional<DriftDetection> DriftDetector::detect(const std::vector<PlanePatch>& local_in,
                                                    const std::vector<PlanePatch>& global_in, const Vec3& up_G,
                                                    DriftCheckCounts* counts) const {
  DriftCheckCounts unused;
  DriftCheckCounts& n = counts ? *counts : unused;
  const DriftDetectorOptions& o = options_;
  ++n.attempts;
  const std::vector<PlanePatch> local = usable(local_in, o, n.degenerate_patches, n.curved_facets);
  const std::vector<PlanePatch> global = usable(global_in, o, n.degenerate_patches, n.curved_facets);
  if (static_cast<int>(local.size()) < o.min_local_planes) return ++n.too_few_local, std::nullopt;

  // Unary check, and the subgraphs of the rows and columns that kept a candidate.
  const Candidates c = unary_check(local, global, o);
  const std::vector<int> rows = nonempty(c.Ct, true), cols = nonempty(c.Ct, false);
  if (static_cast<int>(rows.size()) < o.min_matches) return ++n.no_candidates, std::nullopt;
  const PatchGraph A(pick(local, rows), o.relations, /*with_overlap=*/false);
  const PatchGraph M(pick(global, cols), o.relations, /*with_overlap=*/false);
  const CrossRelations AM{select(c.AM.theta, rows, cols), select(c.AM.d, rows, cols)};

  // Graph matching on the subgraphs, back to the original indices below.
  const MatchProblem problem = build_match_problem(A, M, AM, select(c.Ct, rows, cols), o.affinity);
  const Matching m = run_matcher(problem, o);
  std::vector<Match> matches;
  for (int a = 0; a < A.size(); ++a)
    if (m.row_to_col[a] >= 0) matches.push_back({a, m.row_to_col[a]});
  if (static_cast<int>(matches.size()) < o.min_matches) return ++n.matcher_empty, std::nullopt;

  // Overlap check on the ground, the map's footprint inside the view's (ground_overlap.hpp).
  std::vector<const PlanePatch*> set_A, set_M, view;
  for (const Match& x : matches) set_A.push_back(&A.patch(x.a)), set_M.push_back(&M.patch(x.ja));
  for (const PlanePatch& p : local) view.push_back(&p);
  const double ratio = ground_overlap(set_A, set_M, view, up_G).ratio();
  if (ratio < o.min_overlap_ratio) return ++n.overlap, std::nullopt;

  // The binary check: the local relations must be those of the map planes where the current view
  // sees them (seen_parts()), and the survivors must agree on one yaw.
  const double psi = median_match_yaw(A, M, matches, up_G);
  const RigidMotion T = align_matches(A, M, matches, up_G, psi);
  std::vector<Match> seen_matches;
  const SeenParts S = seen_parts(A, M, matches, T, seen_matches);
  const std::vector<Match> kept = yaw_agreement(A, S, binary_check(A, S, seen_matches, o), psi, up_G, o);
  if (static_cast<int>(kept.size()) < o.min_matches) return ++n.binary, std::nullopt;

  // Constraint check: the survivors must fix two of the yaw and the two translations across gravity
  // (constraint_check.hpp).
  std::vector<const PlanePatch*> kept_A;
  for (const Match& x : kept) kept_A.push_back(&A.patch(x.a));
  const Vec3 eig = correction_information(kept_A, up_G);
  const double information = eig(1);
  if (information < o.min_correction_information) return ++n.unconstrained, std::nullopt;

  DriftDetection det;
  for (const Match& x : kept) det.pairs.emplace_back(A.patch(x.a).id, S.patch(x.ja).id);
  det.overlap_ratio = ratio;
  det.score = m.objective;
  det.information = information;
  det.weakest_information = eig(0);
  det.margins = margins_of(A, AM, S, kept, psi, up_G, o);
  ++n.accepted;
  return det;
}

}  // namespace pgdvio
