#pragma once
// Time values used everywhere in Dubravka. A TimePoint is wall time (Unix epoch) in nanoseconds,
// so a live camera frame and a replayed one carry the same kind of stamp.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dubravka {

using Duration = std::chrono::nanoseconds;
using TimePoint = std::chrono::time_point<std::chrono::system_clock, Duration>;

inline std::int64_t to_ns(TimePoint t) { return t.time_since_epoch().count(); }
inline TimePoint from_ns(std::int64_t ns) { return TimePoint(Duration(ns)); }
inline double to_seconds(Duration d) { return std::chrono::duration<double>(d).count(); }
Duration from_seconds(double s);

// "2026-12-13T10:00:00.250Z" (UTC, optional fraction up to nanoseconds, 'Z' or +hh:mm offset).
std::optional<TimePoint> parse_iso8601(std::string_view text);
std::string format_iso8601(TimePoint t);

}  // namespace dubravka
