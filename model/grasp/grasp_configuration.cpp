#include "model/grasp/grasp_configuration.hpp"

#include <algorithm>
#include <cstdlib>

#include "model/io/input_error.hpp"
#include "model/palm/palm_folds.hpp"

namespace foldhand::model::grasp {

PalmMode parse_palm_mode(const std::string& s) {
  if (s == "adducted" || s == "U") return PalmMode::kAdducted;
  if (s == "folding" || s == "F") return PalmMode::kFolding;
  throw InputError("", 0, "palm", "unknown palm mode '" + s + "' (expected adducted or folding)");
}

const char* palm_mode_name(PalmMode m) {
  return m == PalmMode::kAdducted ? "adducted" : "folding";
}

int thumb_index(const Hand& hand) {
  return hand.finger_index("thumb");
}

std::vector<int> parse_finger_list(const std::string& text, const Hand& hand,
                                   const std::string& key) {
  const int n = static_cast<int>(hand.fingers.size());
  std::string names;
  for (int i = 0; i < n; ++i) names += (i ? ", " : "") + hand.fingers[static_cast<size_t>(i)].name;
  std::vector<int> out;
  // Split on every comma, so that an empty item ("thumb," or "thumb,,index") is an error rather
  // than silently dropped as std::getline would drop a trailing one.
  std::vector<std::string> items(1);
  for (char ch : text) {
    if (ch == ',')
      items.emplace_back();
    else
      items.back() += ch;
  }
  for (std::string item : items) {
    // Trim blanks so "thumb, index" reads as a user means it.
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    int idx = hand.finger_index(item);
    if (idx < 0 && !item.empty()) {
      char* end = nullptr;
      const long v = std::strtol(item.c_str(), &end, 10);
      if (*end == '\0' && v >= 1 && v <= n) idx = static_cast<int>(v - 1);
    }
    if (idx < 0)
      throw InputError("", 0, key,
                       "expected finger names (" + names + ") or numbers 1.." + std::to_string(n) +
                           " separated by commas, got '" + item + "' in '" + text + "'");
    if (std::find(out.begin(), out.end(), idx) != out.end())
      throw InputError("", 0, key,
                       "finger '" + hand.fingers[static_cast<size_t>(idx)].name +
                           "' listed twice in '" + text + "'");
    out.push_back(idx);
  }
  if (out.empty()) throw InputError("", 0, key, "expected at least one finger, got '" + text + "'");
  const int thumb = thumb_index(hand);
  if (thumb >= 0 && std::find(out.begin(), out.end(), thumb) == out.end())
    throw InputError("", 0, key,
                     "a grasp configuration must contain the thumb (finger " +
                         std::to_string(thumb + 1) + ", Sec. III.A), got '" + text + "'");
  std::sort(out.begin(), out.end());
  return out;
}

std::string finger_names(const std::vector<int>& fingers, const Hand& hand) {
  std::string s;
  for (size_t i = 0; i < fingers.size(); ++i)
    s += (i ? "," : "") + hand.fingers[static_cast<size_t>(fingers[i])].name;
  return s;
}

std::string configuration_not_applicable(const GraspConfiguration& config, const Hand& hand) {
  // A fixed palm has no F state (model/palm/palm_folds.hpp says why).
  if (config.palm == PalmMode::kFolding) return palm_fold_refusal(hand);
  return "";
}

}  // namespace foldhand::model::grasp
