// Metrics of a hand variant for studies and the optimiser (see design_metrics.hpp).
#include "optimize/objective/design_metrics.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>

#include "model/io/input_error.hpp"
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
  }
  return "?";
}

std::string metric_label(const MetricSpec& m) {
  std::string s = std::string(metric_name(m.metric)) + "(";
  for (size_t i = 0; i < m.config.fingers.size(); ++i)
    s += (i ? "," : "") + std::to_string(m.config.fingers[i] + 1);
  s += m.config.palm == PalmMode::kFolding ? ";F)" : ";U)";
  return s;
}

MetricSpec parse_metric(const YAML::Node& node, const model::Hand& hand, const std::string& file,
                        const std::string& key, std::initializer_list<const char*> extra_keys) {
  const int line = node.Mark().line + 1;
  if (!node.IsMap())
    throw InputError(file, line, key, "expected a mapping {metric: …, config: [...], palm: …}");
  for (const auto& kv : node) {
    const auto k = kv.first.as<std::string>();
    const bool extra =
        std::any_of(extra_keys.begin(), extra_keys.end(), [&](const char* e) { return k == e; });
    if (k != "metric" && k != "config" && k != "palm" && !extra)
      throw InputError(file, kv.first.Mark().line + 1, key + "." + k,
                       "unknown key; expected metric, config or palm");
  }
  MetricSpec m;
  if (!node["metric"]) throw InputError(file, line, key + ".metric", "missing");
  const auto name = node["metric"].as<std::string>();
  static const std::map<std::string, Metric> kNames = {{"eta", Metric::kEta},
                                                       {"eta_voxel", Metric::kEtaVoxel},
                                                       {"mssv", Metric::kMssv},
                                                       {"mvm", Metric::kMvm},
                                                       {"instances", Metric::kInstances}};
  const auto it = kNames.find(name);
  if (it == kNames.end())
    throw InputError(
        file, node["metric"].Mark().line + 1, key + ".metric",
        "'" + name + "' is not a metric; expected eta, eta_voxel, mssv, mvm or instances");
  m.metric = it->second;
  const YAML::Node cfg = node["config"];
  if (!cfg || !cfg.IsSequence() || cfg.size() == 0)
    throw InputError(file, cfg ? cfg.Mark().line + 1 : line, key + ".config",
                     "expected a list of finger numbers, e.g. [1, 2, 3]");
  std::string text;
  for (size_t i = 0; i < cfg.size(); ++i) text += (i ? "," : "") + cfg[i].as<std::string>();
  try {
    m.config.fingers = model::grasp::parse_finger_list(text, hand);
  } catch (const std::exception& e) {
    throw InputError(file, cfg.Mark().line + 1, key + ".config", e.what());
  }
  m.config.palm = PalmMode::kFolding;
  if (node["palm"]) {
    try {
      m.config.palm = model::grasp::parse_palm_mode(node["palm"].as<std::string>());
    } catch (const std::exception& e) {
      throw InputError(file, node["palm"].Mark().line + 1, key + ".palm",
                       "expected adducted or folding");
    }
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
  std::optional<model::PalmTable> table;
  std::vector<double> out;
  out.reserve(metrics.size());
  for (const MetricSpec& m : metrics) {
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
      it = done.emplace(key, model::grasp::grasp_analysis(hand, m.config, options, t)).first;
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
    }
  }
  return out;
}

}  // namespace foldhand::optimize
