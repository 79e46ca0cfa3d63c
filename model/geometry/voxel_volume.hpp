#pragma once
// Voxel-occupancy volume: the number of cubic cells of side h that contain at least one sample,
// times h³. Unlike a convex hull it does not fill concavities, so it bounds a non-convex
// reachable set more tightly (MODEL-NOTES §2, η); it converges from below as samples grow and
// depends on h (a thin set is thickened to about one cell), so reports state h.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace foldhand::model::inline geometry {

// Sorted, de-duplicated cell keys of the points for cell size h (m). Cells are indexed from the
// origin, 21 bits per axis (±1 048 576 cells: ±1 km at 1 mm).
// A bitmap over the points' bounding grid of cells de-duplicates them in O(N + cells) (issue 18);
// far-apart or very sparse points fall back to the sort.
std::vector<uint64_t> voxel_keys(const std::vector<Eigen::Vector3d>& points, double h);

// The same keys by sort + unique: the reference voxel_keys is tested against.
std::vector<uint64_t> voxel_keys_by_sort(const std::vector<Eigen::Vector3d>& points, double h);

// Union of sorted key sets.
std::vector<uint64_t> voxel_union(const std::vector<std::vector<uint64_t>>& sets);
// The number of cells in that union, the sets read in place: volumes need only the count, and the
// workspace's merges no longer copy every block's keys or keep the unions' (issue 18: fresh
// pages cost ≈ 9 µs each on the CI machine).
size_t voxel_union_size(const std::vector<const std::vector<uint64_t>*>& sets);
size_t voxel_union_size(const std::vector<std::vector<uint64_t>>& sets);
// The same union by merging the sets in turn (voxel_union's fallback for sparse grids, and its
// test oracle).
std::vector<uint64_t> voxel_union_by_merge(const std::vector<std::vector<uint64_t>>& sets);

inline double voxel_volume(size_t cells, double h) {
  return static_cast<double>(cells) * h * h * h;
}

}  // namespace foldhand::model::inline geometry
