#pragma once
// Calendar dates of calibrations (YYYY-MM-DD, proleptic Gregorian, UTC): a calibration records
// the day its logs were taken, and `calibrate check` / `firmware --max-age-days` compare it with
// today. Days are counted from 1970-01-01 (Howard Hinnant's days_from_civil), so an age is a
// plain difference.
#include <optional>
#include <string>

namespace foldhand::calibrate {

// Days since 1970-01-01 of a valid date "YYYY-MM-DD" (year 1900…9999, real month length, leap
// years); nullopt for anything else.
std::optional<long> parse_date_days(const std::string& date);
inline bool valid_date(const std::string& date) {
  return parse_date_days(date).has_value();
}
// Today's date (UTC) from the system clock, as days since 1970-01-01.
long today_days_utc();

}  // namespace foldhand::calibrate
