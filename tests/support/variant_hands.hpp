#pragma once
// Hand variants the test suite builds itself, from the built-in hand, so that every command is
// tried on hands a designer actually writes ("any hand is the rule"): fewer fingers, three
// phalanges, six fingers, a fixed palm. Each builder returns a hand that validate_hand accepts;
// write_variant() puts it in a temporary YAML file for the CLI tests.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand.hpp"
#include "model/hand/hand_yaml.hpp"

namespace foldhand::testing {

// Keeps only the named fingers (in the given order) with their sensors and servos; frames that
// no finger rides on any more are removed from the palm with their springs, and tendon routes
// are cut back to the frames that remain (a route left with only the middle frame goes).
inline model::Hand keep_fingers(model::Hand h, const std::vector<std::string>& names) {
  std::vector<model::Finger> fingers;
  for (const auto& n : names)
    for (const auto& f : h.fingers)
      if (f.name == n) fingers.push_back(f);
  h.fingers = fingers;
  std::set<std::string> frames, servos, sensors;
  for (const auto& f : h.fingers) {
    frames.insert(f.frame);
    servos.insert(f.servo);
    sensors.insert(f.sensor);
  }
  auto& p = h.palm;
  for (const auto& fr : p.frames)
    if (fr.side == 0) frames.insert(fr.name);  // the fixed middle frame always stays
  // A frame stays while a kept frame lies outward of it on its side (it carries the route).
  std::set<std::string> keep = frames;
  for (const auto& t : p.tendons) {
    int last = -1;
    for (size_t k = 0; k < t.route.size(); ++k)
      if (frames.count(t.route[k])) last = static_cast<int>(k);
    for (int k = 0; k <= last; ++k) keep.insert(t.route[static_cast<size_t>(k)]);
  }
  std::erase_if(p.frames, [&](const model::PalmFrame& f) { return !keep.count(f.name); });
  std::erase_if(p.springs, [&](const model::PalmSpring& s) {
    return !keep.count(s.inner) || !keep.count(s.outer);
  });
  for (auto& t : p.tendons)
    std::erase_if(t.route, [&](const std::string& r) { return !keep.count(r); });
  std::erase_if(p.tendons, [](const model::PalmTendon& t) { return t.route.size() < 2; });
  if (!p.servo.empty()) servos.insert(p.servo);
  std::erase_if(h.servos, [&](const model::Servo& s) { return !servos.count(s.name); });
  std::erase_if(h.sensors, [&](const model::Sensor& s) { return !sensors.count(s.name); });
  for (size_t i = 0; i < h.servos.size(); ++i) h.servos[i].channel = static_cast<int>(i);
  return h;
}

// (a) No little finger, the remaining fingers 15 % longer (a larger hand of four fingers).
inline model::Hand variant_no_little_longer() {
  model::Hand h = keep_fingers(model::default_hand(), {"thumb", "index", "middle", "ring"});
  h.name = "variant: no little finger, fingers 15 % longer";
  for (auto& f : h.fingers)
    for (auto& ph : f.phalanges) ph.length_m *= 1.15;
  h.envelope.length_m *= 1.15;
  return h;
}

// (b) Three fingers: thumb, index, middle; only the thumb-side palm tendon remains.
inline model::Hand variant_three_fingers() {
  model::Hand h = keep_fingers(model::default_hand(), {"thumb", "index", "middle"});
  h.name = "variant: thumb, index, middle";
  return h;
}

// (c) Every finger with three phalanges (the proximal one split in two, same total length, the
// middle phalanx's joint limited to 90°).
inline model::Hand variant_three_phalanges() {
  model::Hand h = model::default_hand();
  h.name = "variant: three phalanges on every finger";
  for (auto& f : h.fingers) {
    if (f.phalanges.size() != 2) continue;
    model::Phalanx a = f.phalanges[0], b = f.phalanges[0];
    a.length_m *= 0.55;
    b.length_m *= 0.45;
    b.joint_max_rad = 90 * M_PI / 180;
    b.contact_at = 0.5;
    f.phalanges = {a, b, f.phalanges[1]};
  }
  return h;
}

// (d) Six fingers: a second ring-side finger ("ring2") mounted beside the ring finger on the
// ring frame, with its own servo and sensor (two fingers on one frame stress every per-frame and
// per-finger loop).
inline model::Hand variant_six_fingers() {
  model::Hand h = model::default_hand();
  h.name = "variant: six fingers";
  model::Finger f = h.fingers[static_cast<size_t>(h.finger_index("ring"))];
  f.name = "ring2";
  f.mount.position_m.x() -= 0.008;
  f.mount.position_m.y() -= 0.004;
  for (auto& ph : f.phalanges) ph.length_m *= 0.9;
  f.servo = "ring2_servo";
  f.sensor = "ring2_tip";
  h.fingers.push_back(f);
  model::Servo s = h.servos[static_cast<size_t>(h.servo_index("ring_servo"))];
  s.name = f.servo;
  s.channel = static_cast<int>(h.servos.size());
  h.servos.push_back(s);
  model::Sensor n = h.sensors[static_cast<size_t>(h.sensor_index("ring_tip"))];
  n.name = f.sensor;
  n.finger = f.name;
  h.sensors.push_back(n);
  return h;
}

// (e) A fixed palm: only the middle frame, no palm servo, springs or tendons; thumb, index and
// middle mounted on it where the default hand has them in the adducted pose.
inline model::Hand variant_fixed_palm() {
  model::Hand h = keep_fingers(model::default_hand(), {"thumb", "index", "middle"});
  h.name = "variant: fixed palm";
  std::string middle;
  for (const auto& fr : h.palm.frames)
    if (fr.side == 0) middle = fr.name;
  for (auto& f : h.fingers) f.frame = middle;
  const std::string palm_servo = h.palm.servo;
  std::erase_if(h.palm.frames, [](const model::PalmFrame& f) { return f.side != 0; });
  h.palm.springs.clear();
  h.palm.tendons.clear();
  h.palm.servo.clear();
  std::erase_if(h.servos, [&](const model::Servo& s) { return s.name == palm_servo; });
  for (size_t i = 0; i < h.servos.size(); ++i) h.servos[i].channel = static_cast<int>(i);
  return h;
}

// (f) No thumb: index, middle, ring and little on their folding palm (nothing is force-controlled,
// and the paper's rule that Ω contains the thumb has nothing to apply to).
inline model::Hand variant_no_thumb() {
  model::Hand h = keep_fingers(model::default_hand(), {"index", "middle", "ring", "little"});
  h.name = "variant: no thumb";
  return h;
}

// (g) The thumb last in the finger list and mounted on the little side (its frame, mirrored):
// nothing may take finger 1 for the thumb.
inline model::Hand variant_thumb_last_little_side() {
  model::Hand h = model::default_hand();
  h.name = "variant: thumb last, on the little side";
  model::Finger t = h.fingers.front();
  h.fingers.erase(h.fingers.begin());
  t.frame = "little";
  t.mount.position_m.x() = -t.mount.position_m.x();
  t.mount.rpy_rad.z() = -t.mount.rpy_rad.z();
  h.fingers.push_back(t);
  return h;
}

struct NamedVariant {
  std::string id;  // short, for test names and file names
  model::Hand hand;
};

// The variants every command is tried on (issue: at least four the suite builds itself).
inline std::vector<NamedVariant> folding_variants() {
  return {{"no_little_longer", variant_no_little_longer()},
          {"three_fingers", variant_three_fingers()},
          {"three_phalanges", variant_three_phalanges()},
          {"six_fingers", variant_six_fingers()}};
}

// Writes a hand as canonical YAML to a fresh temporary file and returns its path.
inline std::string write_variant(const model::Hand& h, const std::string& id) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("foldhand_variants_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / (id + ".yaml");
  std::ofstream(path) << model::hand_to_yaml(h);
  return path.string();
}

}  // namespace foldhand::testing
