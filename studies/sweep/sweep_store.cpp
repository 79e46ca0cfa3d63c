// Sweep folder files (see sweep_store.hpp).
#include "studies/sweep/sweep_store.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::studies::sweep {

namespace fs = std::filesystem;

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string manifest_path(const std::string& dir) {
  return dir + "/sweep.json";
}
std::string points_dir(const std::string& dir) {
  return dir + "/points";
}
std::string point_path(const std::string& dir, uint64_t index) {
  return points_dir(dir) + "/" + std::to_string(index) + ".json";
}

Json manifest_to_json(const Manifest& m) {
  Json j;
  j["format"] = kSweepFormat;
  j["version"] = m.version;
  j["spec_sha256"] = m.spec_sha256;
  j["hand_sha256"] = m.hand_sha256;
  j["spec_file"] = m.spec_file;
  j["hand_file"] = m.hand_file;
  j["spec"] = m.spec;
  return j;
}

Manifest read_manifest(const std::string& dir) {
  const std::string path = manifest_path(dir);
  if (!fs::exists(path))
    throw InputError(path, 0, "", "not a sweep folder (no sweep.json; run `foldhand study sweep`)");
  Manifest m;
  try {
    const Json j = Json::parse(io::read_file(path));
    if (j.value("format", "") != kSweepFormat)
      throw InputError(path, 0, "format", std::string("expected ") + kSweepFormat);
    m.version = j.at("version").get<std::string>();
    m.spec_sha256 = j.at("spec_sha256").get<std::string>();
    m.hand_sha256 = j.at("hand_sha256").get<std::string>();
    m.spec_file = j.value("spec_file", "");
    m.hand_file = j.value("hand_file", "");
    m.spec = j.at("spec");
  } catch (const Json::exception& e) {
    throw InputError(path, 0, "", std::string("not a sweep manifest: ") + e.what());
  }
  return m;
}

Json point_to_json(const PointRecord& p, const Manifest& m) {
  Json j;
  j["index"] = p.index;
  j["version"] = m.version;
  j["spec_sha256"] = m.spec_sha256;
  j["hand_sha256"] = m.hand_sha256;
  j["values"] = p.values;
  j["status"] = p.ok ? "ok" : "failed";
  if (!p.ok) j["reason"] = p.reason;
  Json metrics = Json::array();
  for (const auto& v : p.metrics) metrics.push_back(v ? Json(*v) : Json(nullptr));
  j["metrics"] = metrics;
  j["seconds"] = p.seconds;
  return j;
}

std::optional<PointRecord> read_point(const std::string& path, const Manifest& m) {
  try {
    const Json j = Json::parse(io::read_file(path));
    if (j.at("spec_sha256") != m.spec_sha256 || j.at("hand_sha256") != m.hand_sha256 ||
        j.at("version") != m.version)
      return std::nullopt;
    // Only what point_to_json writes: a non-negative integer index (get<uint64_t> would cast
    // -1.5 with undefined behaviour) and finite numbers (1e999 reads as infinity).
    const auto finite = [](const Json& v) {
      const double d = v.get<double>();
      if (!std::isfinite(d)) throw std::invalid_argument("not a finite number");
      return d;
    };
    PointRecord p;
    if (!j.at("index").is_number_unsigned() &&
        !(j.at("index").is_number_integer() && j.at("index").get<int64_t>() >= 0))
      return std::nullopt;
    p.index = j.at("index").get<uint64_t>();
    for (const auto& v : j.at("values").get<std::vector<Json>>()) p.values.push_back(finite(v));
    p.ok = j.at("status") == "ok";
    p.reason = j.value("reason", "");
    for (const auto& v : j.at("metrics"))
      p.metrics.push_back(v.is_null() ? std::nullopt : std::optional<double>(finite(v)));
    p.seconds = finite(j.value("seconds", Json(0.0)));
    return p;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: the runner recomputes it, the merger reports it
  }
}

std::vector<uint64_t> list_point_files(const std::string& dir) {
  std::vector<uint64_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(points_dir(dir), ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() <= 5 || name.substr(name.size() - 5) != ".json") continue;
    const std::string stem = name.substr(0, name.size() - 5);
    uint64_t i = 0;
    const auto r = std::from_chars(stem.data(), stem.data() + stem.size(), i);
    // Only <digits>.json: atomic-write temporaries and stray files are not points.
    if (r.ec == std::errc() && r.ptr == stem.data() + stem.size() && std::to_string(i) == stem)
      out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace foldhand::studies::sweep
