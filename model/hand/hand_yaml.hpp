#pragma once
// The hand description file (YAML): reading, validating and canonical writing. Units live in the
// key names (`length_mm`, `joint_max_deg`, `rate_nmm_per_rad`, `pulse_min_us`); values are
// converted to the SI types of model/hand/hand.hpp once, here. The schema is documented in
// model/hand/hand-file.md.
//
// Every error is a foldhand::InputError naming the file, the YAML line and the full dotted key path
// (e.g. `fingers[1].phalanges[0].length_mm`) and saying what was expected.
#include <string>

#include "model/hand/hand.hpp"
#include "model/hand/hand_validate.hpp"

namespace foldhand::model::inline hand {

// Parses a hand description from YAML text; `source_name` is used in error messages (a path, or
// e.g. "<default>"). Runs validate_hand on the result. Throws InputError.
Hand parse_hand_yaml(const std::string& text, const std::string& source_name);

// Reads and parses a hand file; errors name `path`. Throws InputError.
Hand load_hand_file(const std::string& path);

// Canonical YAML of a hand: deterministic key order and number formatting (shortest round-trip
// representation), so parse_hand_yaml(hand_to_yaml(h)) reproduces h and
// hand_to_yaml(parse_hand_yaml(hand_to_yaml(h))) == hand_to_yaml(h) byte for byte.
std::string hand_to_yaml(const Hand& hand);

// sha256_hex(hand_to_yaml(hand)): the hand's identity recorded in every output.
std::string canonical_hand_sha256(const Hand& hand);

// The same tree as hand_to_yaml as JSON (file units, comments dropped), plus "resolved" spring
// rates and "hand_sha256". For `foldhand hand show --json`.
std::string hand_to_json(const Hand& hand);

}  // namespace foldhand::model::inline hand
