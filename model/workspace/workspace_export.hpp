#pragma once
// Exports of a reachable-workspace result: JSON (the `workspace` command's schema), PLY point
// cloud (ASCII, one colour per finger: MeshLab, CloudCompare, Open3D read it) and a PNG plot in
// the style of Fig. 3b–d.
#include <nlohmann/json.hpp>
#include <string>

#include "model/workspace/reachable_workspace.hpp"

namespace foldhand::model::inline workspace {

struct Provenance {
  std::string hand_file;
  std::string hand_sha256;
};

nlohmann::ordered_json workspace_to_json(const WorkspaceResult& r, const Provenance& p);
// Needs options.keep_points. At most `max_points_per_finger` points per finger (evenly strided).
std::string workspace_to_ply(const WorkspaceResult& r, size_t max_points_per_finger = 200000);
void plot_workspace(const WorkspaceResult& r, const std::string& png_path, const std::string& title,
                    size_t max_points_per_finger = 6000);
// The same with `hand` (may be null) drawn in its reference posture, in the four views of
// model/plot/hand_figure.hpp.
void plot_workspace(const Hand* hand, const WorkspaceResult& r, const std::string& png_path,
                    const std::string& title, size_t max_points_per_finger = 6000);

}  // namespace foldhand::model::inline workspace
