#include "model/geometry/hull_prefilter.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "model/geometry/qhull_run.hpp"
#include "model/geometry/quickhull.hpp"
#include "model/geometry/star_interior.hpp"

namespace foldhand::model::inline geometry {
namespace {

// Directions d and −d share one dot product: 13 + 12 axes, 50 extremes at most.
std::vector<Eigen::Vector3d> directions() {
  std::vector<Eigen::Vector3d> out;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        const Eigen::Vector3d v(a, b, c);
        // One of each ± pair: the first non-zero component positive.
        const double lead = a != 0 ? a : (b != 0 ? b : c);
        if (lead > 0) out.push_back(v.normalized());
      }
  for (int s1 : {-1, 1})
    for (int s2 : {-1, 1}) {
      out.push_back(Eigen::Vector3d(2, s1, s2).normalized());
      out.push_back(Eigen::Vector3d(s1, 2, s2).normalized());
      out.push_back(Eigen::Vector3d(s1, s2, 2).normalized());
    }
  return out;
}

// GCC's vector types: four doubles (one AVX2 register, two SSE2 ones) and their comparison masks.
typedef double Double4 __attribute__((vector_size(32)));
typedef int64_t Mask4 __attribute__((vector_size(32)));

struct Plane {
  Eigen::Vector3d normal;  // outward, unit
  double offset;           // normal·x + offset = 0 on the plane, < 0 inside
};

// Facet planes of the hull of `pts` (this project's Quickhull, or Qhull where that refuses);
// empty when the hull is flat.
std::vector<Plane> hull_planes(const std::vector<Eigen::Vector3d>& pts) {
  std::vector<Plane> planes;
  if (const std::optional<HullMesh> mesh = quickhull(pts)) {
    for (const HullFacet& f : mesh->facets) planes.push_back({f.normal, -f.offset});
    return planes;
  }
  QhullRun run(pts, "qhull Qt");
  if (!run.ok()) return planes;
  qhT* qh = run.qh();
  facetT* facet;
  FORALLfacets {
    planes.push_back(
        {Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2]), facet->offset});
  }
  return planes;
}

// outside[i] = 1 unless point i is below every plane. AVX2 where the CPU has it (the same
// products, sums and max without FMA contraction, so the same bits as the default clone): the
// all-planes test is ≈ 15 % of a workspace run on SSE2.
__attribute__((target_clones("avx2", "default"))) void mark_outside(
    const double* xyz, size_t n, const double* nx, const double* ny, const double* nz,
    const double* off, size_t np, unsigned char* outside) {
  // Points in blocks of 64, planes outer, points inner: an element-wise max the compiler
  // vectorises (a max reduction over planes it does not, without -ffast-math).
  constexpr size_t kB = 64;
  alignas(64) double x[kB], y[kB], z[kB], w[kB];
  for (size_t b = 0; b < n; b += kB) {
    const size_t m = std::min(kB, n - b);
    for (size_t i = 0; i < kB; ++i) {
      const size_t j = b + std::min(i, m - 1);  // pad with the last point
      x[i] = xyz[3 * j];
      y[i] = xyz[3 * j + 1];
      z[i] = xyz[3 * j + 2];
      w[i] = -INFINITY;
    }
    for (size_t f = 0; f < np; ++f) {
      const double a = nx[f], c = ny[f], d = nz[f], o = off[f];
      for (size_t i = 0; i < kB; ++i) {
        const double v = a * x[i] + c * y[i] + d * z[i] + o;
        w[i] = w[i] > v ? w[i] : v;
      }
    }
    for (size_t i = 0; i < m; ++i) outside[b + i] = w[i] >= 0 ? 1 : 0;
  }
}

// About every mean-th index below n, in increasing order, with irregular steps (mean/2 + 1 to
// mean/2 + mean, from a fixed hash of the index): a subsample of any input order. A fixed stride
// lines up with the structure of some orders and then samples one slice: the workspace's Sobol'
// points put every 2^k-th sample in one 2^−k slice of a joint's range (a stride of 8 kept 66–92 %
// of a block), and table1's candidate sets come in groups of 7 (a stride of 7 kept 14 321 of
// 14 336 points). Deterministic: it depends on n only.
std::vector<size_t> scattered_indices(size_t n, size_t mean) {
  std::vector<size_t> out;
  out.reserve(n / mean + 1);
  for (size_t i = 0; i < n;) {
    out.push_back(i);
    uint64_t h = (static_cast<uint64_t>(i) + 1) * 0x9e3779b97f4a7c15ull;
    h ^= h >> 29;
    i += mean / 2 + 1 + static_cast<size_t>(h % mean);
  }
  return out;
}

// For each direction k, the first of the points pick[0], pick[1], … (ascending) with the largest
// and the smallest dot product (d_x·x + d_y·y + d_z·z, the sums in Eigen's order, no FMA), and
// those products: what a loop over the points in order finds. Four points at a time, each lane
// keeping its own first extreme; the lanes are then reduced by value, ties to the smaller index
// (the first), and the last few points go one by one. AVX2 clone where the CPU has it.
__attribute__((target_clones("avx2", "default"))) void extremes_along(
    const double* xyz, size_t n, const size_t* pick, size_t count, const double* dx,
    const double* dy, const double* dz, size_t nd, double* hi, double* lo, size_t* ihi,
    size_t* ilo) {
  constexpr size_t kMaxDirections = 32;
  Double4 vhi[kMaxDirections], vlo[kMaxDirections], jhi[kMaxDirections], jlo[kMaxDirections];
  for (size_t k = 0; k < nd; ++k) {
    vhi[k] = Double4{} - INFINITY;
    vlo[k] = Double4{} + INFINITY;
    jhi[k] = jlo[k] = Double4{};
  }
  size_t j = 0;
  for (; j + 4 <= count; j += 4) {
    Double4 x, y, z, at;
    for (int l = 0; l < 4; ++l) {
      const size_t i = pick[j + static_cast<size_t>(l)];
      x[l] = xyz[3 * i];
      y[l] = xyz[3 * i + 1];
      z[l] = xyz[3 * i + 2];
      at[l] = static_cast<double>(i);
    }
    for (size_t k = 0; k < nd; ++k) {
      const Double4 v = dx[k] * x + dy[k] * y + dz[k] * z;
      const Mask4 up = v > vhi[k], down = v < vlo[k];
      vhi[k] = up ? v : vhi[k];
      jhi[k] = up ? at : jhi[k];
      vlo[k] = down ? v : vlo[k];
      jlo[k] = down ? at : jlo[k];
    }
  }
  for (size_t k = 0; k < nd; ++k) {
    hi[k] = -INFINITY, lo[k] = INFINITY, ihi[k] = ilo[k] = 0;
    double bhi = static_cast<double>(n), blo = static_cast<double>(n);  // no lane chosen yet
    for (int l = 0; l < 4 && j > 0; ++l) {
      if (vhi[k][l] > hi[k] || (vhi[k][l] == hi[k] && jhi[k][l] < bhi))
        hi[k] = vhi[k][l], bhi = jhi[k][l];
      if (vlo[k][l] < lo[k] || (vlo[k][l] == lo[k] && jlo[k][l] < blo))
        lo[k] = vlo[k][l], blo = jlo[k][l];
    }
    if (bhi < static_cast<double>(n)) ihi[k] = static_cast<size_t>(bhi);
    if (blo < static_cast<double>(n)) ilo[k] = static_cast<size_t>(blo);
  }
  for (; j < count; ++j) {
    const size_t i = pick[j];
    const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    for (size_t k = 0; k < nd; ++k) {
      const double v = dx[k] * x + dy[k] * y + dz[k] * z;
      if (v > hi[k]) hi[k] = v, ihi[k] = i;
      if (v < lo[k]) lo[k] = v, ilo[k] = i;
    }
  }
}

// `outside`: flags of the points not strictly inside the hull P0 of the extremes of about every
// 7th point along the 50 directions; left empty when P0 is flat (nothing can be dropped).
void outside_coarse_hull(const std::vector<Eigen::Vector3d>& points,
                         std::vector<unsigned char>& outside) {
  outside.clear();
  static const std::vector<Eigen::Vector3d> dirs = directions();
  const size_t nd = dirs.size();
  std::vector<double> hi(nd, -INFINITY), lo(nd, INFINITY);
  std::vector<size_t> ihi(nd, 0), ilo(nd, 0);
  // Extremes of about every 7th point (scattered_indices): any subset's hull lies inside the
  // hull of all (the argument of the header needs no true extremes), and a 7th of them keep P0
  // nearly as large for a 7th of the cost.
  const std::vector<size_t> pick = scattered_indices(points.size(), 7);
  static const std::array<std::vector<double>, 3> d = [] {  // dirs by coordinate
    std::array<std::vector<double>, 3> c;
    for (const Eigen::Vector3d& v : dirs)
      for (int a = 0; a < 3; ++a) c[static_cast<size_t>(a)].push_back(v[a]);
    return c;
  }();
  extremes_along(points.front().data(), points.size(), pick.data(), pick.size(), d[0].data(),
                 d[1].data(), d[2].data(), nd, hi.data(), lo.data(), ihi.data(), ilo.data());
  std::vector<size_t> idx(ihi);
  idx.insert(idx.end(), ilo.begin(), ilo.end());
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  if (idx.size() < 4) return;
  std::vector<Eigen::Vector3d> ext;
  for (size_t i : idx) ext.push_back(points[i]);
  const std::vector<Plane> planes = hull_planes(ext);
  if (planes.size() < 4) return;
  // Margin: 1e-9 of the extent, ~1e6 times the planes' rounding (a few ulps of the extent).
  double extent = 0;
  for (size_t k = 0; k < nd; ++k) extent = std::max(extent, hi[k] - lo[k]);
  const double margin = 1e-9 * extent;
  // Structure of arrays so the all-planes test (no early exit for interior points) vectorises.
  const size_t np = planes.size();
  std::vector<double> nx(np), ny(np), nz(np), off(np);
  for (size_t f = 0; f < np; ++f) {
    nx[f] = planes[f].normal.x();
    ny[f] = planes[f].normal.y();
    nz[f] = planes[f].normal.z();
    off[f] = planes[f].offset + margin;
  }
  outside.resize(points.size());
  mark_outside(points.front().data(), points.size(), nx.data(), ny.data(), nz.data(), off.data(),
               np, outside.data());
  // P0's vertices lie on its facets (worst ≈ +margin), so they are flagged: P0 ⊂ hull(flagged).
}

bool lexicographic_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// Large blocks, second stage: the flagged points certified inside P1 = hull(about every 15th
// point) are unflagged (star_interior.hpp), and P1's vertices, points of the block, are flagged
// (the first stage may have dropped some). Then P0's vertices are flagged or inside P1, so P0 and
// P1 both lie inside the hull of the flagged points, and so does every point either stage dropped.
void candidates(const std::vector<Eigen::Vector3d>& points, bool second,
                std::vector<Eigen::Vector3d>& out, std::vector<unsigned char>& keep);

void drop_inside_subsample_hull(const std::vector<Eigen::Vector3d>& points,
                                std::vector<unsigned char>& keep) {
  const std::vector<size_t> pick = scattered_indices(points.size(), 15);
  std::vector<Eigen::Vector3d> sub;
  sub.reserve(pick.size());
  for (const size_t i : pick) sub.push_back(points[i]);
  // The subsample's own flags: the caller's are in use.
  std::vector<Eigen::Vector3d> sub_kept;
  std::vector<unsigned char> sub_keep;
  candidates(sub, true, sub_kept, sub_keep);
  const StarInterior star(sub_kept);
  if (star.empty()) return;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i] && star.certified_interior(points[i])) keep[i] = 0;
  std::vector<Eigen::Vector3d> verts = star.vertices();
  std::sort(verts.begin(), verts.end(), lexicographic_less);
  for (const size_t i : pick)
    if (!keep[i] && std::binary_search(verts.begin(), verts.end(), points[i], lexicographic_less))
      keep[i] = 1;
}

// From this many points on, the second stage pays: it costs ≈ 40 ns a first-stage survivor and
// the hull of a 15th of the points, and saves the hull's cost of each point it drops. With Qhull
// (≈ 1 µs a point) that was from 2^16 on; with this project's Quickhull (≈ 0.1 µs a point) it is
// from between 2^18 and 2^20. bench_model block_hull (index fingertips, Sobol' postures, first
// stage alone / both, then quickhull.hpp, means of 3, same run): 2^16 points 5.31 / 5.97 ms
// (14 634 / 5 719 candidates), 2^18 20.8 / 20.1 ms (58 274 / 14 060); at 2^20 the second stage
// leaves 30 482 candidates of the first's 226 488, 77.7 / 59.5 ms.
constexpr size_t kStarMinPoints = size_t(1) << 19;

}  // namespace

namespace {

void candidates(const std::vector<Eigen::Vector3d>& points, bool second,
                std::vector<Eigen::Vector3d>& out, std::vector<unsigned char>& keep) {
  if (points.size() >= 256) outside_coarse_hull(points, keep);
  if (points.size() < 256 || keep.empty()) {
    out.assign(points.begin(), points.end());
    return;
  }
  if (second && points.size() >= kStarMinPoints) drop_inside_subsample_hull(points, keep);
  // Compacted without a branch: every point is written at the cursor, which moves on only for a
  // kept one (the flags are unpredictable: a branch per point mispredicted a fifth of the time).
  // The output is sized to the kept count (plus the one slot the last writes may use): a
  // returned vector with the input's capacity held memory that later allocations touched fresh
  // (table1: 6 500 -> 14 600 page faults).
  size_t kept = 0;
  for (const unsigned char f : keep) kept += f;
  out.resize(kept + 1);
  const unsigned char* k = keep.data();
  const Eigen::Vector3d* in = points.data();
  Eigen::Vector3d* o = out.data();
  size_t m = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    o[m] = in[i];
    m += k[i];
  }
  out.resize(m);
}

}  // namespace

void hull_candidates(const std::vector<Eigen::Vector3d>& points,
                     std::vector<Eigen::Vector3d>& out) {
  // The flags, a scratch array kept per thread (a block's worth of bytes each call).
  thread_local std::vector<unsigned char> keep;
  candidates(points, true, out, keep);
}

std::vector<Eigen::Vector3d> hull_candidates(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  hull_candidates(points, out);
  return out;
}

std::vector<Eigen::Vector3d> coarse_hull_candidates(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  std::vector<unsigned char> keep;
  candidates(points, false, out, keep);
  return out;
}

}  // namespace foldhand::model::inline geometry
