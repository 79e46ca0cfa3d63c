#include "model/hand/hand.hpp"

namespace foldhand::model::inline hand {
namespace {
template <typename Vec>
int index_by_name(const Vec& v, const std::string& name) {
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

int Hand::frame_index(const std::string& n) const {
  return index_by_name(palm.frames, n);
}
int Hand::finger_index(const std::string& n) const {
  return index_by_name(fingers, n);
}
int Hand::servo_index(const std::string& n) const {
  return index_by_name(servos, n);
}
int Hand::sensor_index(const std::string& n) const {
  return index_by_name(sensors, n);
}

}  // namespace foldhand::model::inline hand
