#include "pgdvio/io/text_table.hpp"

#include <charconv>
#include <cmath>

#include "pgdvio/core/error.hpp"

namespace pgdvio {
namespace {

bool is_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// Integer seconds and up to 9 fractional digits, exactly; more digits round to the nearest ns.
std::optional<Timestamp> parse_plain_decimal(std::string_view s) {
  const bool negative = !s.empty() && s.front() == '-';
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.remove_prefix(1);
  const std::size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  std::string_view frac = dot == std::string_view::npos ? std::string_view() : s.substr(dot + 1);
  if (whole.empty() && frac.empty()) return std::nullopt;
  if ((!whole.empty() && !is_digits(whole)) || (!frac.empty() && !is_digits(frac))) {
    return std::nullopt;
  }
  if (whole.size() > 10) return std::nullopt;  // int64 ns holds up to ~9.2e9 s
  Timestamp sec = 0;
  for (char c : whole) sec = sec * 10 + (c - '0');
  if (sec > 9'000'000'000) return std::nullopt;
  Timestamp ns = 0;
  int digits = 0;
  for (char c : frac) {
    if (digits == 9) break;
    ns = ns * 10 + (c - '0');
    ++digits;
  }
  for (; digits < 9; ++digits) ns *= 10;
  if (frac.size() > 9 && frac[9] >= '5') ++ns;
  const Timestamp t = sec * kNanosPerSecond + ns;
  return negative ? -t : t;
}

}  // namespace

std::optional<double> parse_double(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

std::optional<Timestamp> parse_seconds(std::string_view text) {
  if (auto exact = parse_plain_decimal(text)) return exact;
  const std::optional<double> v = parse_double(text);
  if (!v || std::abs(*v) > 9.2e9) return std::nullopt;
  return seconds_to_ns(*v);
}

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',' ||
                               line[i] == '\r')) {
      ++i;
    }
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',' &&
           line[j] != '\r') {
      ++j;
    }
    if (j > i) out.emplace_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

TimedTextReader::TimedTextReader(std::string path, int min_fields, int max_fields)
    : path_(std::move(path)), min_fields_(min_fields), max_fields_(max_fields), in_(path_) {
  if (!in_) throw InputError(path_, 0, "cannot open file");
}

bool TimedTextReader::read_row() {
  std::string text;
  while (std::getline(in_, text)) {
    ++line_;
    std::vector<std::string> fields = split_fields(text);
    if (fields.empty() || fields.front().front() == '#') continue;
    const int n = static_cast<int>(fields.size()) - 1;
    if (n < min_fields_ || n > max_fields_) {
      const std::string want = min_fields_ == max_fields_
                                   ? std::to_string(min_fields_ + 1)
                                   : std::to_string(min_fields_ + 1) + " to " +
                                         std::to_string(max_fields_ + 1);
      throw InputError(path_, line_, "expected " + want + " columns, found " +
                                         std::to_string(n + 1));
    }
    const std::optional<Timestamp> t = parse_seconds(fields.front());
    if (!t) throw InputError(path_, line_, "bad timestamp '" + fields.front() + "'");
    if (last_t_ && *t == *last_t_) {
      throw InputError(path_, line_, "duplicate timestamp " + fields.front() + " (also on line " +
                                         std::to_string(last_line_) + ")");
    }
    if (last_t_ && *t < *last_t_) {
      throw InputError(path_, line_, "timestamp " + fields.front() +
                                         " is earlier than the one on line " +
                                         std::to_string(last_line_));
    }
    last_t_ = t;
    last_line_ = line_;
    fields.erase(fields.begin());
    ahead_.push_back(TextRow{line_, *t, std::move(fields)});
    return true;
  }
  if (in_.bad()) throw InputError(path_, line_, "read error");
  return false;
}

const TextRow* TimedTextReader::peek(std::size_t k) {
  while (ahead_.size() <= k) {
    if (!read_row()) return nullptr;
  }
  return &ahead_[k];
}

TextRow TimedTextReader::pop() {
  TextRow row = std::move(ahead_.front());
  ahead_.pop_front();
  return row;
}

long TimedTextReader::count_rows() const {
  std::ifstream in(path_);
  long n = 0;
  std::string text;
  while (std::getline(in, text)) {
    const std::size_t i = text.find_first_not_of(" \t\r,");
    if (i != std::string::npos && text[i] != '#') ++n;
  }
  return n;
}

}  // namespace pgdvio
