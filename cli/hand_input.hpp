#pragma once
// The `--hand FILE` option shared by commands: the file's hand, or the built-in default.
#include <string>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"

namespace foldhand::cli {

struct HandInput {
  model::Hand hand;
  std::string source;  // the path, or "<default>"
  std::string sha256;  // of the canonical YAML (model/hand/hand_yaml.hpp)
};

inline HandInput load_hand_input(const std::string& path) {
  HandInput in;
  in.hand = path.empty() ? model::default_hand() : model::load_hand_file(path);
  in.source = path.empty() ? "<default>" : path;
  in.sha256 = model::canonical_hand_sha256(in.hand);
  return in;
}

}  // namespace foldhand::cli
