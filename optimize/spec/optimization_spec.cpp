// Reading the optimisation spec strictly: unknown keys, wrong types, empty
// bounds and unknown paths are refused with the file, line and key (see
// optimization_spec.hpp).
#include "optimize/spec/optimization_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "model/hand/hand_parameter.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"
#include "model/io/yaml_map.hpp"

namespace foldhand::optimize {
namespace {

int line_of(const YAML::Node& n) {
  return n.Mark().line + 1;
}

// A mapping of the spec: io::YamlMap (unknown keys with the nearest suggested,
// keys written twice, ill-typed values refused with file, line and key) with
// the spec's defaults.
class Map {
 public:
  Map(const YAML::Node& node, std::string source, std::string path,
      std::initializer_list<const char*> allowed)
      : map_(node, source, path, std::vector<std::string>(allowed.begin(), allowed.end()), 0,
             "a mapping") {}
  std::string key(const std::string& k) const { return map_.key(k); }
  bool has(const char* k) const { return map_.has(k); }
  YAML::Node get(const char* k) const { return map_.get(k); }
  YAML::Node require(const char* k) const {
    if (!map_.has(k)) throw InputError(map_.file(), map_.line(), key(k), "missing");
    return map_.get(k);
  }
  double number(const char* k, double fallback, bool required = false) const {
    if (!has(k)) {
      if (required) require(k);
      return fallback;
    }
    return map_.number(k);
  }
  int64_t integer(const char* k, int64_t fallback, int64_t lo) const {
    const double v = number(k, static_cast<double>(fallback));
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > 9.0e15)
      throw InputError(map_.file(), map_.line_of(k), key(k),
                       "expected an integer ≥ " + std::to_string(lo));
    return static_cast<int64_t>(v);
  }
  bool boolean(const char* k, bool fallback) const { return map_.boolean_or(k, fallback); }
  // Paths, names and labels end up in reports: well-formed UTF-8 without
  // control characters.
  std::string string(const char* k, const std::string& fallback) const {
    return map_.text_or(k, fallback);
  }
  const std::string& source() const { return map_.file(); }

 private:
  io::YamlMap map_;
};

YAML::Node load(const std::string& text, const std::string& source) {
  return io::load_yaml(text, source);
}

void check_path(const model::Hand& hand, const std::string& path, const std::string& source,
                int line) {
  model::get_hand_parameter(hand, path, source,
                            line);  // throws with the path named
}

const std::set<std::string> kGlobal = {"GN_ISRES", "GN_CRS2_LM", "GN_DIRECT_L", "GN_MLSL_LDS",
                                       "none"};
const std::set<std::string> kLocal = {"LN_BOBYQA", "LN_COBYLA", "none"};

// Design variables: hand paths, each once, with bounds that hold the start.
void read_variables(const Map& top, const std::string& source,
                    [[maybe_unused]] const model::Hand& hand, OptimizationSpec& s) {
  // ---- variables ----
  const YAML::Node vars = top.require("variables");
  if (!vars.IsSequence() || vars.size() == 0)
    throw InputError(source, line_of(vars), "variables", "expected a non-empty list");
  std::set<std::string> seen;
  for (size_t i = 0; i < vars.size(); ++i) {
    const std::string key = "variables[" + std::to_string(i) + "]";
    const Map m(vars[i], source, key, {"path", "min", "max"});
    DesignVariable v;
    v.line = line_of(vars[i]);
    v.path = m.string("path", "");
    if (v.path.empty()) throw InputError(source, v.line, m.key("path"), "missing");
    if (!seen.insert(v.path).second)
      throw InputError(source, v.line, m.key("path"), "'" + v.path + "' is listed twice");
    check_path(hand, v.path, source, line_of(m.get("path")));
    v.min = m.number("min", 0, true);
    v.max = m.number("max", 0, true);
    if (!(v.min < v.max))
      throw InputError(source, line_of(m.get("max")), m.key("max"),
                       "empty bounds: max must exceed min");
    const double start = model::get_hand_parameter(hand, v.path, source, v.line);
    if (start < v.min || start > v.max)
      throw InputError(source, v.line, key,
                       "the starting design's value " + std::to_string(start) +
                           " lies outside [min, max]: the start must be a "
                           "point of the design "
                           "space");
    s.variables.push_back(v);
  }
}

// Objective terms: grasp metrics (not in-hand ones, not instance counts) with
// positive weights.
void read_objective(const Map& top, const std::string& source,
                    [[maybe_unused]] const model::Hand& hand, OptimizationSpec& s) {
  // ---- objective ----
  const YAML::Node obj = top.require("objective");
  if (!obj.IsSequence() || obj.size() == 0)
    throw InputError(source, line_of(obj), "objective",
                     "expected a non-empty list of {metric, config, palm, weight}");
  for (size_t i = 0; i < obj.size(); ++i) {
    const std::string key = "objective[" + std::to_string(i) + "]";
    ObjectiveTerm t;
    t.metric = parse_metric(obj[i], hand, source, key, {"weight"});
    if (is_inhand_metric(t.metric.metric))
      throw InputError(source, line_of(obj[i]), key + ".metric",
                       "in-hand metrics are step functions of the design (a grasp held or "
                       "lost), "
                       "not objectives; use them in a sweep (foldhand study sweep)");
    const Map m(obj[i], source, key, {"metric", "config", "palm", "weight"});
    t.weight = m.number("weight", 1.0);
    if (!(t.weight > 0))
      throw InputError(source, line_of(obj[i]), m.key("weight"), "must be > 0 (maximised)");
    if (t.metric.metric == Metric::kInstances)
      throw InputError(source, line_of(obj[i]), m.key("metric"),
                       "'instances' counts grasps; it is not an objective");
    s.objective.push_back(t);
  }
}

// Constraints: which checks run, and linear relations between paths.
void read_constraints(const Map& top, const std::string& source,
                      [[maybe_unused]] const model::Hand& hand, OptimizationSpec& s) {
  // ---- constraints ----
  if (top.has("constraints")) {
    const Map c(top.get("constraints"), source, "constraints",
                {"envelope", "tendon_tension", "palm_excursion", "palm_servo_torque",
                 "spring_stress", "relations"});
    s.constraints.envelope = c.boolean("envelope", true);
    s.constraints.tendon_tension = c.boolean("tendon_tension", true);
    s.constraints.palm_excursion = c.boolean("palm_excursion", true);
    s.constraints.palm_servo_torque = c.boolean("palm_servo_torque", true);
    const std::string scope = c.string("spring_stress", "all");
    if (scope == "all")
      s.constraints.spring_stress = SpringStressScope::kAll;
    else if (scope == "fingers")
      s.constraints.spring_stress = SpringStressScope::kFingers;
    else if (scope == "none")
      s.constraints.spring_stress = SpringStressScope::kNone;
    else
      throw InputError(source, line_of(c.get("spring_stress")), "constraints.spring_stress",
                       "expected all, fingers or none");
    if (c.has("relations")) {
      const YAML::Node rel = c.get("relations");
      if (!rel.IsSequence())
        throw InputError(source, line_of(rel), "constraints.relations", "expected a list");
      for (size_t i = 0; i < rel.size(); ++i) {
        const std::string key = "constraints.relations[" + std::to_string(i) + "]";
        const Map m(rel[i], source, key, {"left", "right", "scale", "offset"});
        Relation r;
        r.line = line_of(rel[i]);
        r.left = m.string("left", "");
        r.right = m.string("right", "");
        if (r.left.empty()) throw InputError(source, r.line, m.key("left"), "missing");
        if (r.right.empty()) throw InputError(source, r.line, m.key("right"), "missing");
        check_path(hand, r.left, source, line_of(m.get("left")));
        check_path(hand, r.right, source, line_of(m.get("right")));
        r.scale = m.number("scale", 1.0);
        r.offset = m.number("offset", 0.0);
        s.constraints.relations.push_back(r);
      }
    }
  }
}

// The search: NLopt global and local methods and their budgets.
void read_algorithm(const Map& top, const std::string& source,
                    [[maybe_unused]] const model::Hand& hand, OptimizationSpec& s) {
  // ---- algorithm ----
  if (top.has("algorithm")) {
    const Map a(top.get("algorithm"), source, "algorithm",
                {"global", "local", "global_evaluations", "local_evaluations", "max_wall_s", "seed",
                 "local_xtol_rel", "population"});
    s.algorithm.global = a.string("global", s.algorithm.global);
    if (!kGlobal.count(s.algorithm.global))
      throw InputError(source, line_of(a.get("global")), "algorithm.global",
                       "'" + s.algorithm.global +
                           "': expected GN_ISRES, GN_CRS2_LM, GN_DIRECT_L, "
                           "GN_MLSL_LDS or none");
    s.algorithm.local = a.string("local", s.algorithm.local);
    if (!kLocal.count(s.algorithm.local))
      throw InputError(source, line_of(a.get("local")), "algorithm.local",
                       "'" + s.algorithm.local + "': expected LN_BOBYQA, LN_COBYLA or none");
    if (s.algorithm.global == "GN_MLSL_LDS" && s.algorithm.local == "none")
      throw InputError(source, line_of(a.get("global")), "algorithm.local",
                       "GN_MLSL_LDS needs a local method (LN_BOBYQA or LN_COBYLA)");
    s.algorithm.global_evaluations =
        static_cast<int>(a.integer("global_evaluations", s.algorithm.global_evaluations, 0));
    s.algorithm.local_evaluations =
        static_cast<int>(a.integer("local_evaluations", s.algorithm.local_evaluations, 0));
    s.algorithm.max_wall_s = a.number("max_wall_s", 0);
    if (s.algorithm.max_wall_s < 0)
      throw InputError(source, line_of(a.get("max_wall_s")), "algorithm.max_wall_s",
                       "must be ≥ 0 (0: no limit)");
    s.algorithm.seed = static_cast<uint64_t>(a.integer("seed", 1, 0));
    s.algorithm.local_xtol_rel = a.number("local_xtol_rel", s.algorithm.local_xtol_rel);
    if (!(s.algorithm.local_xtol_rel > 0))
      throw InputError(source, line_of(a.get("local_xtol_rel")), "algorithm.local_xtol_rel",
                       "must be > 0");
    s.algorithm.population = static_cast<double>(a.integer("population", 0, 0));
  }
  if (s.algorithm.global == "none" && s.algorithm.local == "none")
    throw InputError(source, 1, "algorithm", "both global and local are none: nothing to run");
}

// Posture sampling, sensitivities, spring proposals and sizing.
void read_sampling_sensitivity_sizing(const Map& top, const std::string& source,
                                      [[maybe_unused]] const model::Hand& hand,
                                      OptimizationSpec& s) {
  // ---- sampling ----
  if (top.has("sampling")) {
    const Map m(
        top.get("sampling"), source, "sampling",
        {"samples", "seed", "replicates", "holdout_factor", "palm_table_rows", "tendon_tension_n"});
    s.sampling.samples = static_cast<uint64_t>(m.integer("samples", s.sampling.samples, 64));
    s.sampling.seed = static_cast<uint64_t>(m.integer("seed", 1, 0));
    s.sampling.replicates = static_cast<int>(m.integer("replicates", s.sampling.replicates, 0));
    s.sampling.holdout_factor =
        static_cast<int>(m.integer("holdout_factor", s.sampling.holdout_factor, 4));
    s.sampling.palm_table_rows =
        static_cast<int>(m.integer("palm_table_rows", s.sampling.palm_table_rows, 3));
    s.sampling.tendon_tension_n = m.number("tendon_tension_n", s.sampling.tendon_tension_n);
    if (!(s.sampling.tendon_tension_n > 0))
      throw InputError(source, line_of(m.get("tendon_tension_n")), "sampling.tendon_tension_n",
                       "must be > 0");
  }
  if (top.has("sensitivity")) {
    const Map m(top.get("sensitivity"), source, "sensitivity", {"enabled", "step_fraction"});
    s.sensitivity.enabled = m.boolean("enabled", true);
    s.sensitivity.step_fraction = m.number("step_fraction", s.sensitivity.step_fraction);
    if (!(s.sensitivity.step_fraction > 0 && s.sensitivity.step_fraction <= 0.5))
      throw InputError(source, line_of(m.get("step_fraction")), "sensitivity.step_fraction",
                       "expected a fraction of the range in (0, 0.5]");
  }
  s.propose_springs = top.boolean("propose_springs", true);
  if (top.has("sizing")) {
    const Map m(top.get("sizing"), source, "sizing",
                {"enabled", "fingertip_force_n", "closing_margin"});
    s.sizing.enabled = m.boolean("enabled", true);
    s.sizing.fingertip_force_n = m.number("fingertip_force_n", s.sizing.fingertip_force_n);
    if (!(s.sizing.fingertip_force_n > 0))
      throw InputError(source, line_of(m.get("fingertip_force_n")), "sizing.fingertip_force_n",
                       "must be > 0");
    s.sizing.closing_margin = m.number("closing_margin", s.sizing.closing_margin);
    if (!(s.sizing.closing_margin >= 0))
      throw InputError(source, line_of(m.get("closing_margin")), "sizing.closing_margin",
                       "must be ≥ 0");
  }
}

}  // namespace

std::string spec_hand_file(const std::string& text, const std::string& source) {
  const YAML::Node root = load(text, source);
  if (root.IsMap() && root["hand"] && root["hand"].IsScalar())
    return root["hand"].as<std::string>();
  return "";
}

OptimizationSpec parse_optimization_spec(const std::string& text, const std::string& source,
                                         const model::Hand& hand) {
  OptimizationSpec s;
  s.source = source;
  s.text_sha256 = io::sha256_hex(text);
  const YAML::Node root = load(text, source);
  if (!root || root.IsNull()) throw InputError(source, 1, "", "the spec is empty");
  const Map top(root, source, "",
                {"hand", "variables", "objective", "normalise", "constraints", "algorithm",
                 "sampling", "sensitivity", "propose_springs", "sizing"});
  s.hand_file = top.string("hand", "");
  read_variables(top, source, hand, s);
  read_objective(top, source, hand, s);
  s.normalise = top.boolean("normalise", true);
  read_constraints(top, source, hand, s);
  read_algorithm(top, source, hand, s);
  read_sampling_sensitivity_sizing(top, source, hand, s);
  return s;
}

}  // namespace foldhand::optimize
