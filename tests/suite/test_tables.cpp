// The tables from hand-made results: medians, "/" for a cell that failed in every seed, partial
// cells, ties in bold as printed, the timing table; and the plot files.
#include <gtest/gtest.h>

#include <filesystem>

#include "pgdvio/suite/ate_plot.hpp"
#include "pgdvio/suite/tables.hpp"
#include "suite_test_util.hpp"

namespace pgdvio::suite {
namespace {

Cell cell(std::vector<double> ok, std::size_t runs, std::size_t failed, std::size_t missing = 0) {
  Cell c;
  c.rmse_ok = std::move(ok);
  c.runs = runs;
  c.failed = failed;
  c.missing = missing;
  for (std::size_t i = 0; i < c.rmse_ok.size() + failed; ++i) {
    c.mean_ms.push_back(5.0 + i);
    c.p99_ms.push_back(9.0 + i);
    c.rtf.push_back(3.0);
  }
  return c;
}

Results sample() {
  Results r;
  r.suite = "t";
  r.rows = {"office", "corridor"};
  r.row_length_m = {12.345, 181.4};
  r.columns = {{"points", 0, "points"}, {"planes", 0, "planes"}, {"full", 0, "full"}};
  r.cells = {{cell({0.031, 0.029, 0.050}, 3, 0), cell({0.0304, 0.0296}, 3, 1), cell({}, 3, 3)},
             {cell({0.2, 0.4}, 3, 0, 1), cell({0.15, 0.16, 0.14}, 3, 0), cell({0.158}, 3, 0, 2)}};
  return r;
}

TEST(Tables, AccuracyTableLikeThePapers) {
  EXPECT_EQ(median_of({3, 1, 2}), 2.0);
  EXPECT_EQ(median_of({4, 1, 2, 3}), 2.5);
  EXPECT_TRUE(std::isnan(median_of({})));
  // office: points 0.031 (median), planes 0.030 (median of 0.0304 and 0.0296), full failed in all.
  EXPECT_EQ(accuracy_table(sample()),
            "| Sequence | Length [m] | points | planes | full |\n"
            "|---|---:|---:|---:|---:|\n"
            "| office | 12.35 | 0.031 | **0.030** (1/3 failed) | / |\n"
            "| corridor | 181.40 | 0.300 (1 missing) | **0.150** | 0.158 (2 missing) |\n");
}

TEST(Tables, TiesAreAllBoldAndEmptyCellsAreMarked) {
  Results r = sample();
  r.cells[0][0] = cell({0.0301}, 1, 0);
  r.cells[0][1] = cell({0.0299}, 1, 0);
  r.cells[1][2] = cell({}, 3, 0, 3);
  const std::string t = accuracy_table(r);
  EXPECT_NE(t.find("| office | 12.35 | **0.030** | **0.030** | / |"), std::string::npos) << t;
  EXPECT_NE(t.find("| **0.150** | - (3 missing) |"), std::string::npos) << t;
}

TEST(Tables, TimingTableAndMarkdown) {
  const std::string t = timing_table(sample());
  EXPECT_NE(t.find("| office | 12.35 | 6.0 / 10.0 ms, 3.00x | 6.0 / 10.0 ms, 3.00x | 6.0 / 10.0 ms, 3.00x |"),
            std::string::npos)
      << t;
  const std::string md = tables_markdown(sample());
  EXPECT_EQ(md.rfind("# Bench: t\n", 0), 0u);
  EXPECT_NE(md.find(accuracy_table(sample())), std::string::npos);
  EXPECT_NE(md.find(t), std::string::npos);
}

TEST(Tables, PlotWritesPngAndSvg) {
  const test::TempDir tmp;
  plot_ate(sample(), tmp.path() / "ate.png");
  plot_ate(sample(), tmp.path() / "ate.svg");
  const std::string png = test::read_text(tmp.path() / "ate.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string svg = test::read_text(tmp.path() / "ate.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(tmp.path()), {}), 2);  // no temporary left
}

}  // namespace
}  // namespace pgdvio::suite
