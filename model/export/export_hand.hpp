#pragma once
// One call for a hand's URDF or MJCF text, as `foldhand hand export` and the paper study write
// them: the description, for MJCF the palm coupling (from the given fold table, or one solved
// here), and the provenance header (tool version, hand file, its canonical sha256).
#include <string>

#include "model/export/hand_description.hpp"
#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::model::exporting {

enum class ExportFormat { kUrdf, kMjcf };

struct ExportedHand {
  std::string text;
  // Set when the MJCF's palm could not be coupled to its one servo (no fold table): each frame
  // then has its own actuator, and this says why.
  std::string warning;
};

// `table`: a fold table of `hand` the caller already has (MJCF only; nullptr: solved here).
ExportedHand export_hand(const Hand& hand, ExportFormat format, const std::string& hand_source,
                         const std::string& hand_sha256, const DescriptionOptions& options = {},
                         const PalmTable* table = nullptr);

}  // namespace foldhand::model::exporting
