#include "model/workspace/workspace_export.hpp"

#include <array>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "model/io/version.hpp"
#include "model/plot/hand_figure.hpp"

namespace foldhand::model::inline workspace {
namespace {

nlohmann::ordered_json volume_json(const VolumeEstimate& v) {
  nlohmann::ordered_json j;
  j["hull_volume_m3"] = v.hull_m3;
  j["hull_volume_se_m3"] = v.hull_se_m3;
  j["voxel_volume_m3"] = v.voxel_m3;
  j["voxel_volume_se_m3"] = v.voxel_se_m3;
  j["hull_volume_replicates_m3"] = v.hull_replicates_m3;
  j["voxel_volume_replicates_m3"] = v.voxel_replicates_m3;
  return j;
}

constexpr std::array<std::array<int, 3>, 6> kColours = {
    {{228, 26, 28}, {55, 126, 184}, {77, 175, 74}, {152, 78, 163}, {255, 127, 0}, {166, 86, 40}}};

// An odd stride: the samples are Sobol' points in index order, and every 2^k-th of them lies in
// one 2^−k slice of a joint's range (hull_prefilter.cpp), so an even stride would draw a slice of
// the workspace. Odd strides only thin it.
size_t stride_for(size_t n, size_t max) {
  return n <= max || max == 0 ? 1 : ((n + max - 1) / max) | 1;
}

}  // namespace

nlohmann::ordered_json workspace_to_json(const WorkspaceResult& r, const Provenance& p) {
  nlohmann::ordered_json j;
  j["version"] = kVersion;
  j["hand_file"] = p.hand_file;
  j["hand_sha256"] = p.hand_sha256;
  j["state"] = hand_state_name(r.options.state);
  j["samples"] = r.options.samples;
  j["samples_per_replicate"] = r.options.samples / static_cast<uint64_t>(r.options.replicates);
  j["seed"] = r.options.seed;
  j["sampler"] = sampler_kind_name(r.options.sampler);
  j["replicates"] = r.options.replicates;
  j["voxel_size_m"] = r.options.voxel_size_m;
  j["point"] = "fingertip";
  const auto hand = volume_json(r.hand);
  for (auto it = hand.begin(); it != hand.end(); ++it) j[it.key()] = it.value();
  nlohmann::ordered_json fingers = nlohmann::ordered_json::array();
  for (const auto& f : r.fingers) {
    nlohmann::ordered_json fj;
    fj["name"] = f.name;
    const auto v = volume_json(f.volume);
    for (auto it = v.begin(); it != v.end(); ++it) fj[it.key()] = it.value();
    fj["bbox_min_m"] = {f.min_m.x(), f.min_m.y(), f.min_m.z()};
    fj["bbox_max_m"] = {f.max_m.x(), f.max_m.y(), f.max_m.z()};
    fingers.push_back(fj);
  }
  j["fingers"] = fingers;
  return j;
}

std::string workspace_to_ply(const WorkspaceResult& r, size_t max_points) {
  size_t total = 0;
  for (const auto& f : r.fingers) {
    if (f.points.empty()) throw std::logic_error("workspace_to_ply needs keep_points");
    const size_t s = stride_for(f.points.size(), max_points);
    total += (f.points.size() + s - 1) / s;
  }
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment foldhand " << kVersion << " reachable workspace, state "
      << hand_state_name(r.options.state) << ", seed " << r.options.seed << ", units m\n";
  for (size_t i = 0; i < r.fingers.size(); ++i)
    out << "comment finger " << i + 1 << " " << r.fingers[i].name << "\n";
  out << "element vertex " << total
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty "
         "uchar green\nproperty uchar blue\nproperty uchar finger\nend_header\n";
  char buf[128];
  for (size_t i = 0; i < r.fingers.size(); ++i) {
    const auto& c = kColours[i % kColours.size()];
    const auto& pts = r.fingers[i].points;
    const size_t s = stride_for(pts.size(), max_points);
    for (size_t k = 0; k < pts.size(); k += s) {
      std::snprintf(buf, sizeof buf, "%.6g %.6g %.6g %d %d %d %zu\n", pts[k].x(), pts[k].y(),
                    pts[k].z(), c[0], c[1], c[2], i + 1);
      out << buf;
    }
  }
  return out.str();
}

void plot_workspace(const WorkspaceResult& r, const std::string& png_path, const std::string& title,
                    size_t max_points) {
  plot_workspace(nullptr, r, png_path, title, max_points);
}

void plot_workspace(const Hand* hand, const WorkspaceResult& r, const std::string& png_path,
                    const std::string& title, size_t max_points) {
  // The four views of model/plot/hand_figure.hpp (palmar, front, side, perspective) with the hand
  // in its reference posture drawn in, one colour per finger as in `hand plot`.
  std::vector<plot::PointSet> sets;
  for (size_t i = 0; i < r.fingers.size(); ++i) {
    if (r.fingers[i].points.empty()) throw std::logic_error("plot_workspace needs keep_points");
    sets.push_back({r.fingers[i].name, r.fingers[i].points, static_cast<int>(i)});
  }
  char vol[160];
  std::snprintf(vol, sizeof vol, " (hull %.1f cm^3, voxel %.1f cm^3)", r.hand.hull_m3 * 1e6,
                r.hand.voxel_m3 * 1e6);
  plot::plot_points_with_hand(hand, sets, png_path, title + vol, max_points);
}

}  // namespace foldhand::model::inline workspace
