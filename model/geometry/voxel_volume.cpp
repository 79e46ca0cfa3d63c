#include "model/geometry/voxel_volume.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>

namespace foldhand::model::inline geometry {
namespace {

constexpr int64_t kOffset = int64_t(1) << 20;
constexpr uint64_t kMask = (uint64_t(1) << 21) - 1;

uint64_t pack(int64_t ix, int64_t iy, int64_t iz) {
  return (static_cast<uint64_t>(ix + kOffset) & kMask) << 42 |
         (static_cast<uint64_t>(iy + kOffset) & kMask) << 21 |
         (static_cast<uint64_t>(iz + kOffset) & kMask);
}

// A bitmap over the cells' bounding grid replaces the sort when the grid is at most this many
// cells (16 MB of bits) and at most 64 cells per point: O(N + cells) instead of O(N log N).
constexpr uint64_t kMaxBitmapCells = uint64_t(1) << 27;

// floor(v) for |v| < 2^52, without a libm call: truncation rounds towards zero, so one step down
// for negative non-integers. The same double as std::floor there.
inline double small_floor(double v) {
  const double t = static_cast<double>(static_cast<int64_t>(v));
  return t > v ? t - 1.0 : t;
}

// The number of set bits: the exact size of the key list read from a bitmap, reserved up front
// (grown by doubling, the list left a trail of freed chunks that later blocks' buffers did not
// fit, so the heap grew and every block paid fresh page faults).
size_t count_set_bits(const std::vector<uint64_t>& bits) {
  size_t n = 0;
  for (const uint64_t w : bits) n += static_cast<size_t>(__builtin_popcountll(w));
  return n;
}

// GCC's vector types (four doubles, four 32-bit integers): one AVX2 register, or two SSE2
// ones in the default clones below.
typedef double Double4 __attribute__((vector_size(32)));
typedef int64_t Mask4 __attribute__((vector_size(32)));
typedef int32_t Int4 __attribute__((vector_size(16)));

// Minimum and maximum of each coordinate of n xyz triples, and whether any is NaN (the min/max
// skip NaN). Four points are twelve doubles, three vectors whose lanes hold coordinates
// (k mod 3) for k = 4·vector + lane: the bounds are taken lane-wise and sorted out at the end.
__attribute__((target_clones("avx2", "default"))) void coordinate_bounds(const double* xyz,
                                                                         size_t n, double lo[3],
                                                                         double hi[3], bool* nan) {
  Double4 vlo[3], vhi[3];
  Mask4 bad = Mask4{};
  for (int v = 0; v < 3; ++v) vlo[v] = Double4{} + INFINITY, vhi[v] = Double4{} - INFINITY;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    for (int v = 0; v < 3; ++v) {
      Double4 c;
      std::memcpy(&c, xyz + 3 * i + 4 * v, sizeof c);
      bad |= c != c;
      vlo[v] = c < vlo[v] ? c : vlo[v];
      vhi[v] = c > vhi[v] ? c : vhi[v];
    }
  }
  for (int a = 0; a < 3; ++a) lo[a] = INFINITY, hi[a] = -INFINITY;
  bool any = false;
  for (int v = 0; v < 3; ++v)
    for (int l = 0; l < 4; ++l) {
      const int a = (4 * v + l) % 3;
      lo[a] = std::min(lo[a], vlo[v][l]);
      hi[a] = std::max(hi[a], vhi[v][l]);
      any = any || bad[l] != 0;
    }
  for (; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      const double c = xyz[3 * i + static_cast<size_t>(a)];
      any = any || c != c;
      lo[a] = std::min(lo[a], c);
      hi[a] = std::max(hi[a], c);
    }
  *nan = any;
}

// floor(v) of four values in (−2^31, 2^31), as 32-bit integers: truncation, one less where that
// rounded up (the same cells as small_floor).
inline Int4 floor4(Double4 v) {
  const Int4 t = __builtin_convertvector(v, Int4);
  const Mask4 up = __builtin_convertvector(t, Double4) > v;
  return t + __builtin_convertvector(up, Int4);  // true is −1
}

// Sets the bit of every point's cell, index ((ix − x0)·ny + iy − y0)·nz + iz − z0 (all cells
// inside the grid: pass 1 bounded them). The indices four points at a time, the bits one by one.
__attribute__((target_clones("avx2", "default"))) void set_cell_bits(const double* xyz, size_t n,
                                                                     double inv, int32_t x0,
                                                                     int32_t y0, int32_t z0,
                                                                     int32_t ny, int32_t nz,
                                                                     uint64_t* bits) {
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const double* p = xyz + 3 * i;
    const Double4 x = {p[0], p[3], p[6], p[9]}, y = {p[1], p[4], p[7], p[10]},
                  z = {p[2], p[5], p[8], p[11]};
    const Int4 ix = floor4(x * inv) - x0, iy = floor4(y * inv) - y0, iz = floor4(z * inv) - z0;
    const Int4 idx = (ix * ny + iy) * nz + iz;
    for (int l = 0; l < 4; ++l) {
      const auto k = static_cast<uint32_t>(idx[l]);
      bits[k >> 6] |= uint64_t(1) << (k & 63);
    }
  }
  for (; i < n; ++i) {
    const double* p = xyz + 3 * i;
    const auto ix = static_cast<int64_t>(small_floor(p[0] * inv)) - x0;
    const auto iy = static_cast<int64_t>(small_floor(p[1] * inv)) - y0;
    const auto iz = static_cast<int64_t>(small_floor(p[2] * inv)) - z0;
    const auto k = static_cast<uint64_t>((ix * ny + iy) * nz + iz);
    bits[k >> 6] |= uint64_t(1) << (k & 63);
  }
}

// Calls f(i) for every set bit i of the bitmap, in increasing order.
template <typename F>
void for_each_set_bit(const std::vector<uint64_t>& bits, F f) {
  for (size_t w = 0; w < bits.size(); ++w) {
    uint64_t word = bits[w];
    while (word != 0) {
      f(w * 64 + static_cast<uint64_t>(__builtin_ctzll(word)));
      word &= word - 1;
    }
  }
}

}  // namespace

std::vector<uint64_t> voxel_keys_by_sort(const std::vector<Eigen::Vector3d>& points, double h) {
  std::vector<uint64_t> keys;
  keys.reserve(points.size());
  const double inv = 1.0 / h;
  for (const auto& p : points) {
    keys.push_back(pack(static_cast<int64_t>(std::floor(p.x() * inv)),
                        static_cast<int64_t>(std::floor(p.y() * inv)),
                        static_cast<int64_t>(std::floor(p.z() * inv))));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

std::vector<uint64_t> voxel_keys(const std::vector<Eigen::Vector3d>& points, double h) {
  if (points.empty()) return {};
  const double inv = 1.0 / h;
  // Pass 1: the bounding grid of the cells floor(x/h). x ↦ floor(x·inv) is monotone (inv > 0),
  // so the grid's corners are the cells of the coordinates' minima and maxima.
  double lo[3], hi[3];
  bool nan = false;
  coordinate_bounds(points.front().data(), points.size(), lo, hi, &nan);
  bool finite = !nan;
  for (int a = 0; a < 3; ++a) {
    const double vlo = lo[a] * inv, vhi = hi[a] * inv;
    // Strictly inside ±(2^20 − 1) (NaN is not), so small_floor below is exact.
    finite = finite && std::fabs(vlo) < static_cast<double>(kOffset - 1) &&
             std::fabs(vhi) < static_cast<double>(kOffset - 1);
    lo[a] = finite ? small_floor(vlo) : 0.0;
    hi[a] = finite ? small_floor(vhi) : 0.0;
  }
  // Outside ±2^20 cells the 21-bit keys wrap (and NaN has no cell): the sort path keeps that
  // behaviour exactly.
  if (!finite) return voxel_keys_by_sort(points, h);
  const auto x0 = static_cast<int64_t>(lo[0]), y0 = static_cast<int64_t>(lo[1]),
             z0 = static_cast<int64_t>(lo[2]);
  const auto nx = static_cast<uint64_t>(static_cast<int64_t>(hi[0]) - x0 + 1);
  const auto ny = static_cast<uint64_t>(static_cast<int64_t>(hi[1]) - y0 + 1);
  const auto nz = static_cast<uint64_t>(static_cast<int64_t>(hi[2]) - z0 + 1);
  const double grid = static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz);
  if (grid > static_cast<double>(kMaxBitmapCells) ||
      grid > 64.0 * static_cast<double>(points.size()))
    return voxel_keys_by_sort(points, h);
  // Linear index ((x·ny + y)·nz + z) orders cells as the keys do (x, then y, then z, offsets
  // positive), so reading the bitmap in order gives the sorted, de-duplicated keys. The grid is
  // at most 2^27 cells, so every index fits in 32 bits.
  std::vector<uint64_t> bits((nx * ny * nz + 63) / 64, 0);
  set_cell_bits(points.front().data(), points.size(), inv, static_cast<int32_t>(x0),
                static_cast<int32_t>(y0), static_cast<int32_t>(z0), static_cast<int32_t>(ny),
                static_cast<int32_t>(nz), bits.data());
  // Set cells come in runs along z: the divisions that split an index into (x, y) are done once a
  // row (nz cells), not once a cell.
  std::vector<uint64_t> keys;
  keys.reserve(count_set_bits(bits));
  uint64_t row_start = 0, row_end = 0;
  int64_t kx = 0, ky = 0;
  for_each_set_bit(bits, [&](uint64_t idx) {
    if (idx >= row_end) {
      const uint64_t xy = idx / nz;
      row_start = xy * nz;
      row_end = row_start + nz;
      kx = x0 + static_cast<int64_t>(xy / ny);
      ky = y0 + static_cast<int64_t>(xy % ny);
    }
    keys.push_back(pack(kx, ky, z0 + static_cast<int64_t>(idx - row_start)));
  });
  return keys;
}

namespace {

// The sets merged in turn into two buffers of the total size: no allocation (and no fresh pages)
// per set.
std::vector<uint64_t> merge_sets(const std::vector<const std::vector<uint64_t>*>& sets) {
  size_t total = 0;
  for (const std::vector<uint64_t>* s : sets) total += s->size();
  std::vector<uint64_t> out, merged;
  out.reserve(total);
  merged.reserve(total);
  for (const std::vector<uint64_t>* s : sets) {
    merged.clear();
    std::set_union(out.begin(), out.end(), s->begin(), s->end(), std::back_inserter(merged));
    out.swap(merged);
  }
  return out;
}

std::vector<const std::vector<uint64_t>*> pointers(const std::vector<std::vector<uint64_t>>& sets) {
  std::vector<const std::vector<uint64_t>*> out;
  out.reserve(sets.size());
  for (const auto& s : sets) out.push_back(&s);
  return out;
}

}  // namespace

std::vector<uint64_t> voxel_union_by_merge(const std::vector<std::vector<uint64_t>>& sets) {
  return merge_sets(pointers(sets));
}

namespace {

// The union's bitmap over the bounding grid of the keys' three 21-bit fields (read back from the
// keys themselves, so wrapped keys of the sort path take part as they are): false when the grid
// is too large or too sparse for one (then the sets are merged instead).
struct UnionGrid {
  uint64_t lo[3] = {kMask, kMask, kMask};
  uint64_t ny = 0, nz = 0;
  std::vector<uint64_t> bits;
};

bool union_bitmap(const std::vector<const std::vector<uint64_t>*>& sets, UnionGrid& g) {
  uint64_t hi[3] = {0, 0, 0};
  size_t total = 0;
  for (const std::vector<uint64_t>* s : sets) {
    total += s->size();
    for (const uint64_t k : *s) {
      const uint64_t f[3] = {k >> 42, (k >> 21) & kMask, k & kMask};
      for (int a = 0; a < 3; ++a) g.lo[a] = std::min(g.lo[a], f[a]), hi[a] = std::max(hi[a], f[a]);
    }
  }
  if (total == 0) return true;
  const uint64_t nx = hi[0] - g.lo[0] + 1;
  g.ny = hi[1] - g.lo[1] + 1;
  g.nz = hi[2] - g.lo[2] + 1;
  const double grid =
      static_cast<double>(nx) * static_cast<double>(g.ny) * static_cast<double>(g.nz);
  if (grid > static_cast<double>(kMaxBitmapCells) || grid > 64.0 * static_cast<double>(total))
    return false;
  g.bits.assign((nx * g.ny * g.nz + 63) / 64, 0);
  for (const std::vector<uint64_t>* s : sets)
    for (const uint64_t k : *s) {
      const uint64_t idx = (((k >> 42) - g.lo[0]) * g.ny + (((k >> 21) & kMask) - g.lo[1])) * g.nz +
                           ((k & kMask) - g.lo[2]);
      g.bits[idx >> 6] |= uint64_t(1) << (idx & 63);
    }
  return true;
}

}  // namespace

std::vector<uint64_t> voxel_union(const std::vector<std::vector<uint64_t>>& sets) {
  // A bitmap over the keys' bounding grid, read in order, is the sorted union: O(keys + cells)
  // instead of a merge per set.
  UnionGrid g;
  const std::vector<const std::vector<uint64_t>*> p = pointers(sets);
  if (!union_bitmap(p, g)) return merge_sets(p);
  std::vector<uint64_t> keys;
  keys.reserve(count_set_bits(g.bits));
  for_each_set_bit(g.bits, [&](uint64_t idx) {
    const uint64_t z = idx % g.nz, xy = idx / g.nz;
    keys.push_back((g.lo[0] + xy / g.ny) << 42 | (g.lo[1] + xy % g.ny) << 21 | (g.lo[2] + z));
  });
  return keys;
}

size_t voxel_union_size(const std::vector<const std::vector<uint64_t>*>& sets) {
  UnionGrid g;
  return union_bitmap(sets, g) ? count_set_bits(g.bits) : merge_sets(sets).size();
}

size_t voxel_union_size(const std::vector<std::vector<uint64_t>>& sets) {
  return voxel_union_size(pointers(sets));
}

}  // namespace foldhand::model::inline geometry
