#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace foldhand::model::grasp {

// voxel_keys (model/geometry/voxel_volume.hpp) for one block's contact candidates: the same keys,
// sorted and de-duplicated, but by an LSD radix sort over the bytes that differ (a block's
// candidates span a few hundred cells per axis, so most of the 8 key bytes are constant and their
// passes are skipped). std::sort was 7 % of Table I's time; the result is identical.
inline std::vector<uint64_t> radix_voxel_keys(const std::vector<Eigen::Vector3d>& points,
                                              double h) {
  constexpr int64_t kOffset = int64_t(1) << 20;
  constexpr uint64_t kMask = (uint64_t(1) << 21) - 1;
  std::vector<uint64_t> keys(points.size()), tmp(points.size());
  const double inv = 1.0 / h;
  uint64_t all_and = ~uint64_t(0), all_or = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const auto ix = static_cast<int64_t>(std::floor(p.x() * inv)) + kOffset;
    const auto iy = static_cast<int64_t>(std::floor(p.y() * inv)) + kOffset;
    const auto iz = static_cast<int64_t>(std::floor(p.z() * inv)) + kOffset;
    keys[i] = (static_cast<uint64_t>(ix) & kMask) << 42 |
              (static_cast<uint64_t>(iy) & kMask) << 21 | (static_cast<uint64_t>(iz) & kMask);
    all_and &= keys[i];
    all_or |= keys[i];
  }
  const uint64_t varying = all_and ^ all_or;  // bits that are not the same in every key
  for (int shift = 0; shift < 64; shift += 8) {
    if (((varying >> shift) & 0xff) == 0) continue;
    std::array<size_t, 257> count{};
    for (uint64_t k : keys) ++count[((k >> shift) & 0xff) + 1];
    for (int b = 0; b < 256; ++b) count[b + 1] += count[b];
    for (uint64_t k : keys) tmp[count[(k >> shift) & 0xff]++] = k;
    keys.swap(tmp);
  }
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

}  // namespace foldhand::model::grasp
