#pragma once
// The palm's one servo for the MJCF export: each metacarpal frame's angle as a quartic in the
// servo angle, fitted to the quasi-static fold table (model/palm/palm_table.hpp, the tendon
// geometry of Eq. 9 and the palm springs), so that MuJoCo's joint equalities can make one
// actuator fold the whole palm. MuJoCo's `polycoef` holds at most a quartic; the fit error is
// stated per frame.
#include <array>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::model::exporting {

struct FrameCoupling {
  std::string joint;             // <frame>_abduction
  std::array<double, 5> coef{};  // φ = Σ coef_k s^k, s the servo angle [rad]
  double fit_error_rad = 0;      // largest |φ_table − φ_poly| over the table's rows
};

struct PalmCoupling {
  std::string servo;                  // the palm servo's name (the hand file's)
  double servo_max_rad = 0;           // the full travel (the table's last row)
  std::vector<FrameCoupling> frames;  // every moving frame
  // The palm servo's pulses at hinge angle 0 (tendons wound, palm adducted) and at servo_max_rad
  // (model/palm/servo_map.hpp: the hinge angle is the fold table's release angle); known when
  // the palm servo is.
  bool pulses_known = false;
  double pulse_wound_us = 0, pulse_at_max_us = 0;
};

// Fits the quartics to a fold table of `hand` (at least its two end rows; the quartic passes
// through both exactly and is fitted to the rest).
PalmCoupling fit_palm_coupling(const Hand& hand, const PalmTable& table);
// Solves the fold table (`rows` servo angles) first. Throws std::runtime_error when the palm has
// no equilibrium at some row (palm_fold_table's error).
PalmCoupling fit_palm_coupling(const Hand& hand, int rows = 41);

}  // namespace foldhand::model::exporting
