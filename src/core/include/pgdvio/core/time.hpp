#pragma once
// Time inside pgdvio is int64 nanoseconds; seconds appear only at file boundaries.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace pgdvio {

/// A point in time or a duration, in nanoseconds.
using Timestamp = std::int64_t;

constexpr Timestamp kNanosPerSecond = 1'000'000'000;

/// Seconds (file formats) to nanoseconds, rounded to the nearest nanosecond.
inline Timestamp seconds_to_ns(double s) { return static_cast<Timestamp>(std::llround(s * 1e9)); }

/// Nanoseconds to seconds.
constexpr double ns_to_seconds(Timestamp t) { return static_cast<double>(t) * 1e-9; }

/// Seconds with 9 decimals, exact (no rounding through double): how files write stamps.
inline std::string seconds_text(Timestamp t) {
  const Timestamp a = t < 0 ? -t : t;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%lld.%09lld", t < 0 ? "-" : "", static_cast<long long>(a / kNanosPerSecond),
                static_cast<long long>(a % kNanosPerSecond));
  return buf;
}

}  // namespace pgdvio
