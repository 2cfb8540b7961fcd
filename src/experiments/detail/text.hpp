#pragma once
// Number and duration text of the experiment reports and progress lines.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace reachcast::detail {

/// x with `decimals` decimals.
inline std::string fixed(double x, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

/// m:ss or h:mm:ss.
inline std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  }
  return buffer;
}

}  // namespace reachcast::detail
