#include "calibrate/dates.hpp"

#include <chrono>

namespace foldhand::calibrate {

namespace {

// Days from 1970-01-01 to y-m-d (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms").
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

}  // namespace

std::optional<long> parse_date_days(const std::string& s) {
  if (s.size() != 10 || s[4] != '-' || s[7] != '-') return std::nullopt;
  for (size_t i : {0, 1, 2, 3, 5, 6, 8, 9})
    if (s[i] < '0' || s[i] > '9') return std::nullopt;
  const long y = std::stol(s.substr(0, 4));
  const unsigned m = static_cast<unsigned>(std::stoi(s.substr(5, 2)));
  const unsigned d = static_cast<unsigned>(std::stoi(s.substr(8, 2)));
  if (y < 1900 || m < 1 || m > 12 || d < 1) return std::nullopt;
  static const unsigned len[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (d > len[m - 1] + (m == 2 && leap ? 1u : 0u)) return std::nullopt;
  return days_from_civil(y, m, d);
}

long today_days_utc() {
  using namespace std::chrono;
  return static_cast<long>(duration_cast<hours>(system_clock::now().time_since_epoch()).count() /
                           24);
}

}  // namespace foldhand::calibrate
