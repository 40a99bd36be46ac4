#include "pgdvio/eval/trajectory_plot.hpp"

#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/eval/plot_device.hpp"

namespace pgdvio {
namespace {

/// Square, padded bounds of both trajectories, so the equal-scale top view fills its box.
void square_bounds(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double& x0, double& x1, double& y0,
                   double& y1) {
  Vec3 lo = a.front(), hi = a.front();
  for (const auto* v : {&a, &b}) {
    for (const Vec3& p : *v) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double half = 0.55 * std::max({hi.x() - lo.x(), hi.y() - lo.y(), 0.02});
  const double cx = 0.5 * (lo.x() + hi.x()), cy = 0.5 * (lo.y() + hi.y());
  x0 = cx - half;
  x1 = cx + half;
  y0 = cy - half;
  y1 = cy + half;
}

/// Draws x-y of `pts`, lifting the pen where consecutive stamps are more than a second apart
/// (ground-truth gaps), so no straight line pretends to be motion.
void polyline_xy(const std::vector<Vec3>& pts, const std::vector<Timestamp>& stamps) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i <= pts.size(); ++i) {
    const bool gap = i == pts.size() || (i > 0 && stamps[i] - stamps[i - 1] > kNanosPerSecond);
    if (gap && !x.empty()) {
      plline(static_cast<PLINT>(x.size()), x.data(), y.data());
      x.clear();
      y.clear();
    }
    if (i == pts.size()) break;
    x.push_back(pts[i].x());
    y.push_back(pts[i].y());
  }
}

void top_view(const TrajectoryEvalResult& r) {
  double x0, x1, y0, y1;
  square_bounds(r.gt_positions, r.est_positions_aligned, x0, x1, y0, y1);
  plcol0(1);
  plenv(x0, x1, y0, y1, 1, 0);  // Equal axis scales: a top view must not distort shapes.
  pllab("x [m]", "y [m]", "top view (black: ground truth, red: estimate)");
  plcol0(1);
  polyline_xy(r.gt_positions, r.stamps);
  plcol0(2);
  polyline_xy(r.est_positions_aligned, r.stamps);
}

void error_over_time(const TrajectoryEvalResult& r) {
  const double t0 = ns_to_seconds(r.stamps.front());
  double tmax = 1e-3, emax = 1e-6;
  for (std::size_t i = 0; i < r.stamps.size(); ++i) {
    tmax = std::max(tmax, ns_to_seconds(r.stamps[i]) - t0);
    if (std::isfinite(r.translation_errors[i])) emax = std::max(emax, r.translation_errors[i]);
  }
  plcol0(1);
  plenv(0, tmax, 0, 1.05 * emax, 0, 0);
  pllab("time [s]", "ATE [m]", "ATE translation error");
  plcol0(2);
  // Unevaluated pairs (segments mode) break the curve instead of joining across them.
  std::vector<double> t, e;
  auto flush = [&] {
    if (t.size() > 1) plline(static_cast<PLINT>(t.size()), t.data(), e.data());
    if (t.size() == 1) plpoin(1, t.data(), e.data(), 1);
    t.clear();
    e.clear();
  };
  for (std::size_t i = 0; i < r.stamps.size(); ++i) {
    if (!std::isfinite(r.translation_errors[i])) {
      flush();
      continue;
    }
    t.push_back(ns_to_seconds(r.stamps[i]) - t0);
    e.push_back(r.translation_errors[i]);
  }
  flush();
}

}  // namespace

void plot_trajectory_eval(const TrajectoryEvalResult& r, const std::filesystem::path& file) {
  if (r.stamps.empty()) throw InputError(file.string(), 0, "nothing to plot");
  write_plot(
      file, 1400, 650,
      [] {
        plscol0(2, 220, 30, 30);
        plssub(2, 1);
      },
      [&r] {
        top_view(r);
        error_over_time(r);
      });
}

}  // namespace pgdvio
