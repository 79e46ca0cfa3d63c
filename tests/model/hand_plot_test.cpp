// The hand figure (model/plot/hand_figure.hpp, `foldhand hand plot`): the drawn geometry against
// forward kinematics and closed forms on any hand, and the PNGs the CLI and the workspace plot
// write (signature and IHDR size).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/kinematics/rotation.hpp"
#include "model/palm/palm_table.hpp"
#include "model/plot/hand_figure.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/variant_hands.hpp"

namespace {

using namespace foldhand;
using model::Hand;
namespace plot = foldhand::model::plot;
namespace fht = foldhand::testing;
namespace fs = std::filesystem;
using Eigen::Vector3d;

// ---- variants beyond tests/support/variant_hands.hpp ----

// Eight fingers: three more copies of the index, ring and little fingers beside the originals on
// their frames, each with its own servo.
Hand eight_fingers() {
  Hand h = model::default_hand();
  h.name = "variant: eight fingers";
  for (const char* src : {"index", "ring", "little"}) {
    model::Finger f = h.fingers[static_cast<size_t>(h.finger_index(src))];
    f.name = std::string(src) + "2";
    f.mount.position_m.x() += f.mount.position_m.x() > 0 ? 0.009 : -0.009;
    f.mount.position_m.y() -= 0.006;
    f.sensor.clear();
    model::Servo s = h.servos[static_cast<size_t>(h.servo_index(f.servo))];
    s.name = f.name + "_servo";
    s.channel = static_cast<int>(h.servos.size());
    f.servo = s.name;
    h.servos.push_back(s);
    h.fingers.push_back(f);
  }
  return h;
}

// Four phalanges on every finger (the distal one split in two).
Hand four_phalanges() {
  Hand h = model::default_hand();
  h.name = "variant: four phalanges";
  for (auto& f : h.fingers) {
    while (f.phalanges.size() < 4) {
      model::Phalanx a = f.phalanges.back(), b = f.phalanges.back();
      a.length_m *= 0.55;
      b.length_m *= 0.45;
      b.joint_max_rad = 80 * M_PI / 180;
      f.phalanges.back() = a;
      f.phalanges.push_back(b);
    }
  }
  return h;
}

// The thumb on the little side: mounted on the little frame, its mount mirrored in x.
Hand thumb_little_side() {
  Hand h = model::default_hand();
  h.name = "variant: thumb on the little side";
  auto& t = h.fingers[static_cast<size_t>(h.finger_index("thumb"))];
  t.frame = h.fingers[static_cast<size_t>(h.finger_index("little"))].frame;
  t.mount.position_m.x() = -t.mount.position_m.x();
  t.mount.rpy_rad.z() = -t.mount.rpy_rad.z();
  return h;
}

// One finger (the middle) on the fixed frame of a fixed palm.
Hand one_finger() {
  Hand h = fht::variant_fixed_palm();
  h = fht::keep_fingers(h, {"middle"});
  h.name = "variant: one finger, fixed palm";
  return h;
}

std::vector<std::pair<std::string, Hand>> variants() {
  return {{"default", model::default_hand()},
          {"three_fingers", fht::variant_three_fingers()},
          {"three_phalanges", fht::variant_three_phalanges()},
          {"four_phalanges", four_phalanges()},
          {"eight_fingers", eight_fingers()},
          {"fixed_palm", fht::variant_fixed_palm()},
          {"one_finger", one_finger()},
          {"thumb_little_side", thumb_little_side()}};
}

// ---- geometry ----

void expect_near(const Vector3d& a, const Vector3d& b, double tol, const std::string& what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": (" << a.transpose() << ") vs (" << b.transpose()
                                 << ")";
}

// Every drawn finger against the model: joints and tip from finger_pose, the tip from the
// fingertip-only kinematics (a second implementation), the mount by Eq. 1's closed form
// Rz(−side·φ)·m, segment lengths equal to the phalanx lengths, and the bend between consecutive
// segments equal to each joint angle (the flexion chain is planar).
void check_drawing(const Hand& h, const plot::HandPosture& q, const plot::HandDrawing& d,
                   const std::string& id) {
  ASSERT_EQ(d.fingers.size(), h.fingers.size()) << id;
  ASSERT_EQ(d.mounts.size(), h.fingers.size()) << id;
  ASSERT_EQ(d.base_axes.size(), h.fingers.size()) << id;
  ASSERT_EQ(d.frames.size(), h.palm.frames.size()) << id;
  for (size_t i = 0; i < h.fingers.size(); ++i) {
    const model::Finger& f = h.fingers[i];
    const std::string w = id + " finger " + f.name;
    const model::FingerChain c = model::make_finger_chain(h, static_cast<int>(i));
    const auto& pts = d.fingers[i].points_m;
    ASSERT_EQ(pts.size(), f.phalanges.size() + 1) << w;
    EXPECT_EQ(d.fingers[i].finger, static_cast<int>(i));
    expect_near(pts.back(), model::fingertip_position(c, q.q[i].data()), 1e-12, w + " tip");
    const int frame = h.frame_index(f.frame);
    const int side = h.palm.frames[static_cast<size_t>(frame)].side;
    const double phi = q.frame_angles_rad[static_cast<size_t>(frame)];
    EXPECT_DOUBLE_EQ(q.q[i][0], phi) << w;
    const Vector3d m =
        side == 0 ? f.mount.position_m : Vector3d(model::rot_z(-side * phi) * f.mount.position_m);
    expect_near(pts.front(), m, 1e-12, w + " mount");
    expect_near(d.mounts[i], m, 1e-12, w + " mount point");
    for (size_t k = 0; k < f.phalanges.size(); ++k)
      EXPECT_NEAR((pts[k + 1] - pts[k]).norm(), f.phalanges[k].length_m, 1e-12) << w << " " << k;
    for (size_t k = 1; k < f.phalanges.size(); ++k) {
      const Vector3d a = (pts[k] - pts[k - 1]).normalized(), b = (pts[k + 1] - pts[k]).normalized();
      EXPECT_NEAR(std::acos(std::clamp(a.dot(b), -1.0, 1.0)), std::abs(q.q[i][2 + k]), 1e-7)
          << w << " joint " << k + 1;
    }
    // The base arrow: 15 mm along Rz(−side·φ)·R_rpy·axis, from the mount.
    const Vector3d axis = (side == 0 ? Eigen::Matrix3d::Identity() : model::rot_z(-side * phi)) *
                          model::rot_rpy(f.mount.rpy_rad) * f.base.axis;
    expect_near(d.base_axes[i].origin_m, m, 1e-12, w + " base arrow origin");
    expect_near(d.base_axes[i].direction_m, 0.015 * axis.normalized(), 1e-12, w + " base arrow");
  }
  // Palm plates: closed polygons from the fan axis at the plate's height z = layer·d, turned
  // about z by −side·φ: each corner's azimuth differs from the unrotated plate's by −side·φ.
  for (size_t j = 0; j < h.palm.frames.size(); ++j) {
    const auto& fr = h.palm.frames[j];
    const auto& pts = d.frames[j].points_m;
    const double z = fr.layer * h.palm.layer_offset_d_m;
    ASSERT_GE(pts.size(), 3u) << id << " frame " << fr.name;
    expect_near(pts.front(), Vector3d(0, 0, z), 1e-15, id + " frame start on the axis");
    expect_near(pts.back(), Vector3d(0, 0, z), 1e-15, id + " frame closed");
    for (const auto& p : pts) EXPECT_NEAR(p.z(), z, 1e-15) << id << " frame " << fr.name;
    // Corners: the carried fingers' mounts ± half the proximal width, before rotation.
    std::vector<Vector3d> expect;
    for (const auto& f : h.fingers)
      if (f.frame == fr.name) {
        const double hw = 0.5 * f.phalanges[0].width_m;
        expect.push_back(Vector3d(f.mount.position_m.x() - hw, f.mount.position_m.y(), z));
        expect.push_back(Vector3d(f.mount.position_m.x() + hw, f.mount.position_m.y(), z));
      }
    if (expect.empty()) continue;
    // The outline is the convex hull of the axis point and the corners: some corners may be inside.
    ASSERT_LE(pts.size(), expect.size() + 2) << id << " frame " << fr.name;
    const double turn = fr.side == 0 ? 0.0 : -fr.side * q.frame_angles_rad[j];
    for (size_t k = 1; k + 1 < pts.size(); ++k) {
      const double az = std::atan2(pts[k].y(), pts[k].x());
      bool found = false;
      for (const auto& e : expect)
        found = found ||
                (std::abs(std::remainder(az - std::atan2(e.y(), e.x()) - turn, 2 * M_PI)) < 1e-12 &&
                 std::abs(e.head<2>().norm() - pts[k].head<2>().norm()) < 1e-12);
      EXPECT_TRUE(found) << id << " frame " << fr.name << " corner " << k;
    }
  }
}

TEST(HandFigure, DrawnGeometryMatchesKinematicsOnEveryVariant) {
  for (const auto& [id, h] : variants()) {
    SCOPED_TRACE(id);
    const plot::HandFigure f = plot::hand_figure_data(h);
    check_drawing(h, f.reference_posture, f.reference, id + " reference");
    check_drawing(h, f.posture, f.posed, id + " posed");
    // Reference: extended (θ = 0 inside every default range), bases centred, palm adducted.
    for (size_t i = 0; i < h.fingers.size(); ++i) {
      const auto& fi = h.fingers[i];
      for (size_t k = 0; k < fi.phalanges.size(); ++k) {
        EXPECT_EQ(f.reference_posture.q[i][2 + k], 0.0);
        EXPECT_DOUBLE_EQ(f.posture.q[i][2 + k],
                         0.5 * (fi.phalanges[k].joint_min_rad + fi.phalanges[k].joint_max_rad));
      }
      EXPECT_DOUBLE_EQ(f.posture.q[i][1], 0.5 * (fi.base.min_rad + fi.base.max_rad));
    }
    for (size_t j = 0; j < h.palm.frames.size(); ++j) {
      const auto& fr = h.palm.frames[j];
      EXPECT_EQ(f.reference_posture.frame_angles_rad[j], fr.side == 0 ? 0.0 : fr.abduction_min_rad);
    }
    // The fan axis passes through the origin along z and spans every plate and mount.
    ASSERT_EQ(f.fan_axis.points_m.size(), 2u);
    const Vector3d a = f.fan_axis.points_m[0], b = f.fan_axis.points_m[1];
    EXPECT_EQ(a.head<2>().norm(), 0.0);
    EXPECT_EQ(b.head<2>().norm(), 0.0);
    EXPECT_LT(a.z(), 0.0);
    EXPECT_GT(b.z(), 0.0);
    for (const auto& fi : h.fingers) {
      EXPECT_LT(a.z(), fi.mount.position_m.z());
      EXPECT_GT(b.z(), fi.mount.position_m.z());
    }
  }
}

TEST(HandFigure, PalmFractionFollowsTheFoldTable) {
  const Hand h = model::default_hand();
  ASSERT_TRUE(plot::palm_folds_for_plot(h));
  const model::PalmTable table = model::palm_fold_table(h, 65);
  const auto p0 = plot::fractional_posture(h, 0, 0, 0.5, &table);
  const auto p1 = plot::fractional_posture(h, 0, 1, 0.5, &table);
  const auto ph = plot::fractional_posture(h, 0, 0.5, 0.5, &table);
  // The middle row of a 65-row table is the half travel exactly (rows evenly spaced).
  const auto& mid = table.rows[32];
  for (size_t j = 0; j < h.palm.frames.size(); ++j) {
    EXPECT_NEAR(p0.frame_angles_rad[j], table.rows.front().frame_angles_rad[j], 1e-9);  // Ipopt
    EXPECT_NEAR(p1.frame_angles_rad[j], table.rows.back().frame_angles_rad[j], 1e-12);
    EXPECT_NEAR(ph.frame_angles_rad[j], mid.frame_angles_rad[j], 1e-12);
  }
  // Some frame moves between the adducted and the half-folded palm, and the fingers follow.
  double moved = 0;
  for (size_t j = 0; j < h.palm.frames.size(); ++j)
    moved = std::max(moved, std::abs(ph.frame_angles_rad[j] - p0.frame_angles_rad[j]));
  EXPECT_GT(moved, 5 * M_PI / 180);
  // A fixed palm stays adducted at any fraction.
  const Hand fixed = fht::variant_fixed_palm();
  EXPECT_FALSE(plot::palm_folds_for_plot(fixed));
  const auto pf = plot::fractional_posture(fixed, 0.5, 1.0, 0.5);
  for (double phi : pf.frame_angles_rad) EXPECT_EQ(phi, 0.0);
}

TEST(HandFigure, FractionsOutsideZeroOneAreRefused) {
  const Hand h = model::default_hand();
  EXPECT_THROW(plot::fractional_posture(h, 1.5, 0.5, 0.5), std::invalid_argument);
  EXPECT_THROW(plot::fractional_posture(h, 0.5, -0.1, 0.5), std::invalid_argument);
  EXPECT_THROW(plot::fractional_posture(h, 0.5, 0.5, std::nan("")), std::invalid_argument);
  plot::HandPosture wrong = plot::reference_posture(h);
  wrong.q.pop_back();
  EXPECT_THROW(plot::draw_hand(h, wrong), std::invalid_argument);
}

// ---- PNGs ----

struct PngSize {
  bool valid = false;
  uint32_t width = 0, height = 0;
};

PngSize png_size(const std::string& path) {
  const std::string s = fht::slurp(path);
  PngSize r;
  if (s.size() < 33 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || s.compare(12, 4, "IHDR") != 0)
    return r;
  auto be32 = [&](size_t o) {
    return (uint32_t(uint8_t(s[o])) << 24) | (uint32_t(uint8_t(s[o + 1])) << 16) |
           (uint32_t(uint8_t(s[o + 2])) << 8) | uint32_t(uint8_t(s[o + 3]));
  };
  r.valid = be32(8) == 13;
  r.width = be32(16);
  r.height = be32(20);
  return r;
}

// FOLDHAND_KEEP_PLOTS=1 keeps the PNGs (their folder is printed) to look at them.
bool keep_plots() {
  const char* k = std::getenv("FOLDHAND_KEEP_PLOTS");
  return k && *k && std::string(k) != "0";
}

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("foldhand_hand_plot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  if (keep_plots()) std::printf("plots in %s\n", d.string().c_str());
  return d;
}

TEST(HandPlotCli, WritesAPngForTheDefaultHandAndVariants) {
  const fs::path dir = temp_dir("cli");
  struct Case {
    std::string id, file, extra;
    uint32_t w, h;
  };
  std::vector<Case> cases = {
      {"default", "", "", 1600, 1200},
      {"three_fingers", fht::write_variant(fht::variant_three_fingers(), "plot_three"),
       "--flexion-frac 1 --palm-frac 1", 1600, 1200},
      {"three_phalanges",
       fht::write_variant(fht::variant_three_phalanges(), "plot_three_phalanges"),
       "--flexion-frac 0.2 --palm-frac 0 --base-frac 1 --width 900 --height 700", 900, 700},
      {"eight_fingers", fht::write_variant(eight_fingers(), "plot_eight"), "", 1600, 1200},
      {"four_phalanges", fht::write_variant(four_phalanges(), "plot_four_phalanges"), "", 1600,
       1200},
      {"fixed_palm", fht::write_variant(fht::variant_fixed_palm(), "plot_fixed_palm"),
       "--palm-frac 1", 1600, 1200},
      {"thumb_little_side", fht::write_variant(thumb_little_side(), "plot_thumb_little"), "", 1600,
       1200},
  };
  for (const auto& c : cases) {
    const fs::path png = dir / (c.id + ".png");
    const auto r = fht::run_cli("hand plot " + c.file + " --out '" + png.string() + "' " + c.extra);
    EXPECT_EQ(r.status, 0) << c.id << ": " << r.out;
    const PngSize s = png_size(png.string());
    EXPECT_TRUE(s.valid) << c.id;
    EXPECT_EQ(s.width, c.w) << c.id;
    EXPECT_EQ(s.height, c.h) << c.id;
  }
  for (const auto& c : cases)
    if (!c.file.empty()) fs::remove(c.file);
  if (keep_plots()) return;
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look when something failed
}

TEST(HandPlotCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = temp_dir("bad");
  const std::string png = (dir / "p.png").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--out '" + (dir / "missing" / "p.png").string() + "'", "--out"},
      {"--out '" + dir.string() + "'", "--out"},
      {"", "--out"},
      {"--out '" + png + "' --flexion-frac 1.5", "--flexion-frac"},
      {"--out '" + png + "' --palm-frac -0.1", "--palm-frac"},
      {"--out '" + png + "' --base-frac 2", "--base-frac"},
      {"'" + (dir / "nothere.yaml").string() + "' --out '" + png + "'", "nothere.yaml"},
  };
  for (const auto& [args, named] : cases) {
    const auto r = fht::run_cli("hand plot " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find("foldhand: error:"), std::string::npos) << args << ": " << r.out;
    EXPECT_NE(r.out.find(named), std::string::npos) << args << ": " << r.out;
  }
  EXPECT_FALSE(fs::exists(png));
  EXPECT_FALSE(fs::exists(dir / "missing"));
  fs::remove_all(dir);
}

TEST(HandFigure, WorkspaceAndGraspPlotsWriteFourViewPngs) {
  const fs::path dir = temp_dir("points");
  // A workspace figure through the CLI (the hand drawn in), then the grasp figure in-process on
  // a fixed-palm hand and on eight fingers with one set per finger.
  const std::string ws = (dir / "ws.png").string();
  const auto r =
      fht::run_cli("workspace --state fixed --samples 256 --replicates 2 --plot '" + ws + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  const PngSize s = png_size(ws);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.width, 1600u);
  EXPECT_EQ(s.height, 1200u);
  for (const auto& [id, h] : {std::pair{std::string("fixed"), fht::variant_fixed_palm()},
                              std::pair{std::string("eight"), eight_fingers()}}) {
    std::vector<plot::PointSet> sets;
    const plot::HandFigure f = plot::hand_figure_data(h);
    for (size_t i = 0; i < h.fingers.size(); ++i)
      sets.push_back({h.fingers[i].name, f.posed.fingers[i].points_m, static_cast<int>(i)});
    const std::string png = (dir / (id + ".png")).string();
    plot::plot_grasp_workspace(h, sets, png, "grasp test " + id);
    const PngSize g = png_size(png);
    EXPECT_TRUE(g.valid) << id;
    EXPECT_EQ(g.width, 1600u) << id;
  }
  if (!keep_plots() && !HasFailure()) fs::remove_all(dir);
}

}  // namespace
