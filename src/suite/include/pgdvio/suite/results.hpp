#pragma once
// The per-run results of a plan gathered into the table's cells: rows are sequences, columns
// are modes (× variants of the option grid), a cell holds the runs over seeds. Read from the
// run folders only, so it is the same whichever machine made them (`bench --collect`).
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgdvio/suite/plan.hpp"

namespace pgdvio::suite {

struct Column {
  std::string mode;
  std::size_t variant = 0;
  std::string label;  ///< "planes", or "planes (sigma_floor=0.02)" in a grid
};

struct Cell {
  std::vector<double> rmse_ok;  ///< RMSE ATE of the runs that did not fail, m
  std::size_t runs = 0;         ///< runs planned (seeds)
  std::size_t failed = 0;       ///< failed by the paper's rule or crashed
  std::size_t errors = 0;       ///< the sequence could not be made
  std::size_t missing = 0;      ///< no result yet
  std::vector<double> mean_ms, p99_ms, rtf;  ///< per run that finished `pgdvio run`
  /// Median RMSE over the runs that did not fail; none when every run failed (the paper's "/").
  std::optional<double> median_rmse() const;
};

struct Results {
  std::string suite;
  std::vector<std::string> rows;
  std::vector<double> row_length_m;  ///< median over seeds of the ground truth's path length
  std::vector<Column> columns;
  std::vector<std::vector<Cell>> cells;  ///< [row][column]
  EvaluationSpec evaluation;
  nlohmann::json runs = nlohmann::json::array();  ///< every result.json, in plan order
};

/// Median (mean of the middle two for an even count); NaN when empty.
double median_of(std::vector<double> v);

/// Reads RUN/result.json of every run (a result with another fingerprint counts as missing).
Results collect_results(const Plan& plan);

/// results.json: the cells with their medians and counts, and every run's result.
nlohmann::json results_json(const Results& results);

}  // namespace pgdvio::suite
