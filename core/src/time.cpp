#include "dubravka/core/time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dubravka {

Duration from_seconds(double s) {
  // Saturate instead of overflowing: a nanosecond count in 64 bits spans about +-292 years.
  constexpr double kLimit = 9.2e9;
  if (!(s == s)) return Duration::zero();  // NaN
  s = std::clamp(s, -kLimit, kLimit);
  return Duration(static_cast<std::int64_t>(std::llround(s * 1e9)));
}

namespace {

bool read_digits(std::string_view& text, int count, int& value) {
  if (text.size() < static_cast<std::size_t>(count)) return false;
  value = 0;
  for (int i = 0; i < count; ++i) {
    char c = text[static_cast<std::size_t>(i)];
    if (c < '0' || c > '9') return false;
    value = value * 10 + (c - '0');
  }
  text.remove_prefix(static_cast<std::size_t>(count));
  return true;
}

bool expect(std::string_view& text, char c) {
  if (text.empty() || text.front() != c) return false;
  text.remove_prefix(1);
  return true;
}

}  // namespace

std::optional<TimePoint> parse_iso8601(std::string_view text) {
  using namespace std::chrono;
  int y, mo, d, h, mi, s;
  if (!read_digits(text, 4, y) || !expect(text, '-') || !read_digits(text, 2, mo) || !expect(text, '-') ||
      !read_digits(text, 2, d))
    return std::nullopt;
  if (text.empty() || (text.front() != 'T' && text.front() != ' ')) return std::nullopt;
  text.remove_prefix(1);
  if (!read_digits(text, 2, h) || !expect(text, ':') || !read_digits(text, 2, mi) || !expect(text, ':') ||
      !read_digits(text, 2, s))
    return std::nullopt;
  std::int64_t fraction_ns = 0;
  if (!text.empty() && text.front() == '.') {
    text.remove_prefix(1);
    int digits = 0;
    while (!text.empty() && text.front() >= '0' && text.front() <= '9') {
      if (digits < 9) fraction_ns = fraction_ns * 10 + (text.front() - '0');
      ++digits;
      text.remove_prefix(1);
    }
    if (digits == 0) return std::nullopt;
    for (int i = digits; i < 9; ++i) fraction_ns *= 10;
  }
  int offset_minutes = 0;
  if (expect(text, 'Z')) {
  } else if (!text.empty() && (text.front() == '+' || text.front() == '-')) {
    int sign = text.front() == '+' ? 1 : -1;
    text.remove_prefix(1);
    int oh, om;
    if (!read_digits(text, 2, oh) || !expect(text, ':') || !read_digits(text, 2, om)) return std::nullopt;
    offset_minutes = sign * (oh * 60 + om);
  } else {
    return std::nullopt;
  }
  if (!text.empty()) return std::nullopt;
  year_month_day ymd{year{y}, month{static_cast<unsigned>(mo)}, day{static_cast<unsigned>(d)}};
  // Nanoseconds since 1970 in 64 bits reach to 2262; a kiosk recording lies well inside.
  if (!ymd.ok() || y < 1970 || y > 2200 || h > 23 || mi > 59 || s > 60) return std::nullopt;
  auto t = sys_days(ymd) + hours(h) + minutes(mi) + seconds(s) - minutes(offset_minutes);
  return TimePoint(duration_cast<Duration>(t.time_since_epoch()) + Duration(fraction_ns));
}

std::string format_iso8601(TimePoint t) {
  using namespace std::chrono;
  auto day_start = floor<days>(t);
  year_month_day ymd{day_start};
  auto in_day = t - day_start;
  auto h = duration_cast<hours>(in_day);
  auto mi = duration_cast<minutes>(in_day - h);
  auto s = duration_cast<seconds>(in_day - h - mi);
  auto ns = (in_day - h - mi - s).count();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02d:%02d:%02d.%09lldZ", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()), static_cast<int>(h.count()),
                static_cast<int>(mi.count()), static_cast<int>(s.count()), static_cast<long long>(ns));
  return buf;
}

}  // namespace dubravka
