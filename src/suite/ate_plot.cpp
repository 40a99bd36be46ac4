#include "pgdvio/suite/ate_plot.hpp"

#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/eval/plot_device.hpp"

namespace pgdvio::suite {
namespace {

// Colour-blind-safe palette (Okabe-Ito), in cmap0 slots 2.. (0 background, 1 axes).
constexpr int kPalette[][3] = {{0, 114, 178}, {230, 159, 0}, {0, 158, 115}, {204, 121, 167},
                               {86, 180, 233}, {213, 94, 0}, {240, 228, 66}, {0, 0, 0}};
constexpr int kColours = sizeof kPalette / sizeof kPalette[0];

/// Log-scale bounds of the medians, padded; a plot without any value spans 1 mm .. 1 m.
void value_range(const Results& r, double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const auto& row : r.cells)
    for (const Cell& c : row)
      if (const auto m = c.median_rmse(); m && *m > 0) {
        lo = std::min(lo, *m);
        hi = std::max(hi, *m);
      }
  if (!std::isfinite(lo)) lo = 1e-3, hi = 1.0;
  lo = std::floor(std::log10(lo) - 0.05);
  hi = std::ceil(std::log10(hi) + 0.05);
}

void draw_bars(const Results& r, double lo, double hi) {
  const std::size_t nc = r.columns.size();
  const double width = 0.8 / static_cast<double>(nc);
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    for (std::size_t c = 0; c < nc; ++c) {
      const double x0 = static_cast<double>(i) - 0.4 + width * static_cast<double>(c);
      const auto m = r.cells[i][c].median_rmse();
      plcol0(2 + static_cast<int>(c % kColours));
      if (!m || *m <= 0) {
        plschr(0, 1.0);
        plptex(x0 + 0.5 * width, lo + 0.04 * (hi - lo), 1, 0, 0.5, "/");
        continue;
      }
      PLFLT x[4] = {x0, x0 + width, x0 + width, x0};
      PLFLT y[4] = {lo, lo, std::log10(*m), std::log10(*m)};
      plfill(4, x, y);
    }
}

void draw_labels_and_legend(const Results& r, double lo, double hi) {
  plcol0(1);
  plschr(0, 0.8);
  const double n = static_cast<double>(r.rows.size());
  // Every other name one line lower, so long neighbouring names do not overlap.
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    plmtex("b", i % 2 ? 2.8 : 1.5, (static_cast<double>(i) + 0.5) / n, 0.5, r.rows[i].c_str());
  // Legend: a swatch and the column's label per line, at the top left inside the frame.
  const double dy = (hi - lo) * 0.06;
  for (std::size_t c = 0; c < r.columns.size(); ++c) {
    const double y = hi - dy * (static_cast<double>(c) + 1.0);
    plcol0(2 + static_cast<int>(c % kColours));
    PLFLT x[4] = {-0.45, -0.35, -0.35, -0.45};
    PLFLT yy[4] = {y, y, y + 0.6 * dy, y + 0.6 * dy};
    plfill(4, x, yy);
    plcol0(1);
    plptex(-0.3, y + 0.3 * dy, 1, 0, 0, r.columns[c].label.c_str());
  }
}

void draw(const Results& r) {
  double lo, hi;
  value_range(r, lo, hi);
  const double n = static_cast<double>(r.rows.size());
  plcol0(1);
  plenv(-0.5, n - 0.5, lo, hi, 0, -2);
  plbox("bc", 0, 0, "bcnstlv", 0, 0);  // log y axis; no x ticks: the groups are named below
  pllab("", "RMSE ATE [m]", ("bench " + r.suite + ": median RMSE ATE over seeds (/ = failed)").c_str());
  draw_bars(r, lo, hi);
  draw_labels_and_legend(r, lo, hi);
}

}  // namespace

void plot_ate(const Results& r, const std::filesystem::path& file) {
  if (r.rows.empty() || r.columns.empty()) throw InputError(file.string(), 0, "nothing to plot");
  write_plot(
      file, 1200, 600,
      [] {
        for (int c = 0; c < kColours; ++c) plscol0(2 + c, kPalette[c][0], kPalette[c][1], kPalette[c][2]);
      },
      [&r] { draw(r); });
}

}  // namespace pgdvio::suite
