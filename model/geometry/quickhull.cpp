#include "model/geometry/quickhull.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace foldhand::model::inline geometry {
namespace {

constexpr double kMinSine = 1e-7;       // slivers refused (quickhull.hpp)
constexpr double kFlatRel = 1e-10;      // starting simplex: heights relative to the extent
constexpr double kFlatEdgeRel = 1e-12;  // every edge's least convexity, relative to the extent
// Every threshold is also at least this many times the distances' rounding (tol_), and the extent
// at least kExtentTol times it: a set a few ulps across, far from the origin, is no hull to decide
// here (found by the fuzz target `hull`).
constexpr double kRoundingFactor = 100;
constexpr double kExtentTol = 1e4;

struct Facet {
  std::array<int, 3> v{};
  std::array<int, 3> nb{};  // nb[e]: the facet across the edge v[e] → v[(e + 1) % 3]
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // outward, unit
  double off = 0;
  int head = -1;  // outside set: a list through Builder::next_
  int far = -1;   // its point furthest above the plane
  double far_d = 0;
  int mark = 0;  // the step that last tested it against its eye point
  bool visible = false;
  bool alive = true;
};

struct HorizonEdge {
  int a, b;     // the edge a → b of a visible facet
  int out, oe;  // the facet beyond it and the edge's index there (b → a)
};

struct PlaneRow {
  double nx, ny, nz, off;
};

struct WalkFrame {
  int facet, from_edge, next;  // from_edge −1 at the root; next: the edges tried so far
};

// The builder's arrays, kept per thread between hulls: a workspace run builds dozens of hulls of
// thousands of points, and fresh arrays paid their first-touch page faults every time.
struct Buffers {
  std::vector<Facet> f;
  std::vector<int> next, stamp, pending, visible, created, free;
  std::vector<HorizonEdge> horizon;
  std::vector<PlaneRow> planes;
  std::vector<WalkFrame> walk;
};

class Builder {
 public:
  Builder(const std::vector<Eigen::Vector3d>& p, Buffers& b) : p_(p), b_(b) {
    swap_buffers();
    f_.clear();
    next_.assign(p.size(), -1);
    stamp_.assign(p.size(), 0);
    pending_.clear();
    free_.clear();
  }
  ~Builder() { swap_buffers(); }
  Builder(const Builder&) = delete;
  Builder& operator=(const Builder&) = delete;

  std::optional<HullMesh> run(HullParts parts);

 private:
  double dist(const Facet& f, int i) const { return f.n.dot(p_[static_cast<size_t>(i)]) - f.off; }
  bool make_plane(Facet& f) const;
  void add_outside(int fi, int i, double d);
  void visit(int root, int eye);
  bool add_point(int fi);
  bool start();
  std::optional<HullMesh> finish(HullParts parts);
  void swap_buffers() {
    f_.swap(b_.f);
    next_.swap(b_.next);
    stamp_.swap(b_.stamp);
    pending_.swap(b_.pending);
    visible_.swap(b_.visible);
    created_.swap(b_.created);
    free_.swap(b_.free);
    horizon_.swap(b_.horizon);
    planes_.swap(b_.planes);
    walk_.swap(b_.walk);
  }

  const std::vector<Eigen::Vector3d>& p_;
  Buffers& b_;
  std::vector<Facet> f_;
  std::vector<int> next_;   // outside-set links
  std::vector<int> stamp_;  // per point: the step that last put it on a horizon
  std::vector<int> pending_;
  std::vector<int> visible_;
  std::vector<HorizonEdge> horizon_;
  std::vector<int> created_;
  std::vector<int> free_;  // slots of dead facets
  std::vector<PlaneRow> planes_;
  std::vector<WalkFrame> walk_;
  double tol_ = 0;
  double extent_ = 0;
  double flat_edge_ = 0;  // an edge's least convexity (add_point, start)
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  int step_ = 0;
};

// The facet's unit normal and offset; false for a sliver (the smallest angle's sine, 2·area over
// the product of the two longest edges, below kMinSine; tested against the longest edge squared).
bool Builder::make_plane(Facet& f) const {
  const Eigen::Vector3d& a = p_[static_cast<size_t>(f.v[0])];
  const Eigen::Vector3d& b = p_[static_cast<size_t>(f.v[1])];
  const Eigen::Vector3d& c = p_[static_cast<size_t>(f.v[2])];
  const Eigen::Vector3d e1 = b - a, e2 = c - a, e3 = c - b;
  const Eigen::Vector3d n = e1.cross(e2);
  const double n2 = n.squaredNorm();
  // The two longest edges' product is at most the longest's square: a slightly stricter test.
  const double l2 = std::max({e1.squaredNorm(), e2.squaredNorm(), e3.squaredNorm()});
  if (!(n2 > kMinSine * kMinSine * l2 * l2)) return false;
  f.n = n / std::sqrt(n2);
  f.off = f.n.dot((a + b + c) / 3.0);
  return true;
}

void Builder::add_outside(int fi, int i, double d) {
  Facet& f = f_[static_cast<size_t>(fi)];
  next_[static_cast<size_t>(i)] = f.head;
  f.head = i;
  if (d > f.far_d) {
    f.far_d = d;
    f.far = i;
  }
}

// Lloyd's horizon walk: depth first over the facets the eye sees, each from the edge after the
// one it was entered through, so a disk's boundary comes out as one counter-clockwise cycle. An
// explicit stack, not recursion: a far point can see thousands of facets.
void Builder::visit(int root, int eye) {
  f_[static_cast<size_t>(root)].mark = step_;
  f_[static_cast<size_t>(root)].visible = true;
  visible_.push_back(root);
  walk_.clear();
  walk_.push_back({root, -1, 0});
  while (!walk_.empty()) {
    WalkFrame& w = walk_.back();
    if (w.next == (w.from_edge < 0 ? 3 : 2)) {
      walk_.pop_back();
      continue;
    }
    const int fi = w.facet;
    const int e = w.from_edge < 0 ? w.next : (w.from_edge + 1 + w.next) % 3;
    ++w.next;
    const Facet& f = f_[static_cast<size_t>(fi)];
    const int gi = f.nb[static_cast<size_t>(e)];
    Facet& g = f_[static_cast<size_t>(gi)];
    if (g.mark == step_ && g.visible) continue;
    if (g.mark != step_) {
      g.mark = step_;
      g.visible = dist(g, eye) > tol_;
    }
    int ge = 0;
    while (g.nb[static_cast<size_t>(ge)] != fi) ++ge;
    if (g.visible) {
      visible_.push_back(gi);
      walk_.push_back({gi, ge, 0});  // invalidates w
    } else {
      horizon_.push_back(
          {f.v[static_cast<size_t>(e)], f.v[static_cast<size_t>((e + 1) % 3)], gi, ge});
    }
  }
}

// Adds facet fi's furthest outside point; false when its horizon is not one simple cycle, a new
// facet is a sliver or one of its edges is not convex.
bool Builder::add_point(int fi) {
  const int eye = f_[static_cast<size_t>(fi)].far;
  ++step_;
  visible_.clear();
  horizon_.clear();
  visit(fi, eye);
  const size_t h = horizon_.size();
  if (h < 3) return false;
  for (size_t i = 0; i < h; ++i) {
    if (horizon_[i].b != horizon_[(i + 1) % h].a) return false;
    int& s = stamp_[static_cast<size_t>(horizon_[i].a)];
    if (s == step_) return false;  // the cycle passes a vertex twice
    s = step_;
  }
  created_.clear();
  // Slots: those of facets that died in earlier steps first (this step's visible facets are read
  // below), so the array stays the size of the hull and in cache.
  for (size_t i = 0; i < h; ++i) {
    if (free_.empty()) {
      created_.push_back(static_cast<int>(f_.size()));
      f_.emplace_back();
    } else {
      created_.push_back(free_.back());
      free_.pop_back();
    }
  }
  for (size_t i = 0; i < h; ++i) {
    Facet& nf = f_[static_cast<size_t>(created_[i])];
    nf = Facet{};
    nf.v = {horizon_[i].a, horizon_[i].b, eye};
    nf.nb = {horizon_[i].out, created_[(i + 1) % h], created_[(i + h - 1) % h]};
    if (!make_plane(nf)) return false;
    f_[static_cast<size_t>(horizon_[i].out)].nb[static_cast<size_t>(horizon_[i].oe)] = created_[i];
  }
  // Every edge of the finished surface is checked here, once, when the younger of its two facets
  // is made (facets never change; a neighbour that changes is a new facet, checked in its turn):
  // the facet beyond the horizon edge, and the next facet of the cone, must each have their far
  // vertex at least kFlatEdgeRel of the extent below the new facet's plane. Reflex edges would be
  // wrong; flat ones would make a point inside a face or on an edge a vertex (Qhull merges those
  // facets and lists only extreme points).
  const double flat = flat_edge_;
  for (size_t i = 0; i < h; ++i) {
    const Facet& nf = f_[static_cast<size_t>(created_[i])];
    const HorizonEdge& he = horizon_[i];
    const int beyond = f_[static_cast<size_t>(he.out)].v[static_cast<size_t>((he.oe + 2) % 3)];
    if (!(dist(nf, beyond) < -flat) || !(dist(nf, horizon_[(i + 1) % h].b) < -flat)) return false;
  }
  // The visible facets' outside points go to the first new facet they are above, or are inside.
  // The new planes are copied side by side: most points are tested against all of them.
  planes_.resize(h);
  for (size_t i = 0; i < h; ++i) {
    const Facet& nf = f_[static_cast<size_t>(created_[i])];
    planes_[i] = {nf.n.x(), nf.n.y(), nf.n.z(), nf.off};
  }
  for (int vi : visible_) {
    Facet& vf = f_[static_cast<size_t>(vi)];
    vf.alive = false;
    for (int q = vf.head; q >= 0;) {
      const int nq = next_[static_cast<size_t>(q)];
      if (q != eye) {
        const Eigen::Vector3d& x = p_[static_cast<size_t>(q)];
        for (size_t i = 0; i < h; ++i) {
          const PlaneRow& r = planes_[i];
          const double d = r.nx * x.x() + r.ny * x.y() + r.nz * x.z() - r.off;
          if (d > tol_) {
            add_outside(created_[i], q, d);
            break;
          }
        }
      }
      q = nq;
    }
    vf.head = -1;
  }
  for (int ci : created_)
    if (f_[static_cast<size_t>(ci)].head >= 0) pending_.push_back(ci);
  free_.insert(free_.end(), visible_.begin(), visible_.end());
  return true;
}

// The starting tetrahedron (the extremes of the widest axis, the point furthest from their line,
// the point furthest from their plane) and the first outside sets; false when nearly flat.
bool Builder::start() {
  const size_t n = p_.size();
  Eigen::Vector3d lo = p_[0], hi = p_[0], amax = p_[0].cwiseAbs();
  std::array<size_t, 3> ilo{0, 0, 0}, ihi{0, 0, 0};
  for (size_t i = 1; i < n; ++i) {
    const Eigen::Vector3d& q = p_[i];
    if (!q.allFinite()) return false;
    amax = amax.cwiseMax(q.cwiseAbs());
    for (int k = 0; k < 3; ++k) {
      if (q[k] < lo[k]) lo[k] = q[k], ilo[static_cast<size_t>(k)] = i;
      if (q[k] > hi[k]) hi[k] = q[k], ihi[static_cast<size_t>(k)] = i;
    }
  }
  if (!p_[0].allFinite()) return false;
  tol_ = 3 * std::numeric_limits<double>::epsilon() * amax.sum();
  const Eigen::Vector3d span = hi - lo;
  int axis = 0;
  span.maxCoeff(&axis);
  extent_ = span[axis];
  if (!(extent_ > kExtentTol * tol_)) return false;
  flat_edge_ = std::max(kFlatEdgeRel * extent_, kRoundingFactor * tol_);
  const double flat_height = std::max(kFlatRel * extent_, kRoundingFactor * tol_);
  const size_t a = ilo[static_cast<size_t>(axis)], b = ihi[static_cast<size_t>(axis)];
  const Eigen::Vector3d u = (p_[b] - p_[a]).normalized();
  size_t c = a;
  double best = -1;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d r = p_[i] - p_[a];
    const double d = (r - u * u.dot(r)).squaredNorm();
    if (d > best) best = d, c = i;
  }
  if (!(std::sqrt(best) > flat_height)) return false;
  const Eigen::Vector3d nrm = (p_[b] - p_[a]).cross(p_[c] - p_[a]).normalized();
  size_t d = a;
  best = 0;
  for (size_t i = 0; i < n; ++i) {
    const double s = nrm.dot(p_[i] - p_[a]);
    if (std::abs(s) > std::abs(best)) best = s, d = i;
  }
  if (!(std::abs(best) > flat_height)) return false;
  // A, B, C counter-clockwise seen from outside, D behind them.
  int A = static_cast<int>(a), B = static_cast<int>(b), C = static_cast<int>(c),
      D = static_cast<int>(d);
  if (best > 0) std::swap(B, C);
  const std::array<std::array<int, 3>, 4> tri{{{A, B, C}, {A, D, B}, {A, C, D}, {B, D, C}}};
  f_.reserve(2 * n + 16);
  for (const auto& t : tri) {
    Facet f;
    f.v = t;
    if (!make_plane(f)) return false;
    f_.push_back(f);
  }
  // Each face's far vertex clearly below it (add_point checks every later edge the same way).
  for (size_t k = 0; k < 4; ++k) {
    const std::array<int, 3>& t = tri[k];
    for (const int v : {A, B, C, D})
      if (v != t[0] && v != t[1] && v != t[2] && !(dist(f_[k], v) < -flat_edge_)) return false;
  }
  // Neighbours: the facet holding the reversed edge.
  for (size_t i = 0; i < 4; ++i)
    for (size_t e = 0; e < 3; ++e) {
      const int u0 = f_[i].v[e], u1 = f_[i].v[(e + 1) % 3];
      for (size_t j = 0; j < 4; ++j)
        for (size_t k = 0; k < 3; ++k)
          if (f_[j].v[k] == u1 && f_[j].v[(k + 1) % 3] == u0) f_[i].nb[e] = static_cast<int>(j);
    }
  centre_ = (p_[a] + p_[b] + p_[c] + p_[d]) / 4.0;
  for (size_t i = 0; i < n; ++i) {
    if (i == a || i == b || i == c || i == d) continue;
    int bf = -1;
    double bd = tol_;
    for (int k = 0; k < 4; ++k) {
      const double s = dist(f_[static_cast<size_t>(k)], static_cast<int>(i));
      if (s > bd) bd = s, bf = k;
    }
    if (bf >= 0) add_outside(bf, static_cast<int>(i), bd);
  }
  for (int k = 0; k < 4; ++k)
    if (f_[static_cast<size_t>(k)].head >= 0) pending_.push_back(k);
  return true;
}

// The live facets as a mesh. Their edges were checked as they were made (add_point, and the
// starting tetrahedron is convex by construction); the count checks Euler's formula for a sphere
// with E = 3F/2, V − E + F = 2.
std::optional<HullMesh> Builder::finish(HullParts parts) {
  HullMesh mesh;
  // The vertices are marked in stamp_ (its step marks are no longer needed): no per-hull array.
  size_t live = 0;
  if (parts == HullParts::kAll) mesh.facets.reserve(f_.size() - free_.size());
  for (size_t i = 0; i < f_.size(); ++i) {
    const Facet& f = f_[i];
    if (!f.alive) continue;
    ++live;
    for (const int v : f.v) stamp_[static_cast<size_t>(v)] = -1;
    const Eigen::Vector3d a = p_[static_cast<size_t>(f.v[0])] - centre_;
    const Eigen::Vector3d b = p_[static_cast<size_t>(f.v[1])] - centre_;
    const Eigen::Vector3d c = p_[static_cast<size_t>(f.v[2])] - centre_;
    mesh.volume_m3 += a.dot(b.cross(c)) / 6.0;
    mesh.area_m2 += (b - a).cross(c - a).norm() / 2.0;
    if (parts == HullParts::kAll) mesh.facets.push_back({f.v, f.n, f.off});
  }
  for (size_t i = 0; i < p_.size(); ++i)
    if (stamp_[i] == -1) mesh.vertices.push_back(static_cast<int>(i));
  // Euler's formula for a sphere with E = 3F/2.
  const long V = static_cast<long>(mesh.vertices.size()), F = static_cast<long>(live);
  if (V - 3 * F / 2 + F != 2 || !(mesh.volume_m3 > 0)) return std::nullopt;
  return mesh;
}

std::optional<HullMesh> Builder::run(HullParts parts) {
  // Indices are ints (as Qhull's point count is): larger inputs go to the caller's fallback.
  if (p_.size() < 4 || p_.size() >= (size_t(1) << 30) || !start()) return std::nullopt;
  while (!pending_.empty()) {
    const int fi = pending_.back();
    pending_.pop_back();
    const Facet& f = f_[static_cast<size_t>(fi)];
    if (!f.alive || f.head < 0) continue;
    if (!add_point(fi)) return std::nullopt;
  }
  return finish(parts);
}

}  // namespace

std::optional<HullMesh> quickhull(const std::vector<Eigen::Vector3d>& points, HullParts parts) {
  thread_local Buffers buffers;
  return Builder(points, buffers).run(parts);
}

}  // namespace foldhand::model::inline geometry
