#pragma once
// A certificate that a point lies strictly inside a convex polytope, in a few dot products per
// point (issue 18, aim 1): the interior filter before Quickhull for large blocks (hull_prefilter).
//
// P = hull(points) is the union of the cones from an interior point c (the mean of P's vertices,
// checked below every facet plane) through its triangular facets F, cut off by F's plane. A cube
// map over directions seen from c lists, for each cell, every facet whose cone can reach the cell
// (complete: the cone's projection onto each cube face is bounded exactly, widened by 1e-9). If p
// is below the planes of all facets listed for its cell by a margin of 1e-9 of P's size, it is
// below the plane of the facet whose cone holds it, so p ∈ int P. Testing more planes than that
// one loses nothing, since P is convex and lies below every facet plane. The margin is far above
// the planes' rounding (unit normals of triangles whose smallest angle has a sine ≥ 1e-5); cells
// reached by a thinner facet certify nothing, which makes the filter slower, never wrong.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace foldhand::model::inline geometry {

class StarInterior {
 public:
  // Certifies nothing when hull(points) is flat or has fewer than 4 facets.
  explicit StarInterior(const std::vector<Eigen::Vector3d>& points);

  bool empty() const { return cell_kind_.empty(); }
  // True only if p is strictly inside hull(points) (see the header comment); false says nothing.
  bool certified_interior(const Eigen::Vector3d& p) const;
  // P's vertices: a filter keeps them (they are never certified), so every point it drops lies
  // inside the hull of what it keeps.
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }

 private:
  int cell_of(const Eigen::Vector3d& d) const;

  struct Plane {
    Eigen::Vector3d normal;  // unit, away from c
    double offset;           // normal·x = offset on the plane
  };
  Eigen::Vector3d c_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d lookup_ = Eigen::Matrix3d::Identity();  // cells are over directions of lookup_·d
  double reach_ = 0;                                      // max |v − c| over P's vertices
  double margin_ = 0;                                     // 1e-9·reach_
  int grid_ = 0;                                          // cells per cube-face edge
  std::vector<Plane> planes_;
  // A cell's planes: kSlots indices at cell_slots_[k·kSlots], padded (kSlotted), or, when it
  // lists more, long_planes_[long_start_[k] .. long_start_[k + 1]) (kLong); kUnsafe cells are
  // reached by a facet too thin to trust and certify nothing.
  static constexpr size_t kSlots = 8;
  enum : uint8_t { kSlotted, kLong, kUnsafe };
  std::vector<uint8_t> cell_kind_;
  std::vector<uint32_t> cell_slots_;
  std::vector<uint32_t> long_start_;
  std::vector<uint32_t> long_planes_;
  std::vector<Eigen::Vector3d> vertices_;
};

}  // namespace foldhand::model::inline geometry
