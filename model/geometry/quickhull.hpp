#pragma once
// The 3-D convex hull by Quickhull (Barber, Dobkin & Huhdanpaa 1996), written for this project's
// inputs (issue 18, aim 1): a few thousand Monte Carlo samples in general position, of which a
// third or more are vertices. Qhull spends ≈ 1 µs per input point and ≈ 3 µs per vertex on them,
// mostly in its general machinery (sets, facet merging, memory pools); this builder keeps
// triangles with their three neighbours in one flat array and the outside sets as linked lists.
//
// It never merges facets. Instead it refuses (returns no mesh) whenever its floating-point
// decisions could be inconsistent, and the caller then runs Qhull (convex_hull_3d.cpp):
//  - the input is flat or nearly so (the starting tetrahedron's height < 1e-10 of the extent), or
//    spans less than 10^4 times the distances' rounding (3ε·Σ max|x_i|: a cluster a few ulps
//    across; every threshold below is also at least 100 times that rounding);
//  - a facet is a sliver (the sine of its smallest angle < 1e-7), whose unit normal would carry
//    a rounding error above ≈ 1e-9 rad;
//  - the facets a point sees do not form a disk (its horizon is not one simple cycle);
//  - an edge is not convex by at least 1e-12 of the extent (reflex, or flat: coplanar facets,
//    which would make points inside a face or on an edge vertices), checked on every facet as it
//    is made, or the finished surface fails Euler's formula (V − E + F = 2).
// A point within `tolerance` (3ε·Σ max|x_i|, Lloyd's QuickHull3D) of a facet's plane counts as
// inside it, so a point left out lies at most that far, plus the normals' rounding (≈ 1e-9 of its
// distance from the facet, by the sliver bound), outside the hull; the volume it misses is below
// 1e-12 relative on these inputs. Otherwise the polytope is Qhull's, vertex for vertex
// (tests/model/quickhull_test.cpp compares them).
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

namespace foldhand::model::inline geometry {

struct HullFacet {
  std::array<int, 3> vertices;  // indices into the input, counter-clockwise seen from outside
  Eigen::Vector3d normal;       // outward, unit
  double offset;                // normal·x = offset on the facet's plane
};

struct HullMesh {
  std::vector<int> vertices;  // indices into the input, ascending
  std::vector<HullFacet> facets;
  double volume_m3 = 0;
  double area_m2 = 0;
};

// What the mesh lists: facets too, or only vertices, volume and area (what convex_hull_3d needs;
// a workspace run then allocates no facet list per hull).
enum class HullParts { kAll, kNoFacets };

// The hull of `points`, or nothing when one of the checks above fails (the caller falls back to
// Qhull, which decides flat inputs too). Fewer than 4 points give nothing.
std::optional<HullMesh> quickhull(const std::vector<Eigen::Vector3d>& points,
                                  HullParts parts = HullParts::kAll);

}  // namespace foldhand::model::inline geometry
