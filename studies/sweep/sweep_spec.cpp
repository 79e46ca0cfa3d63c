// The sweep spec reader and the design (see sweep_spec.hpp).
#include "studies/sweep/sweep_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "model/hand/hand_parameter.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"
#include "model/io/utf8.hpp"
#include "model/io/yaml_map.hpp"
#include "model/sampling/unit_cube_sampler.hpp"

namespace foldhand::studies::sweep {
namespace {

namespace fs = std::filesystem;

// The design's own Sobol' stream, distinct from the grasp sampler's streams
// (0x67xx), so a design seed equal to the grasp seed does not correlate
// parameter values with postures.
constexpr uint64_t kDesignStream = 0x5357u;

int line_of(const YAML::Node& n) {
  return n.Mark().line + 1;
}

// A hand path written in a spec is relative to the spec's folder, so a spec and
// its hand move together.
std::string relative_to_spec(const std::string& written, const std::string& spec_path) {
  const fs::path p(written);
  return p.is_absolute() ? p.string()
                         : (fs::path(spec_path).parent_path() / p).lexically_normal().string();
}

YAML::Node load_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    // The likely cause in a sweep spec: `[` `]` of a key path are flow-sequence
    // brackets inside a `{ … }` mapping unless the path is quoted.
    std::string line;
    size_t at = 0;
    for (int l = 0; l < e.mark.line && at != std::string::npos; ++l) {
      at = text.find('\n', at);
      if (at != std::string::npos) ++at;
    }
    if (at != std::string::npos) line = text.substr(at, text.find('\n', at) - at);
    const bool hint =
        line.find('{') != std::string::npos && line.find("path: \"") == std::string::npos &&
        line.find("path: '") == std::string::npos && line.find('[') != std::string::npos;
    throw InputError(file, e.mark.line + 1, "",
                     "not valid YAML: " + e.msg +
                         (hint ? std::string("; inside { } quote a path with [ ]: "
                                             "{path: \"fingers[index].phalanges[0].length_mm\", …}")
                               : std::string()));
  }
}

// Rejects keys outside `allowed` and keys written twice: the one strict reader
// (io::YamlMap).
void check_keys(const YAML::Node& map, const std::string& file, const std::string& prefix,
                const std::vector<std::string>& allowed) {
  const io::YamlMap checked(map, file, prefix, allowed);
}

double number(const YAML::Node& n, const std::string& file, const std::string& key) {
  return io::yaml_number(n, file, line_of(n), key);
}

uint64_t count(const YAML::Node& n, const std::string& file, const std::string& key,
               uint64_t min_value) {
  return io::yaml_count(n, file, line_of(n), key, min_value);
}

// The unit a key path's number is written in, from its last key: "mm" for
// `fingers[thumb].mount.position_mm[1]`, "nmm_per_rad" for
// `….spring.rate_nmm_per_rad`, "deg" for `palm.frames[thumb].abduction_max_deg`
// (the file's convention: the unit ends the key).
std::string key_unit(const std::string& path) {
  std::string last = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
  last = last.substr(0, last.find('['));
  const size_t per = last.find("_per_");
  const size_t cut = last.rfind('_', per == std::string::npos ? std::string::npos : per - 1);
  return cut == std::string::npos ? last : last.substr(cut + 1);
}

// One entry of `parameters`: a path (or a shift of several paths of one unit,
// named by its column), its range and, for a grid, its levels. Every path and
// column is claimed once in `paths`; `grid_points` accumulates the grid's size.
SweepParameter read_parameter(const YAML::Node& p, const std::string& key, bool sobol,
                              const std::string& file, const model::Hand& hand,
                              std::set<std::string>& paths, uint64_t& grid_points) {
  if (!p.IsMap())
    throw InputError(file, line_of(p), key, "expected a mapping {path, min, max, steps}");
  const bool is_shift = static_cast<bool>(p["shift"]);
  std::vector<std::string> allowed =
      is_shift ? std::vector<std::string>{"name", "shift"} : std::vector<std::string>{"path"};
  for (const char* k : {"min", "max"}) allowed.push_back(k);
  if (!sobol) allowed.push_back("steps");
  check_keys(p, file, key, allowed);
  SweepParameter sp;
  sp.line = line_of(p);
  for (const char* k : {is_shift ? "name" : "path", "min", "max"})
    if (!p[k])
      throw InputError(file, sp.line, key + "." + k,
                       is_shift && std::string(k) == "name"
                           ? "missing: a shift needs a name for its column, "
                             "ending in its unit"
                           : "missing");
  auto claim = [&](const std::string& path, const YAML::Node& at, const std::string& k) {
    if (!paths.insert(path).second)
      throw InputError(file, line_of(at), k, "'" + path + "' is swept twice");
  };
  if (is_shift) {
    const YAML::Node list = p["shift"];
    if (!list.IsSequence() || list.size() == 0)
      throw InputError(file, line_of(list), key + ".shift",
                       "expected a non-empty list of hand-file key paths");
    if (!p["name"].IsScalar() || p["name"].Scalar().empty())
      throw InputError(file, line_of(p["name"]), key + ".name", "expected a column name");
    sp.path = p["name"].Scalar();
    // Paths and column names reach the CSV header and the JSON manifest: well-formed UTF-8.
    io::require_utf8_text(sp.path, file, line_of(p["name"]), key + ".name");
    std::string unit;
    for (size_t j = 0; j < list.size(); ++j) {
      const std::string k = key + ".shift[" + std::to_string(j) + "]";
      if (!list[j].IsScalar()) throw InputError(file, line_of(list[j]), k, "expected a key path");
      const std::string path = list[j].Scalar();
      io::require_utf8_text(path, file, line_of(list[j]), k);
      model::get_hand_parameter(hand, path, file, line_of(list[j]));
      // One offset in one unit: a millimetre and a degree cannot be shifted by
      // the same value.
      const std::string u = key_unit(path);
      if (j == 0) unit = u;
      if (u != unit)
        throw InputError(file, line_of(list[j]), k,
                         "'" + path + "' is in " + u + ", the shift's first path in " + unit +
                             "; a shift moves numbers of one unit");
      claim(path, list[j], k);
      sp.shift.push_back(path);
    }
    const std::string tail = "_" + unit;
    if (sp.path.size() <= tail.size() ||
        sp.path.compare(sp.path.size() - tail.size(), tail.size(), tail) != 0)
      throw InputError(file, line_of(p["name"]), key + ".name",
                       "'" + sp.path + "' must end in " + tail +
                           ", the unit of its paths (the column carries the unit)");
    claim(sp.path, p["name"], key + ".name");
  } else {
    if (!p["path"].IsScalar())
      throw InputError(file, line_of(p["path"]), key + ".path", "expected a hand-file key path");
    sp.path = p["path"].Scalar();
    io::require_utf8_text(sp.path, file, line_of(p["path"]), key + ".path");
    // Checked against the hand now, not at the first point: a typo must not
    // cost a shard's run.
    model::get_hand_parameter(hand, sp.path, file, line_of(p["path"]));
    claim(sp.path, p["path"], key + ".path");
  }
  sp.min = number(p["min"], file, key + ".min");
  sp.max = number(p["max"], file, key + ".max");
  if (!(sp.min < sp.max))
    throw InputError(file, line_of(p["max"]), key + ".max",
                     "must be greater than min (fix a parameter in the hand file instead)");
  // The design points are min + (max − min)·u: a range wider than the largest double (found by
  // fuzzing: min −1e308, max 1e308) would make every point NaN.
  if (!std::isfinite(sp.max - sp.min))
    throw InputError(file, line_of(p["max"]), key + ".max",
                     "max − min must be a finite number (the range overflows a double)");
  if (!sobol) {
    if (!p["steps"]) throw InputError(file, sp.line, key + ".steps", "missing (grid levels, ≥ 1)");
    const uint64_t steps = count(p["steps"], file, key + ".steps", 1);
    if (steps > 1000000)
      throw InputError(file, line_of(p["steps"]), key + ".steps", "more than 10^6 levels");
    sp.steps = static_cast<int>(steps);
    if (grid_points > std::numeric_limits<uint32_t>::max() / steps)
      throw InputError(file, line_of(p["steps"]), key + ".steps",
                       "the grid would have more than 2^32 points");
    grid_points *= steps;
  }
  return sp;
}

}  // namespace

const char* design_name(Design d) {
  return d == Design::kGrid ? "grid" : "sobol";
}

std::string read_spec_hand_path(const std::string& spec_path) {
  const YAML::Node root = load_yaml(io::read_file(spec_path), spec_path);
  if (!root.IsMap() || !root["hand"]) return "";
  const YAML::Node h = root["hand"];
  if (!h.IsScalar() || h.Scalar().empty())
    throw InputError(spec_path, line_of(h), "hand", "expected the path of a hand file");
  return relative_to_spec(h.Scalar(), spec_path);
}

SweepSpec parse_sweep_spec(const std::string& text, const std::string& file,
                           const model::Hand& hand) {
  const YAML::Node root = load_yaml(text, file);
  if (!root.IsMap())
    throw InputError(file, root ? line_of(root) : 0, "",
                     "expected a mapping with design, parameters and metrics");
  check_keys(root, file, "",
             {"hand", "design", "points", "design_seed", "parameters", "metrics", "samples", "seed",
              "replicates"});
  SweepSpec s;
  s.file = file;
  if (root["hand"]) {
    if (!root["hand"].IsScalar() || root["hand"].Scalar().empty())
      throw InputError(file, line_of(root["hand"]), "hand", "expected the path of a hand file");
    s.hand_file = relative_to_spec(root["hand"].Scalar(), file);
  }

  if (!root["design"]) throw InputError(file, line_of(root), "design", "missing; grid or sobol");
  const std::string design = root["design"].IsScalar() ? root["design"].Scalar() : "";
  if (design == "grid") {
    s.design = Design::kGrid;
  } else if (design == "sobol") {
    s.design = Design::kSobol;
  } else {
    throw InputError(file, line_of(root["design"]), "design",
                     "'" + design + "' is not a design; expected grid or sobol");
  }
  const bool sobol = s.design == Design::kSobol;
  if (sobol) {
    if (!root["points"])
      throw InputError(file, line_of(root), "points", "missing; a sobol design needs a count");
    s.points = count(root["points"], file, "points", 1);
    if (root["design_seed"]) s.design_seed = count(root["design_seed"], file, "design_seed", 0);
  } else {
    // A grid's size is the product of its steps; a second source of truth would
    // only disagree.
    for (const char* k : {"points", "design_seed"})
      if (root[k])
        throw InputError(file, line_of(root[k]), k,
                         "only for design: sobol (a grid has steps per parameter)");
  }

  const YAML::Node params = root["parameters"];
  if (!params || !params.IsSequence() || params.size() == 0)
    throw InputError(
        file, params ? line_of(params) : line_of(root), "parameters",
        "expected a non-empty list of {path, min, max" + std::string(sobol ? "}" : ", steps}"));
  std::set<std::string> paths;  // every path set and every column name, once
  uint64_t grid_points = 1;
  for (size_t i = 0; i < params.size(); ++i)
    s.parameters.push_back(read_parameter(params[i], "parameters[" + std::to_string(i) + "]", sobol,
                                          file, hand, paths, grid_points));
  if (!sobol) s.points = grid_points;

  const YAML::Node metrics = root["metrics"];
  if (!metrics || !metrics.IsSequence() || metrics.size() == 0)
    throw InputError(file, metrics ? line_of(metrics) : line_of(root), "metrics",
                     "expected a non-empty list of {metric, config, palm}");
  std::set<std::string> labels;
  for (size_t i = 0; i < metrics.size(); ++i) {
    const std::string key = "metrics[" + std::to_string(i) + "]";
    s.metrics.push_back(optimize::parse_metric(metrics[i], hand, file, key));
    if (!labels.insert(optimize::metric_label(s.metrics.back())).second)
      throw InputError(file, line_of(metrics[i]), key,
                       optimize::metric_label(s.metrics.back()) + " is listed twice");
  }

  if (root["samples"]) s.samples = count(root["samples"], file, "samples", 1);
  if (root["seed"]) s.seed = count(root["seed"], file, "seed", 0);
  if (root["replicates"])
    s.replicates = static_cast<int>(count(root["replicates"], file, "replicates", 1));
  if (s.replicates > 1024)
    throw InputError(file, line_of(root["replicates"]), "replicates", "at most 1024");
  if (s.samples < static_cast<uint64_t>(s.replicates))
    throw InputError(file, root["samples"] ? line_of(root["samples"]) : line_of(root), "samples",
                     "fewer postures than replicates (" + std::to_string(s.replicates) + ")");
  return s;
}

SweepSpec load_sweep_spec(const std::string& path, const model::Hand& hand) {
  return parse_sweep_spec(io::read_file(path), path, hand);
}

nlohmann::ordered_json spec_canonical_json(const SweepSpec& s) {
  nlohmann::ordered_json j;
  j["design"] = design_name(s.design);
  j["points"] = s.points;
  if (s.design == Design::kSobol) j["design_seed"] = s.design_seed;
  j["parameters"] = nlohmann::ordered_json::array();
  for (const auto& p : s.parameters) {
    nlohmann::ordered_json e;
    e["path"] = p.path;
    if (!p.shift.empty()) e["shift"] = p.shift;  // absent for plain paths: their hashes stand
    e["min"] = p.min;
    e["max"] = p.max;
    if (s.design == Design::kGrid) e["steps"] = p.steps;
    j["parameters"].push_back(e);
  }
  j["metrics"] = nlohmann::ordered_json::array();
  for (const auto& m : s.metrics) {
    std::vector<int> config;
    for (int f : m.config.fingers) config.push_back(f + 1);
    nlohmann::ordered_json e = {{"label", optimize::metric_label(m)},
                                {"metric", optimize::metric_name(m.metric)},
                                {"config", config},
                                {"palm", model::grasp::palm_mode_name(m.config.palm)}};
    if (optimize::is_inhand_metric(m.metric)) {
      e["diameter_m"] = m.object.diameter_m;
      e["mass_kg"] = m.object.mass_kg;
    }
    j["metrics"].push_back(e);
  }
  j["samples"] = s.samples;
  j["seed"] = s.seed;
  j["replicates"] = s.replicates;
  return j;
}

std::string spec_sha256(const SweepSpec& spec) {
  return io::sha256_hex(spec_canonical_json(spec).dump());
}

uint64_t design_size(const SweepSpec& spec) {
  return spec.points;
}

std::vector<double> design_point(const SweepSpec& spec, uint64_t index) {
  if (index >= spec.points) throw std::out_of_range("sweep: point index beyond the design");
  const size_t d = spec.parameters.size();
  std::vector<double> v(d);
  if (spec.design == Design::kGrid) {
    uint64_t rest = index;
    for (size_t k = d; k-- > 0;) {  // last parameter fastest
      const auto& p = spec.parameters[k];
      const uint64_t n = static_cast<uint64_t>(p.steps);
      const uint64_t level = rest % n;
      rest /= n;
      v[k] = n == 1 ? p.min
                    : p.min +
                          (p.max - p.min) * static_cast<double>(level) / static_cast<double>(n - 1);
      if (level + 1 == n && n > 1) v[k] = p.max;  // exactly the bound written, no rounding
    }
  } else {
    const model::UnitCubeSampler sampler(model::SamplerKind::kSobol, static_cast<int>(d),
                                         spec.design_seed, kDesignStream);
    sampler.fill(index, 1, v.data());
    for (size_t k = 0; k < d; ++k) {
      const auto& p = spec.parameters[k];
      v[k] = p.min + (p.max - p.min) * v[k];
    }
  }
  return v;
}

std::vector<model::HandParameterValue> point_hand_values(const SweepSpec& spec,
                                                         const model::Hand& hand,
                                                         const std::vector<double>& values) {
  std::vector<model::HandParameterValue> out;
  for (size_t k = 0; k < spec.parameters.size() && k < values.size(); ++k) {
    const SweepParameter& p = spec.parameters[k];
    if (p.shift.empty()) {
      out.push_back({p.path, values[k]});
      continue;
    }
    for (const auto& path : p.shift)
      out.push_back({path, model::get_hand_parameter(hand, path) + values[k]});
  }
  return out;
}

}  // namespace foldhand::studies::sweep
