// Metrics of a hand variant for studies and the optimiser (see design_metrics.hpp).
#include "optimize/objective/design_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "model/grasp/grasp_configuration.hpp"
#include "model/inhand/inhand_applicability.hpp"
#include "model/io/input_error.hpp"
#include "model/io/number_text.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::optimize {

using model::grasp::GraspConfiguration;
using model::grasp::PalmMode;

const char* metric_name(Metric m) {
  switch (m) {
    case Metric::kEta:
      return "eta";
    case Metric::kEtaVoxel:
      return "eta_voxel";
    case Metric::kMssv:
      return "mssv";
    case Metric::kMvm:
      return "mvm";
    case Metric::kInstances:
      return "instances";
    case Metric::kInHandTravel:
      return "inhand_travel";
    case Metric::kInHandRotationDeg:
      return "inhand_rotation_deg";
    case Metric::kInHandTranslationMm:
      return "inhand_translation_mm";
  }
  return "?";
}

bool is_inhand_metric(Metric m) {
  return m == Metric::kInHandTravel || m == Metric::kInHandRotationDeg ||
         m == Metric::kInHandTranslationMm;
}

std::string metric_label(const MetricSpec& m) {
  if (is_inhand_metric(m.metric))
    return std::string(metric_name(m.metric)) + "(" + io::number_text(m.object.diameter_m * 1e3) +
           "mm," + io::number_text(m.object.mass_kg * 1e3) + "g)";
  std::string s = std::string(metric_name(m.metric)) + "(";
  for (size_t i = 0; i < m.config.fingers.size(); ++i)
    s += (i ? "," : "") + std::to_string(m.config.fingers[i] + 1);
  s += m.config.palm == PalmMode::kFolding ? ";F)" : ";U)";
  return s;
}

MetricSpec parse_metric(const YAML::Node& node, const model::Hand& hand, const std::string& file,
                        const std::string& key, std::initializer_list<const char*> extra_keys) {
  const int line = node.Mark().line + 1;
  // A key or value that must be a word: a mapping or list there (`[0, 2metric:, 3]`, `? [a]`)
  // made as<std::string> throw YAML::TypedBadConversion (found by fuzz/fuzz_sweep_spec).
  const auto text_of = [&](const YAML::Node& n, const std::string& at) {
    if (n.IsMap() || n.IsSequence())
      throw InputError(file, n.Mark().line + 1, at,
                       "expected a name or a number, got a list or "
                       "mapping");
    return n.as<std::string>();
  };
  if (!node.IsMap())
    throw InputError(file, line, key, "expected a mapping {metric: …, config: [...], palm: …}");
  MetricSpec m;
  if (!node["metric"]) throw InputError(file, line, key + ".metric", "missing");
  const auto name = text_of(node["metric"], key + ".metric");
  static const std::map<std::string, Metric> kNames = {
      {"eta", Metric::kEta},
      {"eta_voxel", Metric::kEtaVoxel},
      {"mssv", Metric::kMssv},
      {"mvm", Metric::kMvm},
      {"instances", Metric::kInstances},
      {"inhand_travel", Metric::kInHandTravel},
      {"inhand_rotation_deg", Metric::kInHandRotationDeg},
      {"inhand_translation_mm", Metric::kInHandTranslationMm}};
  const auto it = kNames.find(name);
  if (it == kNames.end())
    throw InputError(file, node["metric"].Mark().line + 1, key + ".metric",
                     "'" + name +
                         "' is not a metric; expected eta, eta_voxel, mssv, mvm, instances, "
                         "inhand_travel, inhand_rotation_deg or inhand_translation_mm");
  m.metric = it->second;
  const bool inhand = is_inhand_metric(m.metric);
  for (const auto& kv : node) {
    const auto k = text_of(kv.first, key);
    const bool extra =
        std::any_of(extra_keys.begin(), extra_keys.end(), [&](const char* e) { return k == e; });
    const bool known =
        k == "metric" || extra ||
        (inhand ? k == "diameter_mm" || k == "mass_g" : k == "config" || k == "palm");
    if (!known)
      throw InputError(file, kv.first.Mark().line + 1, key + "." + k,
                       inhand ? "unknown key for an in-hand metric; expected metric, diameter_mm "
                                "and mass_g (Ω is {1, 2, 3}, the palm opens over its travel)"
                              : "unknown key; expected metric, config or palm");
  }
  if (inhand) {
    auto positive = [&](const char* k) {
      const YAML::Node v = node[k];
      if (!v) throw InputError(file, line, key + "." + k, "missing (a number > 0)");
      double x = 0;
      try {
        x = v.as<double>();
      } catch (const std::exception&) {
        x = std::nan("");
      }
      if (!(x > 0) || !std::isfinite(x))
        throw InputError(file, v.Mark().line + 1, key + "." + k, "expected a number > 0");
      return x;
    };
    m.object.diameter_m = positive("diameter_mm") * 1e-3;
    m.object.mass_kg = positive("mass_g") * 1e-3;
    if (const std::string why = model::inhand::inhand_not_applicable(hand); !why.empty())
      throw InputError(file, line, key + ".metric", "in-hand metrics do not apply: " + why);
    m.config.fingers = {0, 1, 2};
    m.config.palm = PalmMode::kFolding;
    return m;
  }
  const YAML::Node cfg = node["config"];
  if (!cfg || !cfg.IsSequence() || cfg.size() == 0)
    throw InputError(file, cfg ? cfg.Mark().line + 1 : line, key + ".config",
                     "expected a list of finger names or numbers, e.g. [thumb, index, middle] "
                     "or [1, 2, 3]");
  std::string text;
  for (size_t i = 0; i < cfg.size(); ++i)
    text += (i ? "," : "") + text_of(cfg[i], key + ".config[" + std::to_string(i) + "]");
  try {
    m.config.fingers = model::grasp::parse_finger_list(text, hand);
  } catch (const std::exception& e) {
    throw InputError(file, cfg.Mark().line + 1, key + ".config", e.what());
  }
  // Folding by default where the palm folds; a fixed palm has only the adducted state.
  m.config.palm = model::palm_folds(hand) ? PalmMode::kFolding : PalmMode::kAdducted;
  if (node["palm"]) {
    try {
      m.config.palm = model::grasp::parse_palm_mode(node["palm"].as<std::string>());
    } catch (const std::exception& e) {
      throw InputError(file, node["palm"].Mark().line + 1, key + ".palm",
                       "expected adducted or folding");
    }
    if (const std::string why = model::grasp::configuration_not_applicable(m.config, hand);
        !why.empty())
      throw InputError(file, node["palm"].Mark().line + 1, key + ".palm", why);
  }
  return m;
}

std::vector<double> evaluate_metrics(const model::Hand& hand,
                                     const std::vector<MetricSpec>& metrics,
                                     const model::grasp::GraspOptions& options) {
  return evaluate_metrics(hand, metrics, options, nullptr);
}

std::vector<double> evaluate_metrics(const model::Hand& hand,
                                     const std::vector<MetricSpec>& metrics,
                                     const model::grasp::GraspOptions& options,
                                     const model::PalmTable* palm_table) {
  // One grasp analysis per distinct (Ω, palm); one fold table for all folding ones.
  std::map<std::pair<std::vector<int>, int>, model::grasp::GraspResult> done;
  std::map<std::pair<double, double>, std::optional<model::inhand::InHandResult>> inhand;
  // The in-hand metrics' model: its defaults (10 palm steps over the full travel, Sec. IV.B).
  const model::inhand::InHandOptions inhand_options{};
  std::optional<model::PalmTable> table;
  std::vector<double> out;
  out.reserve(metrics.size());
  // The voxel estimate only when a metric reads it (its keys are ~9 % of an analysis).
  model::grasp::GraspOptions grasp_options = options;
  grasp_options.voxel_estimate =
      std::any_of(metrics.begin(), metrics.end(),
                  [](const MetricSpec& m) { return m.metric == Metric::kEtaVoxel; });
  for (const MetricSpec& m : metrics) {
    if (is_inhand_metric(m.metric)) {
      // One simulation per sphere; no grasp (invalid_argument from the search) is travel 0.
      const auto k = std::make_pair(m.object.diameter_m, m.object.mass_kg);
      auto ih = inhand.find(k);
      if (ih == inhand.end()) {
        std::optional<model::inhand::InHandResult> r;
        try {
          r = model::inhand::simulate_inhand(hand, m.object, inhand_options);
        } catch (const std::invalid_argument&) {
        }
        ih = inhand.emplace(k, std::move(r)).first;
      }
      const auto& r = ih->second;
      const bool held = r && !r->steps.empty();
      const double nan = std::nan("");
      switch (m.metric) {
        case Metric::kInHandTravel:
          // The last step held over the steps commanded (k/N, the palm fraction that step was
          // commanded to; the recorded servo ratio differs from it by round-off).
          out.push_back(held ? (r->completed ? 1.0
                                             : static_cast<double>(r->steps.back().step) /
                                                   inhand_options.steps)
                             : 0.0);
          break;
        case Metric::kInHandRotationDeg:
          out.push_back(held ? r->rotation_rad * 180.0 / M_PI : nan);
          break;
        default:
          out.push_back(held ? r->translation_norm_m * 1e3 : nan);
          break;
      }
      continue;
    }
    const auto key = std::make_pair(m.config.fingers, static_cast<int>(m.config.palm));
    auto it = done.find(key);
    if (it == done.end()) {
      const model::PalmTable* t = nullptr;
      if (m.config.palm == PalmMode::kFolding) {
        if (palm_table) {
          t = palm_table;
        } else {
          if (!table) table = model::palm_fold_table(hand, options.palm_table_rows);
          t = &*table;
        }
      }
      it = done.emplace(key, model::grasp::grasp_analysis(hand, m.config, grasp_options, t)).first;
    }
    const auto& r = it->second;
    switch (m.metric) {
      case Metric::kEta:
        out.push_back(r.eta);
        break;
      case Metric::kEtaVoxel:
        out.push_back(r.eta_voxel);
        break;
      case Metric::kMssv:
        out.push_back(r.quality.ssv.mean);
        break;
      case Metric::kMvm:
        out.push_back(r.quality.vm.mean);
        break;
      case Metric::kInstances:
        out.push_back(static_cast<double>(r.instances));
        break;
      default:  // in-hand metrics are handled above
        break;
    }
  }
  return out;
}

}  // namespace foldhand::optimize
