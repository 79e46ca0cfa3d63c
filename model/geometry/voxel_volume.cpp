#include "model/geometry/voxel_volume.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace foldhand::model {

std::vector<uint64_t> voxel_keys(const std::vector<Eigen::Vector3d>& points, double h) {
  constexpr int64_t kOffset = int64_t(1) << 20;
  constexpr uint64_t kMask = (uint64_t(1) << 21) - 1;
  std::vector<uint64_t> keys;
  keys.reserve(points.size());
  const double inv = 1.0 / h;
  for (const auto& p : points) {
    const auto ix = static_cast<int64_t>(std::floor(p.x() * inv)) + kOffset;
    const auto iy = static_cast<int64_t>(std::floor(p.y() * inv)) + kOffset;
    const auto iz = static_cast<int64_t>(std::floor(p.z() * inv)) + kOffset;
    keys.push_back((static_cast<uint64_t>(ix) & kMask) << 42 |
                   (static_cast<uint64_t>(iy) & kMask) << 21 | (static_cast<uint64_t>(iz) & kMask));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

std::vector<uint64_t> voxel_union(const std::vector<std::vector<uint64_t>>& sets) {
  std::vector<uint64_t> out;
  for (const auto& s : sets) {
    std::vector<uint64_t> merged;
    merged.reserve(out.size() + s.size());
    std::set_union(out.begin(), out.end(), s.begin(), s.end(), std::back_inserter(merged));
    out.swap(merged);
  }
  return out;
}

}  // namespace foldhand::model
