#pragma once
// Hands the palm, firmware and export tests build from the default hand by editing the struct:
// a fixed palm (no palm servo), three fingers with only the thumb-side palm tendon, six fingers
// with a third little-side frame, and the palm servo's direction reversed.
#include <algorithm>
#include <string>
#include <vector>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand.hpp"

namespace foldhand::testing {

inline constexpr double kPi = 3.14159265358979323846;

// Keeps the fingers (and their servos and sensors) named in `keep`, in the default's order.
inline model::Hand keep_fingers(model::Hand h, const std::vector<std::string>& keep) {
  auto kept = [&](const std::string& n) {
    return std::find(keep.begin(), keep.end(), n) != keep.end();
  };
  std::vector<model::Finger> fingers;
  std::vector<std::string> servos, sensors;
  for (const auto& f : h.fingers)
    if (kept(f.name)) {
      fingers.push_back(f);
      servos.push_back(f.servo);
      sensors.push_back(f.sensor);
    }
  h.fingers = fingers;
  servos.push_back(h.palm.servo);
  std::erase_if(h.servos, [&](const model::Servo& s) {
    return std::find(servos.begin(), servos.end(), s.name) == servos.end();
  });
  std::erase_if(h.sensors, [&](const model::Sensor& s) {
    return std::find(sensors.begin(), sensors.end(), s.name) == sensors.end();
  });
  return h;
}

// The palm servo winding the other way: direction −1 (a shorter pulse winds the palm tendons).
inline model::Hand reversed_palm_servo_hand() {
  model::Hand h = model::default_hand();
  h.name = "palm servo direction -1";
  for (auto& s : h.servos)
    if (s.name == h.palm.servo) s.direction = -1;
  return h;
}

// A fixed palm: only the middle frame, every finger on it, no palm springs, tendons or servo.
inline model::Hand fixed_palm_hand() {
  model::Hand h = model::default_hand();
  h.name = "fixed palm";
  const std::string palm_servo = h.palm.servo;
  std::erase_if(h.palm.frames, [](const model::PalmFrame& f) { return f.side != 0; });
  for (auto& f : h.fingers) f.frame = h.palm.frames.front().name;
  h.palm.springs.clear();
  h.palm.tendons.clear();
  h.palm.servo.clear();
  std::erase_if(h.servos, [&](const model::Servo& s) { return s.name == palm_servo; });
  return h;
}

// Thumb, index and middle on frames thumb, index, middle; only the thumb-side palm tendon.
inline model::Hand three_finger_hand() {
  model::Hand h = keep_fingers(model::default_hand(), {"thumb", "index", "middle"});
  h.name = "three fingers";
  std::erase_if(h.palm.frames, [](const model::PalmFrame& f) { return f.side < 0; });
  std::erase_if(h.palm.springs, [&](const model::PalmSpring& s) {
    return h.frame_index(s.inner) < 0 || h.frame_index(s.outer) < 0;
  });
  std::erase_if(h.palm.tendons, [](const model::PalmTendon& t) { return t.name != "thumb_side"; });
  return h;
}

// Six fingers: a second little finger on a third little-side frame, outside the little frame,
// on its own servo and without a fingertip sensor; the little-side tendon runs on to it.
inline model::Hand six_finger_hand() {
  model::Hand h = model::default_hand();
  h.name = "six fingers";
  const double deg = kPi / 180;
  model::PalmFrame outer = h.palm.frames[static_cast<size_t>(h.frame_index("little"))];
  outer.name = "outer";
  outer.layer -= 1;
  outer.abduction_max_rad = 56 * deg;
  outer.hole_angle_rad = 25 * deg;
  h.palm.frames.push_back(outer);
  model::PalmSpring spring = h.palm.springs.back();  // ring–little
  spring.inner = "little";
  spring.outer = "outer";
  spring.spring.unloaded_angle_rad = 20 * deg;
  h.palm.springs.push_back(spring);
  for (auto& t : h.palm.tendons)
    if (t.name == "little_side") t.route.push_back("outer");
  model::Finger f = h.fingers[static_cast<size_t>(h.finger_index("little"))];
  f.name = "outer";
  f.frame = "outer";
  f.mount.position_m.x() -= 0.012;
  f.mount.position_m.y() -= 0.010;
  f.servo = "outer_servo";
  f.sensor.clear();
  h.fingers.push_back(f);
  model::Servo s = h.servos[static_cast<size_t>(h.servo_index("little_servo"))];
  s.name = "outer_servo";
  s.channel = 6;
  h.servos.push_back(s);
  return h;
}

}  // namespace foldhand::testing
