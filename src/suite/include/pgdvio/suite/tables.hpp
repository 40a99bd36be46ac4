#pragma once
// The Markdown tables of a bench, laid out like the paper's Table I: rows are sequences with
// their length, columns are modes, a cell is the median RMSE ATE over seeds in metres, "/" marks
// a failure in every seed (the paper's rule, run_verdict.hpp), the best value of a row is bold.
#include <string>

#include "pgdvio/suite/results.hpp"

namespace pgdvio::suite {

/// A cell's text without the bold: "0.031", "0.031 (1/3 failed)", "/", "error", "-" (no result).
std::string accuracy_cell_text(const Cell& cell);

/// The accuracy table (with its header line), then a note on failures and partial cells.
std::string accuracy_table(const Results& results);

/// Per cell the median over seeds of the mean and p99 time per frame and of the real-time factor
/// (summary.json of each run), "mean / p99 ms, RTF x".
std::string timing_table(const Results& results);

/// Every failed or unfinished run with its reason, one line each ("" when there is none).
std::string failure_list(const Results& results);

/// tables.md: title, the accuracy table, the timing table and the failure list.
std::string tables_markdown(const Results& results);

}  // namespace pgdvio::suite
