#pragma once
// Streaming reader for the whitespace-separated, time-stamped text files of the folder formats
// (imu.txt, associations.txt, rgb.txt, ...). It holds only the next few rows, so memory does not
// depend on the file's length, and it checks as it goes: column count, the stamp, and strictly
// increasing stamps. Every problem is an InputError naming the file and line.
#include <deque>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pgdvio/core/time.hpp"

namespace pgdvio {

/// Decimal seconds ("1305031453.359684", "-0.5", "12", "1.5e3") -> nanoseconds, exactly for plain
/// decimals (no double rounding of 10-digit epoch stamps); nullopt if not a number.
std::optional<Timestamp> parse_seconds(std::string_view text);

/// A finite floating-point number, or nullopt.
std::optional<double> parse_double(std::string_view text);

struct TextRow {
  long line = 0;                    ///< 1-based line in the file
  Timestamp t = 0;                  ///< first column, ns
  std::vector<std::string> fields;  ///< the other columns
};

class TimedTextReader {
 public:
  /// Opens `path` (InputError if it cannot be read). Rows must have between min_fields and
  /// max_fields columns after the stamp. Blank lines and lines starting with '#' are skipped.
  TimedTextReader(std::string path, int min_fields, int max_fields);

  /// The k-th row ahead (0 = next), nullptr past the end.
  const TextRow* peek(std::size_t k = 0);
  /// Removes and returns the next row; call only when peek() is not null.
  TextRow pop();
  const std::string& path() const { return path_; }
  /// Number of data rows (a separate pass over the file; does not disturb reading).
  long count_rows() const;

 private:
  bool read_row();

  std::string path_;
  int min_fields_;
  int max_fields_;
  std::ifstream in_;
  long line_ = 0;
  std::optional<Timestamp> last_t_;
  long last_line_ = 0;
  std::deque<TextRow> ahead_;
};

/// Splits on spaces, tabs and commas (EuRoC-style csv too), dropping empty pieces and a '\r'.
std::vector<std::string> split_fields(std::string_view line);

}  // namespace pgdvio
