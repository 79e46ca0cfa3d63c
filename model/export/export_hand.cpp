#include "model/export/export_hand.hpp"

#include <optional>
#include <stdexcept>

#include "model/export/mjcf_writer.hpp"
#include "model/export/palm_coupling.hpp"
#include "model/export/urdf_writer.hpp"
#include "model/io/version.hpp"

namespace foldhand::model::exporting {

ExportedHand export_hand(const Hand& hand, ExportFormat format, const std::string& hand_source,
                         const std::string& hand_sha256, const DescriptionOptions& options,
                         const PalmTable* table) {
  const HandDescription d = describe_hand(hand, options);
  const std::string provenance =
      std::string("foldhand ") + kVersion + ", hand " + hand_source + ", sha256 " + hand_sha256;
  ExportedHand out;
  if (format == ExportFormat::kUrdf) {
    out.text = write_urdf(d, provenance);
    return out;
  }
  std::optional<PalmCoupling> palm;
  if (!d.palm_fold_refusal.empty()) {  // a fixed palm: no fold table, no palm actuator
    out.text = write_mjcf(d, provenance, nullptr);
    return out;
  }
  try {
    palm = table ? fit_palm_coupling(hand, *table) : fit_palm_coupling(hand);
  } catch (const std::runtime_error& e) {  // palm_fold_table: no equilibrium at some row
    out.warning =
        std::string("no palm fold table (") + e.what() + "); each palm frame gets its own actuator";
  }
  out.text = write_mjcf(d, provenance, palm ? &*palm : nullptr);
  return out;
}

}  // namespace foldhand::model::exporting
