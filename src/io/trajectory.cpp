#include "pgdvio/io/trajectory.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "pgdvio/core/error.hpp"

namespace pgdvio {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Comment or blank: both formats mark headers with '#'.
bool is_skippable(std::string_view line) {
  line = trim(line);
  return line.empty() || line.front() == '#';
}

std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !is_space(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::vector<std::string_view> split_commas(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == ',') {
      out.push_back(trim(s.substr(start, i - start)));
      start = i + 1;
    }
  }
  return out;
}

bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && ptr == tok.data() + tok.size() && std::isfinite(out);
}

bool parse_int64(std::string_view tok, Timestamp& out) {
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

std::ifstream open_or_throw(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot open trajectory file");
  return in;
}

/// Appends one pose after checking what every format shares: a usable quaternion, increasing time.
struct Appender {
  const std::filesystem::path& file;
  const TrajectoryReadOptions& options;
  TrajectoryReadReport* report;
  Trajectory traj;

  void add(long line_no, Timestamp t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q);
};

void Appender::add(long line_no, Timestamp t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  const double norm = q.norm();
  if (!(norm > 1e-9)) throw InputError(file.string(), line_no, "quaternion has zero norm");
  if (!traj.empty() && t == traj.stamps.back() && options.keep_first_duplicate) {
    if (report) ++report->duplicates_dropped;
    return;
  }
  if (!traj.empty() && t <= traj.stamps.back()) {
    throw InputError(file.string(), line_no,
                     t == traj.stamps.back() ? "duplicate timestamp"
                                             : "timestamp earlier than the previous line");
  }
  traj.push_back(t, p, q.normalized());
}

void throw_if_empty(const Trajectory& traj, const std::filesystem::path& file) {
  if (traj.empty()) throw InputError(file.string(), 0, "no poses in trajectory file");
}

// Columns 2..8 of a trajectory row (position and quaternion, in the file's own order).
template <class Tokens>
void parse_pose_columns(const Tokens& tok, const std::filesystem::path& file, long line_no, double (&v)[7]) {
  for (int i = 0; i < 7; ++i) {
    if (!parse_double(tok[i + 1], v[i])) {
      throw InputError(file.string(), line_no, fmt::format("bad number '{}' in column {}", tok[i + 1], i + 2));
    }
  }
}

/// Every pose line of a trajectory file (not blank, not a comment), in order, to
/// `add_line(line, line_no, out)`, which parses it and adds its pose; then the poses.
template <class AddLine>
Trajectory read_pose_lines(const std::filesystem::path& file, const TrajectoryReadOptions& options,
                           TrajectoryReadReport* report, AddLine&& add_line) {
  std::ifstream in = open_or_throw(file);
  Appender out{file, options, report, {}};
  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!is_skippable(line)) add_line(line, line_no, out);
  }
  throw_if_empty(out.traj, file);
  return std::move(out.traj);
}

}  // namespace

bool parse_seconds_ns(const char* begin, const char* end, Timestamp& out) {
  std::string_view s(begin, static_cast<std::size_t>(end - begin));
  if (s.find_first_of("eE") != std::string_view::npos) {
    double v = 0;  // Scientific notation: no exact decimal, go through double.
    if (!parse_double(s, v) || std::fabs(v) > 9e9) return false;
    out = seconds_to_ns(v);
    return true;
  }
  bool negative = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  const std::size_t dot = s.find('.');
  const std::string_view int_part = s.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? std::string_view{} : s.substr(dot + 1);
  if ((int_part.empty() && frac.empty()) || int_part.size() > 10) return false;
  Timestamp ns = 0;
  for (char c : int_part) {
    if (c < '0' || c > '9') return false;
    ns = ns * 10 + (c - '0');
  }
  Timestamp frac_ns = 0;
  for (std::size_t i = 0; i < frac.size(); ++i) {
    const char c = frac[i];
    if (c < '0' || c > '9') return false;
    if (i < 9) frac_ns = frac_ns * 10 + (c - '0');
    if (i == 9 && c >= '5') ++frac_ns;  // Round half up on the first dropped digit.
  }
  for (std::size_t i = frac.size(); i < 9; ++i) frac_ns *= 10;
  ns = ns * kNanosPerSecond + frac_ns;
  out = negative ? -ns : ns;
  return true;
}

Trajectory read_tum_trajectory(const std::filesystem::path& file, const TrajectoryReadOptions& options,
                               TrajectoryReadReport* report) {
  return read_pose_lines(file, options, report, [&](const std::string& line, long line_no, Appender& out) {
    const auto tok = split_whitespace(line);
    if (tok.size() != 8) {
      throw InputError(file.string(), line_no,
                       fmt::format("expected 8 columns 't tx ty tz qx qy qz qw', found {}", tok.size()));
    }
    Timestamp t = 0;
    if (!parse_seconds_ns(tok[0].data(), tok[0].data() + tok[0].size(), t)) {
      throw InputError(file.string(), line_no, fmt::format("bad timestamp '{}' (decimal seconds expected)", tok[0]));
    }
    double v[7];
    parse_pose_columns(tok, file, line_no, v);
    // TUM stores the quaternion x y z w; Eigen's constructor takes w first.
    out.add(line_no, t, {v[0], v[1], v[2]}, Eigen::Quaterniond(v[6], v[3], v[4], v[5]));
  });
}

Trajectory read_euroc_trajectory(const std::filesystem::path& file, const TrajectoryReadOptions& options,
                                 TrajectoryReadReport* report) {
  return read_pose_lines(file, options, report, [&](const std::string& line, long line_no, Appender& out) {
    const auto tok = split_commas(line);
    if (tok.size() < 8) {
      throw InputError(file.string(), line_no,
                       fmt::format("expected at least 8 columns 't[ns], p xyz, q wxyz', found {}", tok.size()));
    }
    Timestamp t = 0;
    if (!parse_int64(tok[0], t)) {
      throw InputError(file.string(), line_no, fmt::format("bad nanosecond timestamp '{}'", tok[0]));
    }
    double v[7];
    parse_pose_columns(tok, file, line_no, v);
    // EuRoC stores the quaternion w first.
    out.add(line_no, t, {v[0], v[1], v[2]}, Eigen::Quaterniond(v[3], v[4], v[5], v[6]));
  });
}

Trajectory read_trajectory(const std::filesystem::path& file, const TrajectoryReadOptions& options,
                           TrajectoryReadReport* report) {
  std::ifstream in = open_or_throw(file);
  std::string line;
  while (std::getline(in, line)) {
    if (is_skippable(line)) continue;
    return line.find(',') != std::string::npos ? read_euroc_trajectory(file, options, report)
                                           : read_tum_trajectory(file, options, report);
  }
  throw InputError(file.string(), 0, "no poses in trajectory file");
}

void write_tum_trajectory(const std::filesystem::path& file, const Trajectory& traj) {
  // Temporary name beside the target so the final rename stays on one file system.
  std::filesystem::path tmp = file;
  tmp += fmt::format(".tmp{}", static_cast<long>(::getpid()));
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw InputError(file.string(), 0, "cannot create trajectory file");
    bool ok = std::fputs("# t tx ty tz qx qy qz qw\n", f) >= 0;
    for (std::size_t i = 0; ok && i < traj.size(); ++i) {
      const Timestamp t = traj.stamps[i];
      const auto& p = traj.p_BinW[i];
      const auto& q = traj.q_BtoW[i];
      // fmt's "{}" prints the shortest text that reads back to the same double.
      const std::string row = fmt::format("{} {} {} {} {} {} {} {}\n", seconds_text(t), p.x(), p.y(),
                                          p.z(), q.x(), q.y(), q.z(), q.w());
      ok = std::fputs(row.c_str(), f) >= 0;
    }
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
      std::error_code rm_ec;
      std::filesystem::remove(tmp, rm_ec);
      throw InputError(file.string(), 0, "failed writing trajectory file");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::error_code rm_ec;
      std::filesystem::remove(tmp, rm_ec);
    throw InputError(file.string(), 0, "cannot write trajectory file: " + ec.message());
  }
}

}  // namespace pgdvio
