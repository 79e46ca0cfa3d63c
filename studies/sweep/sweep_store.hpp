#pragma once
// The on-disk layout of a sweep folder, shared by the runner and the merger:
//   DIR/sweep.json        manifest: format, tool version, spec sha256, hand sha256, the canonical
//                         spec (everything merge needs to label and plot the results)
//   DIR/hand.yaml         the hand's canonical YAML (the hand sha256 is of this text)
//   DIR/points/<i>.json   one finished point: its values, status and metric values, and the
//                         hashes again, so a file copied between folders cannot be mixed in
// Every file is written atomically (model/io/atomic_file.hpp), so a killed run leaves either a
// whole point file or none: resuming never reads half a result.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/io/number_text.hpp"

namespace foldhand::studies::sweep {

using Json = nlohmann::ordered_json;

inline constexpr const char* kSweepFormat = "foldhand-sweep/1";

struct Manifest {
  std::string version;
  std::string spec_sha256;
  std::string hand_sha256;
  std::string spec_file;  // as given on the command line (provenance only; not compared)
  std::string hand_file;
  Json spec;  // spec_canonical_json
};

struct PointRecord {
  uint64_t index = 0;
  std::vector<double> values;  // parameter values, file units
  bool ok = false;
  std::string reason;                          // why it failed
  std::vector<std::optional<double>> metrics;  // per metric; empty optional: not finite / failed
  double seconds = 0;                          // wall time of the evaluation (not in the CSV)
};

std::string manifest_path(const std::string& dir);
std::string points_dir(const std::string& dir);
std::string point_path(const std::string& dir, uint64_t index);

Json manifest_to_json(const Manifest& m);
// Throws InputError naming the file when it is not a sweep manifest.
Manifest read_manifest(const std::string& dir);

// The point file's JSON carries the sweep's hashes and version beside the record.
Json point_to_json(const PointRecord& p, const Manifest& m);
// nullopt when the file is unreadable or belongs to another sweep (other hashes/version).
std::optional<PointRecord> read_point(const std::string& path, const Manifest& m);
// The indices of the point files present in DIR/points (names <i>.json; temporaries ignored).
std::vector<uint64_t> list_point_files(const std::string& dir);

// Numbers in files: io::number_text, the shortest text that reads back as the same double (the
// CSV is compared byte for byte between sharded and unsharded runs, and must not lose digits).
using io::number_text;
// RFC 4180 quoting: metric labels such as eta(1,2,3;F) and failure reasons contain commas.
std::string csv_field(const std::string& s);

}  // namespace foldhand::studies::sweep
