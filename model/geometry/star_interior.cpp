#include "model/geometry/star_interior.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "model/geometry/qhull_run.hpp"
#include "model/geometry/quickhull.hpp"

namespace foldhand::model::inline geometry {
namespace {

// The plane margin, relative to P's reach. A unit normal of a triangle whose smallest angle has a
// sine ≥ kMinSine is off by a few ε/kMinSine ≈ 1e-10 rad, which moves n·p − offset by less than
// 1e-10 of |p − v| ≤ 3·reach: a tenth of the margin.
constexpr double kMarginRel = 1e-9;
constexpr double kMinSine = 1e-5;
// Facet projections are widened by this on the cube faces ([−1, 1]²), far above the rounding of
// the projected directions (a few ε), so a point near a cell's edge finds its facet either side.
constexpr double kWiden = 1e-9;

struct TriangulatedHull {
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  std::vector<std::pair<Eigen::Vector3d, double>> planes;  // outward unit normal n, offset o:
                                                           // n·x + o = 0 on the plane
  std::vector<Eigen::Vector3d> vertices;
};

// The triangulated hull of `points`: this project's Quickhull, or Qhull ("Qt": every facet a
// triangle) where that refuses; empty when flat.
TriangulatedHull triangulated_hull(const std::vector<Eigen::Vector3d>& points) {
  TriangulatedHull out;
  if (points.size() < 4) return out;
  if (const std::optional<HullMesh> mesh = quickhull(points)) {
    for (const HullFacet& f : mesh->facets) {
      out.triangles.push_back({points[static_cast<size_t>(f.vertices[0])],
                               points[static_cast<size_t>(f.vertices[1])],
                               points[static_cast<size_t>(f.vertices[2])]});
      out.planes.emplace_back(f.normal, -f.offset);  // Qhull's sign: n·x + offset = 0
    }
    for (int i : mesh->vertices) out.vertices.push_back(points[static_cast<size_t>(i)]);
    return out;
  }
  QhullRun run(points, "qhull Qt");
  if (!run.ok()) return out;
  qhT* qh = run.qh();
  facetT* facet;
  vertexT* vertex;
  vertexT** vertexp;
  FORALLfacets {
    std::array<Eigen::Vector3d, 3> t;
    int k = 0;
    FOREACHvertex_(facet->vertices) {
      if (k < 3) t[static_cast<size_t>(k)] = Eigen::Map<const Eigen::Vector3d>(vertex->point);
      ++k;
    }
    if (k != 3) return {};  // "Qt" makes every facet simplicial; anything else is not used
    out.triangles.push_back(t);
    out.planes.emplace_back(Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2]),
                            facet->offset);
  }
  FORALLvertices {
    out.vertices.emplace_back(Eigen::Map<const Eigen::Vector3d>(vertex->point));
  }
  return out;
}

// Face f's depth w of d (> 0 in front of the face) and its two in-face coordinates, so that the
// projection of d onto the face's plane is (u, v) / w.
struct FaceCoords {
  double w, u, v;
};
FaceCoords face_coords(const Eigen::Vector3d& d, int f) {
  const int axis = f / 2;
  return {(f % 2 == 0 ? 1.0 : -1.0) * d[axis], d[axis == 0 ? 1 : 0], d[axis == 2 ? 1 : 2]};
}

// Clamped in double first: a box may reach ±∞, and converting ∞ to int is undefined.
int grid_index(double u, int grid) {
  const double x = std::floor((u + 1.0) * 0.5 * grid);
  return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(grid - 1)));
}

// The box [u0, u1] × [v0, v1] on face f that holds the projection of every direction of the cone
// spanned by dirs with w > 0; false when no direction of the cone is in front of the face. The
// cone ∩ {w > 0} is spanned by the directions in front and, for each edge that crosses w = 0, the
// direction x where it does; x projects to infinity along (x_u, x_v), so the box extends to the
// face's border on that side.
bool cone_box(const std::array<Eigen::Vector3d, 3>& dirs, int f, double box[4]) {
  std::array<FaceCoords, 3> fc{face_coords(dirs[0], f), face_coords(dirs[1], f),
                               face_coords(dirs[2], f)};
  double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    const FaceCoords& a = fc[static_cast<size_t>(i)];
    if (a.w > 0) {
      any = true;
      u0 = std::min(u0, a.u / a.w), u1 = std::max(u1, a.u / a.w);
      v0 = std::min(v0, a.v / a.w), v1 = std::max(v1, a.v / a.w);
    }
    for (int j = 0; j < 3; ++j) {
      const FaceCoords& b = fc[static_cast<size_t>(j)];
      if (j == i || !(a.w > 0) || b.w > 0) continue;
      const double t = a.w / (a.w - b.w);  // x = a + t·(b − a) has w = 0
      const double xu = a.u + t * (b.u - a.u), xv = a.v + t * (b.v - a.v);
      const double tiny = 1e-9 * (std::fabs(xu) + std::fabs(xv));
      if (xu > -tiny) u1 = INFINITY;
      if (xu < tiny) u0 = -INFINITY;
      if (xv > -tiny) v1 = INFINITY;
      if (xv < tiny) v0 = -INFINITY;
    }
  }
  box[0] = u0 - kWiden, box[1] = u1 + kWiden, box[2] = v0 - kWiden, box[3] = v1 + kWiden;
  // A box beside the face's square: the cone passes the face's plane outside the face.
  return any && box[0] <= 1 && box[1] >= -1 && box[2] <= 1 && box[3] >= -1;
}

}  // namespace

StarInterior::StarInterior(const std::vector<Eigen::Vector3d>& points) {
  TriangulatedHull hull = triangulated_hull(points);
  if (hull.triangles.size() < 4) return;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) c += v;
  c /= static_cast<double>(hull.vertices.size());
  double reach = 0;
  for (const auto& v : hull.vertices) reach = std::max(reach, (v - c).norm());
  // c (as rounded) must be strictly inside: below every facet plane by far more than rounding.
  for (const auto& [n, off] : hull.planes)
    if (!(n.dot(c) + off < -kMarginRel * reach)) return;
  // Cells are laid out on the directions of T·(p − c), T = Cov(vertices)^(−1/2): an elongated
  // hull seen from c looks round, so each cell lists a few facets. T maps cones to cones, so the
  // listing stays complete; the planes are tested on p itself.
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : hull.vertices) cov += (v - c) * (v - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0)) return;
  const Eigen::Matrix3d T = eig.operatorInverseSqrt();

  const int n_tri = static_cast<int>(hull.triangles.size());
  const int grid = std::clamp(static_cast<int>(std::lround(std::sqrt(n_tri / 1.0))), 2, 64);
  std::vector<std::pair<uint32_t, uint32_t>> listing;  // (cell, plane)
  std::vector<uint8_t> unsafe(static_cast<size_t>(6 * grid * grid), 0);
  std::vector<Plane> planes;
  for (const auto& t : hull.triangles) {
    Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
    const double longest = std::max(
        {(t[1] - t[0]).squaredNorm(), (t[2] - t[0]).squaredNorm(), (t[2] - t[1]).squaredNorm()});
    // |n| = 2·area ≥ sin(smallest angle)·(longest edge)² / ... : a sine below kMinSine or a
    // normal that does not face away from c makes the facet's cells unsafe.
    bool thin = !(n.norm() > kMinSine * longest);
    double w = 0;
    if (!thin) {
      n.normalize();
      w = n.dot(t[0]);
      if (n.dot(c) > w) n = -n, w = -w;
      thin = !(n.dot(c) - w < -kMarginRel * reach);
    }
    const auto k = static_cast<uint32_t>(planes.size());
    if (!thin) planes.push_back({n, w});
    const std::array<Eigen::Vector3d, 3> dirs{T * (t[0] - c), T * (t[1] - c), T * (t[2] - c)};
    for (int f = 0; f < 6; ++f) {
      double box[4];
      if (!cone_box(dirs, f, box)) continue;
      for (int iu = grid_index(box[0], grid); iu <= grid_index(box[1], grid); ++iu)
        for (int iv = grid_index(box[2], grid); iv <= grid_index(box[3], grid); ++iv) {
          const auto cell = static_cast<uint32_t>((f * grid + iu) * grid + iv);
          if (thin)
            unsafe[cell] = 1;
          else
            listing.emplace_back(cell, k);
        }
    }
  }
  // kSlots plane indices per cell, padded with a plane that is never the worst (normal 0, offset
  // +∞). A cell that lists more keeps them all in a second list; one that lists none is unsafe
  // (a complete listing lists ≥ 1). Each (cell, plane) pair arises once: one box per face.
  const auto pad = static_cast<uint32_t>(planes.size());
  planes.push_back({Eigen::Vector3d::Zero(), INFINITY});
  const size_t cells = unsafe.size();
  std::vector<uint32_t> slots(cells * kSlots, pad), count(cells, 0), start(cells + 1, 0);
  for (const auto& [cell, k] : listing) {
    if (count[cell] < kSlots) slots[cell * kSlots + count[cell]] = k;
    ++count[cell];
  }
  std::vector<uint8_t> kind(cells, kSlotted);
  for (size_t i = 0; i < cells; ++i) {
    if (count[i] > kSlots) kind[i] = kLong;
    if (count[i] == 0 || unsafe[i]) kind[i] = kUnsafe;
    start[i + 1] = start[i] + (kind[i] == kLong ? count[i] : 0);
  }
  std::vector<uint32_t> long_planes(start[cells]);
  std::vector<uint32_t> cursor(start.begin(), start.end() - 1);
  for (const auto& [cell, k] : listing)
    if (kind[cell] == kLong) long_planes[cursor[cell]++] = k;
  cell_slots_ = std::move(slots);
  cell_kind_ = std::move(kind);
  long_start_ = std::move(start);
  long_planes_ = std::move(long_planes);
  c_ = c;
  lookup_ = T;
  reach_ = reach;
  margin_ = kMarginRel * reach;
  grid_ = grid;
  planes_ = std::move(planes);
  vertices_ = std::move(hull.vertices);
}

// The cell of direction d: its face is that of its largest |component| (2·axis, + 1 if that
// component is negative), its (u, v) those of face_coords, divided by w, then grid_index; written
// with selects instead of branches and indexed loads (the face is unpredictable point to point).
int StarInterior::cell_of(const Eigen::Vector3d& d) const {
  const Eigen::Vector3d e = lookup_ * d;
  const double ax = std::fabs(e.x()), ay = std::fabs(e.y()), az = std::fabs(e.z());
  const bool xbig = ax >= ay && ax >= az;
  const bool ybig = !xbig && ay >= az;
  const double w = xbig ? ax : (ybig ? ay : az);
  const double u = xbig ? e.y() : e.x();
  const double v = xbig || ybig ? e.z() : e.y();
  const double lead = xbig ? e.x() : (ybig ? e.y() : e.z());
  const int f = 2 * (xbig ? 0 : (ybig ? 1 : 2)) + (lead < 0 ? 1 : 0);
  const double inv = 1.0 / w, half = 0.5 * grid_, top = grid_ - 1;
  const int iu = static_cast<int>(std::clamp(std::floor((u * inv + 1.0) * half), 0.0, top));
  const int iv = static_cast<int>(std::clamp(std::floor((v * inv + 1.0) * half), 0.0, top));
  return (f * grid_ + iu) * grid_ + iv;
}

bool StarInterior::certified_interior(const Eigen::Vector3d& p) const {
  if (cell_kind_.empty()) return false;
  const Eigen::Vector3d d = p - c_;
  const double dmax = d.cwiseAbs().maxCoeff();
  if (!(dmax <= reach_)) return false;  // outside the ball around c that holds P (or NaN)
  if (dmax == 0) return true;           // c itself, checked inside every facet plane
  const auto cell = static_cast<size_t>(cell_of(d));
  const uint8_t kind = cell_kind_[cell];
  if (kind == kUnsafe) return false;
  // The largest n·p − offset over the cell's planes: in the common case a fixed count without
  // branches (the outcomes are unpredictable; the padding plane gives −∞).
  const uint32_t* slot = &cell_slots_[cell * kSlots];
  size_t n = kSlots;
  if (kind == kLong) {
    slot = &long_planes_[long_start_[cell]];
    n = long_start_[cell + 1] - long_start_[cell];
  }
  double worst = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    const Plane& pl = planes_[slot[i]];
    const double h = pl.normal.dot(p) - pl.offset;
    worst = worst > h ? worst : h;
  }
  return worst < -margin_;
}

}  // namespace foldhand::model::inline geometry
