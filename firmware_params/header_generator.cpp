// generate_hand_params_header: compute the header's values, then write them
// (firmware_params.hpp: compute_firmware_params, emit_hand_params_header); and the `--json`
// summary of a generated header.
#include "firmware_params/header_generator.hpp"

#include <nlohmann/json.hpp>

#include "firmware_params/c_identifier.hpp"
#include "firmware_params/firmware_params.hpp"
#include "model/io/version.hpp"

namespace foldhand::firmware {

GeneratedHeader generate_hand_params_header(const FirmwareInputs& in, const HeaderOptions& opt) {
  const FirmwareParams p = compute_firmware_params(in, opt);
  GeneratedHeader g;
  g.text = emit_hand_params_header(p);
  g.source_hash = p.provenance.source_hash;
  g.canonical_inputs = p.provenance.canonical_inputs;
  for (const SensorParams& s : p.sensors) {
    g.sensor_names.push_back(s.name);
    g.force_tables.push_back(s.table);
  }
  g.has_palm = p.palm.has_value();
  return g;
}

std::string GeneratedHeader::summary_json(const std::string& out_path) const {
  nlohmann::ordered_json j;
  j["tool_version"] = kVersion;
  j["schema_version"] = kHeaderSchemaVersion;
  j["out"] = out_path;
  j["source_hash"] = source_hash;
  j["bytes"] = text.size();
  j["palm_table"] = has_palm;
  nlohmann::ordered_json sensors = nlohmann::ordered_json::array();
  for (size_t i = 0; i < force_tables.size(); ++i) {
    const ForceTable& t = force_tables[i];
    nlohmann::ordered_json s;
    s["sensor"] = sensor_names[i];
    s["identifier"] = "HAND_SENSOR_" + c_identifier_without_kind(sensor_names[i], "SENSOR");
    s["points"] = t.points;
    s["shift"] = t.shift;
    s["adc_min"] = t.adc_min;
    s["adc_max"] = t.adc_max;
    s["adc_saturation"] = t.adc_saturation;
    s["nodes"] = t.least_squares ? "least_squares" : "sampled";
    s["max_error_n"] = t.max_error_n;
    s["max_error_percent_fs"] = t.max_error_percent_fs;
    s["worst_code"] = t.worst_code;
    sensors.push_back(s);
  }
  j["sensors"] = sensors;
  return j.dump(2) + "\n";
}

}  // namespace foldhand::firmware
