#include "model/palm/palm_interpolator.hpp"

#include <algorithm>
#include <stdexcept>

namespace foldhand::model::inline palm {

PalmInterpolator::PalmInterpolator(const PalmTable& table) {
  if (table.rows.size() < 2) throw std::invalid_argument("palm interpolator: table needs 2 rows");
  rows_ = static_cast<int>(table.rows.size());
  frames_ = static_cast<int>(table.rows.front().frame_angles_rad.size());
  max_angle_ = table.rows.back().servo_angle_rad;
  for (const auto& r : table.rows)
    angles_.insert(angles_.end(), r.frame_angles_rad.begin(), r.frame_angles_rad.end());
}

double PalmInterpolator::frame_angle(int frame, double a) const {
  if (max_angle_ <= 0) return angles_[static_cast<size_t>(frame)];
  const double x = std::clamp(a / max_angle_, 0.0, 1.0) * (rows_ - 1);
  const int i = std::min(static_cast<int>(x), rows_ - 2);
  const double t = x - i;
  const double a0 = angles_[static_cast<size_t>(i * frames_ + frame)];
  const double a1 = angles_[static_cast<size_t>((i + 1) * frames_ + frame)];
  return a0 + t * (a1 - a0);
}

}  // namespace foldhand::model::inline palm
