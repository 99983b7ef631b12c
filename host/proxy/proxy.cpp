#include "host/proxy/proxy.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
// QuadricT.hh needs OpenMesh's vector traits from the mesh header above.
#include <OpenMesh/Core/Geometry/QuadricT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/param/huge_pages.h"

namespace meshwave::proxy {
namespace {

struct ProxyTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<ProxyTraits>;

// Which sides of the square a uv point lies on: bit 0 v = 0, bit 1 u = 1, bit 2 v = 1, bit 3 u = 0.
uint32_t side_mask(const glm::dvec2& p) {
  return (p.y == 0.0 ? 1u : 0u) | (p.x == 1.0 ? 2u : 0u) | (p.y == 1.0 ? 4u : 0u) | (p.x == 0.0 ? 8u : 0u);
}

// Is (a, b, c) a proper counter-clockwise triangle in uv: 2*area > min_shape * longest edge^2?
bool uv_triangle_ok(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, double min_shape) {
  const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const glm::dvec2 e0 = b - a, e1 = c - b, e2 = a - c;
  const double longest =
      std::max({e0.x * e0.x + e0.y * e0.y, e1.x * e1.x + e1.y * e1.y, e2.x * e2.x + e2.y * e2.y});
  return area2 > min_shape * longest;
}

// Our uv rule for a collapse v0 -> v1 (fl, fr: the faces it removes): no flipped or
// degenerate uv triangle, no corner removed, a boundary vertex only along the boundary onto
// its own side of the square.
// `uv` is indexed by vertex (indices stay valid: no garbage collection while decimating).
bool uv_collapse_ok(const OMesh& m, const glm::dvec2* uv, OMesh::HalfedgeHandle v0v1, double min_shape) {
  const auto v0 = m.from_vertex_handle(v0v1), v1 = m.to_vertex_handle(v0v1);
  const auto fl = m.face_handle(v0v1), fr = m.face_handle(m.opposite_halfedge_handle(v0v1));
  const glm::dvec2 u0 = uv[v0.idx()], u1 = uv[v1.idx()];
  if (m.is_boundary(v0)) {
    const uint32_t s0 = side_mask(u0), s1 = side_mask(u1);
    // A corner (on two sides) never goes; a side vertex only along the boundary, onto its side.
    if (__builtin_popcount(s0) != 1 || (s0 & s1) == 0) return false;
    if (!m.is_boundary(m.edge_handle(v0v1))) return false;
  }
  // Every face around v0 but the two the collapse removes, with v0 moved onto v1 (plain
  // halfedge walks; the vertices in the order OpenMesh's face circulator gives them).
  const auto start = m.halfedge_handle(v0);
  auto h = start;
  do {
    const auto fh = m.face_handle(h);
    if (fh.is_valid() && fh != fl && fh != fr) {
      glm::dvec2 p[3];
      auto fh_h = m.halfedge_handle(fh);
      for (int k = 0; k < 3; ++k, fh_h = m.next_halfedge_handle(fh_h)) {
        const auto vh = m.to_vertex_handle(fh_h);
        p[k] = vh == v0 ? u1 : uv[vh.idx()];
      }
      if (!uv_triangle_ok(p[0], p[1], p[2], min_shape)) return false;
    }
    h = m.cw_rotated_halfedge_handle(h);
  } while (h != start);
  return true;
}

// Binary OpenMesh decimation module applying uv_collapse_ok.
template <class MeshT>
class ModUvGuardT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModUvGuardT, MeshT, UvGuard);

  explicit ModUvGuardT(MeshT& mesh) : Base(mesh, true) {}

  void setup(const glm::dvec2* uv, double min_shape) {
    uv_ = uv;
    min_shape_ = min_shape;
  }

  float collapse_priority(const CollapseInfo& ci) override {
    return uv_collapse_ok(Base::mesh(), uv_, ci.v0v1, min_shape_) ? Base::LEGAL_COLLAPSE
                                                                  : Base::ILLEGAL_COLLAPSE;
  }

 private:
  const glm::dvec2* uv_ = nullptr;
  double min_shape_ = 1e-9;
};

// A 4-ary min-heap (shallower than a binary heap: fewer cache misses per pop on large queues).
template <class T>
class QuaternaryHeap {
 public:
  void reserve(size_t n) { items_.reserve(n); }
  bool empty() const { return items_.empty(); }
  const T& top() const { return items_.front(); }
  void push(const T& item) {
    size_t i = items_.size();
    items_.push_back(item);
    while (i > 0) {
      const size_t parent = (i - 1) / 4;
      if (!(item < items_[parent])) break;
      items_[i] = items_[parent];
      i = parent;
    }
    items_[i] = item;
  }
  void pop() {
    const T last = items_.back();
    items_.pop_back();
    const size_t n = items_.size();
    if (n == 0) return;
    size_t i = 0;
    for (;;) {
      const size_t first = 4 * i + 1;
      if (first >= n) break;
      size_t best = first;
      const size_t end = std::min(first + 4, n);
      for (size_t c = first + 1; c < end; ++c)
        if (items_[c] < items_[best]) best = c;
      if (!(items_[best] < last)) break;
      items_[i] = items_[best];
      i = best;
    }
    items_[i] = last;
  }

 private:
  param::memory::HugeVector<T> items_;
};

// The lazy-queue driver (Driver::lazy_queue): the same cost as ModQuadricT (area-weighted
// plane quadrics, cost (Q0 + Q1)(p1) of collapsing v0 into v1), the same topological tests as
// OpenMesh's is_collapse_ok + BaseDecimaterT::is_collapse_legal, and the uv guard. It works on
// the OpenMesh mesh's own arrays (halfedge connectivity through the kernel's inline accessors,
// status bits and points through pointers taken once) and collapses with the same steps as
// OpenMesh's PolyConnectivity::collapse, so the mesh stays a valid OpenMesh mesh.
class LazyDecimator {
 public:
  // `m`, `uv` (per vertex) and `quadric_source` (the triangles, in the order they were added to
  // `m`) describe the same mesh.
  // `initial_quadrics` (per vertex; empty: none) replaces the quadrics of `quadric_source`'s
  // triangles: the merged quadrics of an earlier decimation (the tiled first phase).
  LazyDecimator(OMesh& m, const Mesh& quadric_source, const glm::dvec2* uv, bool guard, double min_shape,
                std::vector<uint32_t> weld_of = {},
                std::span<const OpenMesh::Geometry::Quadricd> initial_quadrics = {})
      : m_(m),
        uv_(uv),
        guard_(guard),
        min_shape_(min_shape),
        vertex_status_(m.property(m.vertex_status_pph()).data_vector().data()),
        edge_status_(m.property(m.edge_status_pph()).data_vector().data()),
        face_status_(m.property(m.face_status_pph()).data_vector().data()),
        vertex_(m.n_vertices()),
        live_(m.n_vertices()),
        tag_(m.n_vertices(), 0),
        on_boundary_(m.n_vertices(), 0) {
    const OMesh::Point* points = m.points();
    for (size_t v = 0; v < vertex_.size(); ++v) vertex_[v].p = points[v];
    // Quadrics as ModQuadricT builds them (same arithmetic, same face order).
    if (!initial_quadrics.empty())
      for (size_t v = 0; v < vertex_.size(); ++v) vertex_[v].q = initial_quadrics[v];
    else
      for (const glm::uvec3& t : quadric_source.triangles) {
        const OMesh::Point p[3] = {points[t.x], points[t.y], points[t.z]};
        OpenMesh::Vec3d n = (p[1] - p[0]) % (p[2] - p[0]);
        double area = n.norm();
        if (area > FLT_MIN) {
          n /= area;
          area *= 0.5;
        }
        OpenMesh::Geometry::Quadricd q(n[0], n[1], n[2], -(p[0] | n));
        q *= area;
        for (int i = 0; i < 3; ++i) vertex_[t[i]].q += q;
      }
    // A vertex's side never changes: collapses keep boundary vertices on the boundary (a
    // boundary vertex moves only along it) and interior ones inside.
    for (auto vh : m_.vertices()) on_boundary_[vh.idx()] = m_.is_boundary(vh);
    weld_of_ = std::move(weld_of);
    if (!weld_of_.empty()) {
      const uint32_t ids = *std::max_element(weld_of_.begin(), weld_of_.end()) + 1;
      copy_offsets_.assign(ids + 1, 0);
      for (uint32_t w : weld_of_) ++copy_offsets_[w + 1];
      for (uint32_t i = 0; i < ids; ++i) copy_offsets_[i + 1] += copy_offsets_[i];
      copies_.resize(weld_of_.size());
      std::vector<uint32_t> fill(copy_offsets_.begin(), copy_offsets_.end() - 1);
      for (uint32_t v = 0; v < weld_of_.size(); ++v) copies_[fill[weld_of_[v]]++] = v;
    }
  }
  // Vertex v's quadric (its own plus those of the vertices merged into it).
  const OpenMesh::Geometry::Quadricd& quadric(int v) const { return vertex_[v].q; }

  std::span<const uint32_t> copies_of(uint32_t weld) const {
    return {copies_.data() + copy_offsets_[weld], copies_.data() + copy_offsets_[weld + 1]};
  }
  bool has_copies(int v) const { return copies_of(weld_of_[v]).size() > 1; }

  // Entries are lower bounds: a vertex's cheapest collapse is queued without testing it (most
  // entries go stale before they reach the top). A popped untested entry whose collapse is
  // legal is the vertex's cheapest legal collapse, so it is taken; otherwise the vertex is
  // re-queued with its cheapest legal collapse (tested). The collapse order is that of testing
  // every candidate eagerly (except where a cheaper collapse became legal after its vertex was
  // last evaluated: found here, missed there), at a fraction of the legality tests.
  //
  // Each vertex's cheapest collapse (legal or not) is kept up to date incrementally: collapsing
  // v0 into v1 changes only v1's quadric and replaces the neighbours' collapse u -> v0 by
  // u -> v1, so a neighbour whose cheapest collapse went elsewhere compares that one with its
  // new u -> v1 (one quadric evaluation) instead of re-evaluating all of its collapses.
  void decimate_to(size_t target, bool show_progress = true) {
    heap_.reserve(vertex_.size() + vertex_.size() / 2);
    for (auto vh : m_.vertices()) {
      recollect(vh.idx());
      offer(vh.idx());
    }
    size_t alive = m_.n_vertices();
    std::optional<ProgressMeter> meter;
    if (show_progress)
      meter.emplace("proxy", "decimating " + std::to_string(alive) + " vertices to " + std::to_string(target),
                    double(alive - std::min(alive, target)), "collapses");
    const size_t first_alive = alive;
    while (alive > target && !heap_.empty()) {
      if (meter) meter->update(double(first_alive - alive));
      const Entry e = heap_.top();
      heap_.pop();
      const int i0 = e.vertex;
      Live& live = live_[i0];
      // Stale: the vertex was queued again since (or collapsed, or popped) and this is not its
      // live entry.
      if (live.collapse.target < 0 || live.collapse.cost != e.cost || live.collapse.length2 != e.length2)
        continue;
      // An untested entry that is not the vertex's cheapest collapse: that one became costlier
      // after this entry was queued (see offer); queue it now, in its place in the order.
      if (!live.tested && !(live.collapse == vertex_[i0].best)) {
        push(i0, vertex_[i0].best, false);
        continue;
      }
      const int i1 = live.collapse.target;
      const bool tested = live.tested;
      live.collapse.target = -1;  // popped: no live entry until it is queued again
      const OMesh::VertexHandle v0(i0);
      const OMesh::HalfedgeHandle h = outgoing(v0, i1);
      if (!h.is_valid() || !legal(h)) {  // not tested yet, or the neighbourhood changed since
        requeue_legal(i0, tested ? -1 : i1);
        continue;
      }
      vertex_[i1].q += vertex_[i0].q;
      collapse(h);
      --alive;
      recollect(i1);
      offer(i1);
      const auto start = m_.halfedge_handle(OMesh::VertexHandle(i1));
      auto g = start;
      do {
        const int u = m_.to_vertex_handle(g).idx();
        update(u, i0, i1);
        offer(u);
        g = m_.cw_rotated_halfedge_handle(g);
      } while (g != start);
    }
    if (meter) meter->finish(double(first_alive - alive));
  }

 private:
  // One outgoing collapse of a vertex, ordered by quadric cost, then (equal costs, e.g. 0
  // everywhere on a flat region) by edge length, so flat regions are thinned evenly instead of
  // collapsing into a growing fan, then by the target's index. target -1: none.
  struct Collapse {
    double cost = 0.0;
    double length2 = 0.0;
    int target = -1;
    // In a vertex's cheapest collapse: another of its collapses has the same cost and length
    // (the first in OpenMesh's clockwise circulation order wins such a tie, as in DecimaterT's
    // and the eager loop's scan, so ties are resolved by a full scan).
    bool tied = false;
    // Cost and length only: which collapse of one vertex is cheaper.
    bool cheaper_than(const Collapse& o) const {
      return cost != o.cost ? cost < o.cost : length2 < o.length2;
    }
    bool same_cost(const Collapse& o) const { return cost == o.cost && length2 == o.length2; }
    bool operator<(const Collapse& o) const {
      if (cost != o.cost) return cost < o.cost;
      if (length2 != o.length2) return length2 < o.length2;
      return target < o.target;
    }
    bool operator==(const Collapse& o) const {
      return target == o.target && cost == o.cost && length2 == o.length2;
    }
  };

  // What collapse costs read, per vertex, in one 128-byte record (two cache lines): the quadric
  // (merged ones summed), the position, and the vertex's cheapest collapse (legal or not).
  struct VertexData {
    OpenMesh::Geometry::Quadricd q;
    OMesh::Point p;
    Collapse best;
  };
  static_assert(sizeof(VertexData) == 128);

  // The collapse a vertex's live (newest, unpopped) heap entry holds; target -1: none.
  struct Live {
    Collapse collapse;
    bool tested = false;  // legality tested when queued (else the entry is a lower bound)
  };

  // A heap entry: a vertex's queued collapse cost. It is the vertex's live entry while live_
  // holds the same cost and length (an older entry with the very same key is processed in the
  // same place of the order, so either may stand for it).
  struct Entry {
    double cost;
    double length2;
    int vertex;
    bool operator<(const Entry& o) const {
      if (cost != o.cost) return cost < o.cost;
      if (length2 != o.length2) return length2 < o.length2;
      return vertex < o.vertex;
    }
  };

  bool movable(int v) const {
    const OpenMesh::Attributes::StatusInfo& s = vertex_status_[v];
    return !s.deleted() && !s.locked();
  }

  // Collapsing u into w: cost (Q_u + Q_w)(p_w) (as ModQuadricT computes it) and length.
  Collapse collapse_of(int u, int w) const {
    const VertexData& a = vertex_[u];
    const VertexData& b = vertex_[w];
    OpenMesh::Geometry::Quadricd q = a.q;
    q += b.q;
    return {q(b.p), (b.p - a.p).sqrnorm(), w};
  }

  // The outgoing halfedge of v pointing at vertex `to` (invalid when they are not adjacent).
  OMesh::HalfedgeHandle outgoing(OMesh::VertexHandle v, int to) const {
    const auto start = m_.halfedge_handle(v);
    auto h = start;
    do {
      if (m_.to_vertex_handle(h).idx() == to) return h;
      h = m_.cw_rotated_halfedge_handle(h);
    } while (h != start);
    return OMesh::HalfedgeHandle();
  }

  // vertex_[v].best = v's cheapest outgoing collapse, from all of them (none when v may not move).
  void recollect(int v) {
    Collapse best;
    if (movable(v)) {
      // Neighbours first, their records prefetched, then the costs: the cache misses on the
      // neighbours' records overlap instead of following one another.
      neighbours_.clear();
      const auto start = m_.halfedge_handle(OMesh::VertexHandle(v));
      auto h = start;
      do {
        const int w = m_.to_vertex_handle(h).idx();
        neighbours_.push_back(w);
        __builtin_prefetch(&vertex_[w]);
        __builtin_prefetch(reinterpret_cast<const char*>(&vertex_[w]) + 64);
        h = m_.cw_rotated_halfedge_handle(h);
      } while (h != start);
      for (int w : neighbours_) {
        const Collapse c = collapse_of(v, w);
        if (best.target < 0 || c.cheaper_than(best))
          best = c;
        else if (c.same_cost(best))
          best.tied = true;
      }
    }
    vertex_[v].best = best;
  }

  // After v0 collapsed into v1, u (a neighbour of v1) lost u -> v0 and has a new u -> v1.
  void update(int u, int v0, int v1) {
    Collapse& best = vertex_[u].best;
    if (best.target < 0 || best.tied || best.target == v0 || best.target == v1) return recollect(u);
    const Collapse c = collapse_of(u, v1);
    if (c.cheaper_than(best))
      best = c;
    else if (c.same_cost(best))
      recollect(u);  // a tie: the circulation order decides
  }

  // Queues v's cheapest collapse, untested (a lower bound of its cheapest legal one), unless
  // v's live entry already holds exactly that collapse (after a collapse most neighbours'
  // cheapest collapse is unchanged) or is an untested, strictly cheaper one: that entry is then
  // still a lower bound, and when it pops, v's cheapest collapse is queued in its stead (several
  // cost increases before it pops give one entry; the order collapses are tested and taken in
  // is the same).
  void offer(int v) {
    const Collapse& best = vertex_[v].best;
    const Collapse& live = live_[v].collapse;
    if (best.target < 0) {
      live_[v].collapse.target = -1;
      return;
    }
    if (live.target >= 0 && (live == best || (!live_[v].tested && live.cheaper_than(best)))) return;
    push(v, best, false);
  }

  void push(int vertex, const Collapse& c, bool tested) {
    live_[vertex] = {c, tested};
    heap_.push({c.cost, c.length2, vertex});
  }

  // Queues v's cheapest legal outgoing collapse (tested in cost order until one passes);
  // `known_illegal` (a target, or -1) was just found illegal and is skipped.
  void requeue_legal(int v, int known_illegal) {
    live_[v].collapse.target = -1;
    if (!movable(v)) return;
    candidates_.clear();
    const auto start = m_.halfedge_handle(OMesh::VertexHandle(v));
    auto h = start;
    do {
      candidates_.push_back({collapse_of(v, m_.to_vertex_handle(h).idx()), h});
      h = m_.cw_rotated_halfedge_handle(h);
    } while (h != start);
    // By cost and length, ties in circulation order.
    std::stable_sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
      return a.collapse.cheaper_than(b.collapse);
    });
    for (const Candidate& c : candidates_)
      if (c.collapse.target != known_illegal && legal(c.halfedge)) {
        push(v, c.collapse, true);
        return;
      }
  }

  bool legal(OMesh::HalfedgeHandle h) {
    const auto v0 = m_.from_vertex_handle(h), v1 = m_.to_vertex_handle(h);
    if (edge_status_[m_.edge_handle(h).idx()].deleted() || vertex_status_[v0.idx()].deleted() ||
        vertex_status_[v1.idx()].deleted())
      return false;
    if (vertex_status_[v0.idx()].locked()) return false;
    const auto o = m_.opposite_halfedge_handle(h);
    const bool has_l = !m_.is_boundary(h), has_r = !m_.is_boundary(o);
    const auto vl = has_l ? m_.to_vertex_handle(m_.next_halfedge_handle(h)) : OMesh::VertexHandle();
    const auto vr = has_r ? m_.to_vertex_handle(m_.next_halfedge_handle(o)) : OMesh::VertexHandle();
    if (!has_l && !has_r) return false;
    if (has_l && has_r && vl == vr) return false;
    // Both other edges of a removed face on the boundary: the collapse would leave a dangling edge.
    if (has_l && m_.is_boundary(m_.edge_handle(m_.next_halfedge_handle(h))) &&
        m_.is_boundary(m_.edge_handle(m_.prev_halfedge_handle(h))))
      return false;
    if (has_r && m_.is_boundary(m_.edge_handle(m_.next_halfedge_handle(o))) &&
        m_.is_boundary(m_.edge_handle(m_.prev_halfedge_handle(o))))
      return false;
    const bool b0 = m_.is_boundary(v0), b1 = m_.is_boundary(v1);
    if (b0 && b1 && has_l && has_r) return false;  // an interior edge between two boundary vertices
    if (b0 && !b1) return false;                   // a boundary vertex into an interior one
    // Link condition: the only common neighbours of v0 and v1 are vl and vr.
    ++tag_id_;
    const auto start0 = m_.halfedge_handle(v0);
    auto g = start0;
    do {
      tag_[m_.to_vertex_handle(g).idx()] = tag_id_;
      g = m_.cw_rotated_halfedge_handle(g);
    } while (g != start0);
    const auto start1 = m_.halfedge_handle(v1);
    g = start1;
    do {
      const auto vv = m_.to_vertex_handle(g);
      if (tag_[vv.idx()] == tag_id_ && vv != vl && vv != vr) return false;
      g = m_.cw_rotated_halfedge_handle(g);
    } while (g != start1);
    // A cut closed mesh (weld_of given): no collapse may give the welded proxy an edge twice,
    // or an edge between two copies of one vertex (both sides of a seam would join there).
    if (!weld_of_.empty()) {
      ++tag_id_;
      const auto start1b = m_.halfedge_handle(v1);
      auto g1 = start1b;
      do {
        tag_[m_.to_vertex_handle(g1).idx()] = tag_id_;
        g1 = m_.cw_rotated_halfedge_handle(g1);
      } while (g1 != start1b);
      auto g0 = start0;
      do {
        const auto u = m_.to_vertex_handle(g0);
        g0 = m_.cw_rotated_halfedge_handle(g0);
        if (u == v1 || tag_[u.idx()] == tag_id_) continue;  // not a new edge of v1
        const uint32_t wu = weld_of_[u.idx()], w1 = weld_of_[v1.idx()];
        if (wu == w1) return false;
        if (!has_copies(u.idx()) && !has_copies(v1.idx())) continue;
        for (uint32_t x : copies_of(w1)) {
          const auto xh = OMesh::VertexHandle(int(x));
          if (vertex_status_[x].deleted()) continue;
          const auto sx = m_.halfedge_handle(xh);
          auto gx = sx;
          do {
            if (weld_of_[m_.to_vertex_handle(gx).idx()] == wu) return false;
            gx = m_.cw_rotated_halfedge_handle(gx);
          } while (gx != sx);
        }
      } while (g0 != start0);
    }
    // A tetrahedron-like configuration (vl, vr of valence 3 joined by an edge).
    if (has_l && has_r && valence_is_3(vl) && valence_is_3(vr) && outgoing(vl, vr.idx()).is_valid())
      return false;
    // v0 needs at least 2 incident faces.
    if (m_.cw_rotated_halfedge_handle(m_.cw_rotated_halfedge_handle(h)) == h) return false;
    return !guard_ || uv_collapse_ok(m_, uv_, h, min_shape_);
  }

  bool valence_is_3(OMesh::VertexHandle v) const {
    const auto start = m_.halfedge_handle(v);
    auto h = start;
    int count = 0;
    do {
      if (++count > 3) return false;
      h = m_.cw_rotated_halfedge_handle(h);
    } while (h != start);
    return count == 3;
  }

  // OpenMesh's PolyConnectivity::collapse(h) step by step (collapse_edge, then collapse_loop on
  // each face left with two edges), the same pointers set in the same order, so the resulting
  // mesh is the one OpenMesh gives; adjust_outgoing_halfedge walks only boundary vertices (an
  // interior vertex has no boundary halfedge to find).
  void collapse(OMesh::HalfedgeHandle h0) {
    const auto h1 = m_.next_halfedge_handle(h0);
    const auto o0 = m_.opposite_halfedge_handle(h0);
    const auto o1 = m_.next_halfedge_handle(o0);
    collapse_edge(h0);
    if (m_.next_halfedge_handle(m_.next_halfedge_handle(h1)) == h1)
      collapse_loop(m_.next_halfedge_handle(h1));
    if (m_.next_halfedge_handle(m_.next_halfedge_handle(o1)) == o1) collapse_loop(o1);
  }

  void collapse_edge(OMesh::HalfedgeHandle h) {
    const auto hn = m_.next_halfedge_handle(h), hp = m_.prev_halfedge_handle(h);
    const auto o = m_.opposite_halfedge_handle(h);
    const auto on = m_.next_halfedge_handle(o), op = m_.prev_halfedge_handle(o);
    const auto fh = m_.face_handle(h), fo = m_.face_handle(o);
    const auto vh = m_.to_vertex_handle(h), vo = m_.to_vertex_handle(o);
    // Halfedges into vo now end at vh.
    const auto start = m_.halfedge_handle(vo);
    auto g = start;
    do {
      m_.set_vertex_handle(m_.opposite_halfedge_handle(g), vh);
      g = m_.cw_rotated_halfedge_handle(g);
    } while (g != start);
    m_.set_next_halfedge_handle(hp, hn);
    m_.set_next_halfedge_handle(op, on);
    if (fh.is_valid()) m_.set_halfedge_handle(fh, hn);
    if (fo.is_valid()) m_.set_halfedge_handle(fo, on);
    if (m_.halfedge_handle(vh) == o) m_.set_halfedge_handle(vh, hn);
    adjust_outgoing_halfedge(vh);
    m_.set_isolated(vo);
    edge_status_[m_.edge_handle(h).idx()].set_deleted(true);
    vertex_status_[vo.idx()].set_deleted(true);
  }

  void collapse_loop(OMesh::HalfedgeHandle h0) {
    const auto h1 = m_.next_halfedge_handle(h0);
    const auto o0 = m_.opposite_halfedge_handle(h0), o1 = m_.opposite_halfedge_handle(h1);
    const auto v0 = m_.to_vertex_handle(h0), v1 = m_.to_vertex_handle(h1);
    const auto fh = m_.face_handle(h0), fo = m_.face_handle(o0);
    m_.set_next_halfedge_handle(h1, m_.next_halfedge_handle(o0));
    m_.set_next_halfedge_handle(m_.prev_halfedge_handle(o0), h1);
    m_.set_face_handle(h1, fo);
    m_.set_halfedge_handle(v0, h1);
    adjust_outgoing_halfedge(v0);
    m_.set_halfedge_handle(v1, o1);
    adjust_outgoing_halfedge(v1);
    if (fo.is_valid() && m_.halfedge_handle(fo) == o0) m_.set_halfedge_handle(fo, h1);
    if (fh.is_valid()) {
      m_.set_halfedge_handle(fh, OMesh::HalfedgeHandle());
      face_status_[fh.idx()].set_deleted(true);
    }
    edge_status_[m_.edge_handle(h0).idx()].set_deleted(true);
  }

  // A boundary vertex's halfedge must be its outgoing boundary halfedge (OpenMesh's invariant).
  void adjust_outgoing_halfedge(OMesh::VertexHandle v) {
    if (!on_boundary_[v.idx()]) return;
    const auto start = m_.halfedge_handle(v);
    auto h = start;
    do {
      if (m_.is_boundary(h)) {
        m_.set_halfedge_handle(v, h);
        return;
      }
      h = m_.cw_rotated_halfedge_handle(h);
    } while (h != start);
  }

  struct Candidate {
    Collapse collapse;
    OMesh::HalfedgeHandle halfedge;
  };

  OMesh& m_;
  const glm::dvec2* uv_;
  bool guard_;
  // Per vertex: its vertex in the welded proxy (copies of a seam vertex share one); empty: none.
  std::vector<uint32_t> weld_of_;
  std::vector<uint32_t> copy_offsets_, copies_;  // CSR: the vertices of each welded vertex
  double min_shape_;
  OpenMesh::Attributes::StatusInfo* vertex_status_;
  OpenMesh::Attributes::StatusInfo* edge_status_;
  OpenMesh::Attributes::StatusInfo* face_status_;
  param::memory::HugeVector<VertexData> vertex_;
  param::memory::HugeVector<Live> live_;  // per vertex: its live heap entry's collapse
  param::memory::HugeVector<uint32_t> tag_;
  uint32_t tag_id_ = 0;
  std::vector<uint8_t> on_boundary_;
  std::vector<Candidate> candidates_;
  std::vector<int> neighbours_;
  QuaternaryHeap<Entry> heap_;
};

// The indices of the elements that are not deleted, in the order OpenMesh's
// ArrayKernel::garbage_collection leaves them (it fills each hole with the last survivor).
template <class IsDeleted>
std::vector<uint32_t> garbage_collection_order(uint32_t count, IsDeleted is_deleted) {
  std::vector<uint32_t> slot(count);
  for (uint32_t i = 0; i < count; ++i) slot[i] = i;
  if (count == 0) return slot;
  uint32_t i0 = 0, i1 = count - 1;
  for (;;) {
    while (!is_deleted(slot[i0]) && i0 < i1) ++i0;
    while (is_deleted(slot[i1]) && i0 < i1) --i1;
    if (i0 >= i1) break;
    std::swap(slot[i0], slot[i1]);
  }
  slot.resize(is_deleted(slot[i0]) ? i0 : i0 + 1);
  return slot;
}

using Quadrics = std::vector<OpenMesh::Geometry::Quadricd>;

// One decimation of `mesh` (uv per vertex) to `target` vertices: the survivors (indices into
// `mesh`, in the order OpenMesh's garbage collection leaves them) and the surviving triangles
// in the survivors' numbering. `initial` (per vertex; empty: from the triangles) seeds the
// quadrics and `final_quadrics` (when given) receives each survivor's merged quadric.
struct Decimation {
  std::vector<uint32_t> survivors;
  std::vector<glm::uvec3> triangles;
};

Decimation decimate(const Mesh& mesh, const std::vector<glm::dvec2>& uv, const std::vector<uint32_t>& locked,
                    const std::vector<uint32_t>& weld_of, const Options& options, uint32_t target,
                    std::span<const OpenMesh::Geometry::Quadricd> initial = {},
                    Quadrics* final_quadrics = nullptr, bool show_progress = true) {
  const uint32_t n = uint32_t(mesh.positions.size());
  OMesh om;
  om.reserve(n, size_t(n) + mesh.triangles.size(), mesh.triangles.size());
  for (uint32_t v = 0; v < n; ++v)
    om.add_vertex(OMesh::Point(mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z));
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    const auto fh = om.add_face(OMesh::VertexHandle(int(tri.x)), OMesh::VertexHandle(int(tri.y)),
                                OMesh::VertexHandle(int(tri.z)));
    if (!fh.is_valid())
      throw TopologyError(
          "build_proxy: triangle " + std::to_string(t) +
          " makes the mesh non-manifold (OpenMesh refused it); the proxy needs a manifold disc");
  }
  for (uint32_t v : locked) om.status(OMesh::VertexHandle(int(v))).set_locked(true);

  // Vertex and face indices stay those of `mesh` while decimating (deleted ones are only
  // flagged), so uv and quadric inputs are plain arrays indexed like the mesh.
  if (target < n && options.driver == Driver::lazy_queue) {
    LazyDecimator decimator(om, mesh, uv.data(), options.guard_uv, options.min_uv_shape, weld_of, initial);
    decimator.decimate_to(target, show_progress);
    if (final_quadrics) {
      final_quadrics->assign(n, OpenMesh::Geometry::Quadricd());
      for (uint32_t v = 0; v < n; ++v) (*final_quadrics)[v] = decimator.quadric(int(v));
    }
  } else if (target < n) {
    OpenMesh::Decimater::DecimaterT<OMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
    ModUvGuardT<OMesh>::Handle guard;
    decimater.add(quadric);
    if (options.guard_uv) {
      decimater.add(guard);
      decimater.module(guard).setup(uv.data(), options.min_uv_shape);
    }
    if (!decimater.initialize()) throw Error("build_proxy: the OpenMesh decimater did not initialize");
    decimater.decimate_to(target);
  }

  // The survivors, numbered as om.garbage_collection() would number them (without compacting
  // all of the mesh's arrays: only the few survivors are read).
  Decimation out;
  out.survivors = garbage_collection_order(
      n, [&](uint32_t v) { return om.status(OMesh::VertexHandle(int(v))).deleted(); });
  const std::vector<uint32_t> surviving_faces = garbage_collection_order(
      uint32_t(om.n_faces()), [&](uint32_t f) { return om.status(OMesh::FaceHandle(int(f))).deleted(); });
  std::vector<uint32_t> local(n, UINT32_MAX);
  for (uint32_t i = 0; i < out.survivors.size(); ++i) local[out.survivors[i]] = i;
  out.triangles.reserve(surviving_faces.size());
  for (uint32_t f : surviving_faces) {
    glm::uvec3 t;
    int k = 0;
    for (auto vh : om.fv_range(OMesh::FaceHandle(int(f)))) t[k++] = local[vh.idx()];
    out.triangles.push_back(t);
  }
  if (final_quadrics) {
    Quadrics kept(out.survivors.size());
    for (uint32_t i = 0; i < out.survivors.size(); ++i) kept[i] = (*final_quadrics)[out.survivors[i]];
    *final_quadrics = std::move(kept);
  }
  return out;
}

// The tiled first phase (Options::tiles): the mesh reduced by independent decimations of its
// tiles, with their merged quadrics: the vertices that may move keep survivors / n of their
// number, and the seams between tiles stay whole.
struct Reduced {
  Mesh mesh;                       // the survivors' positions and the surviving triangles
  std::vector<glm::dvec2> uv;      // per survivor
  std::vector<uint32_t> original;  // per survivor: its vertex in the full mesh
  Quadrics quadrics;               // per survivor: the quadric merged into it
};

// The automatic tiles per side for a mesh of n vertices: about tile_vertices per tile, 2 .. 64.
uint32_t automatic_tile_side(const Options& options, uint32_t n) {
  const double side = std::round(std::sqrt(double(n) / double(std::max(1u, options.tile_vertices))));
  return uint32_t(std::clamp(side, 2.0, 64.0));
}

// Options::tiles, or the automatic choice.
uint32_t tile_side(const Options& options, uint32_t n) {
  return options.tiles != 0 ? options.tiles : automatic_tile_side(options, n);
}

// `initial` (per vertex; empty: from the triangles) are the quadrics of an earlier round: a
// vertex on a seam between this round's tiles then keeps its own (nothing collapses into it,
// its neighbours stay put), the others their tile's.
Reduced decimate_tiles(const Mesh& mesh, std::span<const glm::dvec2> uv_of,
                       std::span<const OpenMesh::Geometry::Quadricd> initial, const std::vector<char>& locked,
                       const Options& options, uint32_t survivors, uint32_t side) {
  const uint32_t n = uint32_t(mesh.positions.size());
  const uint32_t tiles = side * side;
  // Each triangle's tile: where its uv centroid falls on a side x side grid over the square.
  std::vector<uint32_t> tile_of_face(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3 t = mesh.triangles[f];
    const glm::dvec2 c = (uv_of[t.x] + uv_of[t.y] + uv_of[t.z]) / 3.0;
    const uint32_t i = uint32_t(std::clamp(c.x * side, 0.0, double(side - 1)));
    const uint32_t j = uint32_t(std::clamp(c.y * side, 0.0, double(side - 1)));
    tile_of_face[f] = i + side * j;
  }
  // Seams between tiles: a vertex with triangles in two tiles, and every vertex beside one,
  // stays put in this phase. So a vertex that moves, and every vertex it may move onto, has all
  // of its triangles in its tile: each tile's collapses, legality tests and costs are those the
  // whole mesh would see, and no tile touches another's triangles.
  constexpr uint32_t kMixed = UINT32_MAX - 1, kNoTile = UINT32_MAX;
  std::vector<uint32_t> vertex_tile(n, kNoTile);
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      uint32_t& at = vertex_tile[mesh.triangles[f][k]];
      at = at == kNoTile || at == tile_of_face[f] ? tile_of_face[f] : kMixed;
    }
  std::vector<char> stays(n, 0);
  for (uint32_t v = 0; v < n; ++v) stays[v] = vertex_tile[v] == kMixed || locked[v];
  std::vector<char> seam_neighbour(n, 0);
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (vertex_tile[t[k]] == kMixed) seam_neighbour[t[(k + 1) % 3]] = seam_neighbour[t[(k + 2) % 3]] = 1;
  for (uint32_t v = 0; v < n; ++v) stays[v] = stays[v] || seam_neighbour[v];

  // Per tile: its triangles (in mesh order) and vertices (in order of first use).
  std::vector<std::vector<uint32_t>> faces_of(tiles);
  for (size_t f = 0; f < mesh.triangles.size(); ++f) faces_of[tile_of_face[f]].push_back(uint32_t(f));
  struct TileResult {
    std::vector<uint32_t> vertices;  // tile vertex -> mesh vertex
    Decimation decimation;
    Quadrics quadrics;
  };
  std::vector<TileResult> results(tiles);
  trace("proxy: split into tiles");
  const double keep = double(survivors) / double(n);
  ProgressMeter meter("proxy",
                      "decimating " + std::to_string(n) + " vertices in " + std::to_string(tiles) + " tiles",
                      double(tiles), "tiles", 1);
  std::mutex meter_mutex;
  std::atomic<uint32_t> tiles_done{0};
  std::atomic<bool> refused{false};  // a tile OpenMesh would not build (a pinched vertex): one phase
  // Each thread takes the next tile left (tiles of a scan differ in work); a tile's result
  // depends on the tile only, so not on which thread took it.
  std::atomic<size_t> next_tile{0};
  parallel_for(
      std::min<size_t>(tiles, host_threads()),
      [&](size_t, size_t) {
        std::vector<uint32_t> local(n, UINT32_MAX);
        for (size_t t = next_tile++; t < tiles && !refused; t = next_tile++) {
          TileResult& r = results[t];
          if (faces_of[t].empty()) continue;
          Mesh tile;
          std::vector<glm::dvec2> uv;
          std::vector<uint32_t> tile_locked;
          Quadrics tile_initial;
          for (uint32_t f : faces_of[t]) {
            glm::uvec3 tri;
            for (int k = 0; k < 3; ++k) {
              const uint32_t v = mesh.triangles[f][k];
              if (local[v] == UINT32_MAX) {
                local[v] = uint32_t(r.vertices.size());
                r.vertices.push_back(v);
                tile.positions.push_back(mesh.positions[v]);
                uv.push_back(uv_of[v]);
                if (!initial.empty()) tile_initial.push_back(initial[v]);
                if (stays[v]) tile_locked.push_back(local[v]);
              }
              tri[k] = local[v];
            }
            tile.triangles.push_back(tri);
          }
          for (uint32_t v : r.vertices) local[v] = UINT32_MAX;
          // The vertices that may move keep `keep` of their number (the seams stay on top of it), so
          // every tile's inside reaches the same density, tile_keep x the proxy's.
          const uint32_t count = uint32_t(r.vertices.size()), fixed = uint32_t(tile_locked.size());
          const uint32_t tile_target = std::min(count, fixed + uint32_t(std::ceil(keep * (count - fixed))));
          try {
            r.decimation =
                decimate(tile, uv, tile_locked, {}, options, tile_target, tile_initial, &r.quadrics, false);
          } catch (const TopologyError&) {
            refused = true;
          }
          const std::lock_guard<std::mutex> lock(meter_mutex);
          meter.update(double(++tiles_done));
        }
      },
      1);
  meter.finish(double(tiles_done));
  if (refused) return {};

  // Stitch the tiles: every vertex that survived its tile (a seam vertex survives all of its
  // tiles, and its quadric is the sum of their parts), numbered in mesh order.
  std::vector<char> survived(n, 0);
  Quadrics merged(n);
  for (const TileResult& r : results)
    for (uint32_t i = 0; i < r.decimation.survivors.size(); ++i) {
      const uint32_t v = r.vertices[r.decimation.survivors[i]];
      survived[v] = 1;
      if (initial.empty() || vertex_tile[v] != kMixed) merged[v] += r.quadrics[i];
    }
  if (!initial.empty())
    for (uint32_t v = 0; v < n; ++v)
      if (vertex_tile[v] == kMixed) merged[v] = initial[v];
  Reduced out;
  std::vector<uint32_t> new_index(n, UINT32_MAX);
  for (uint32_t v = 0; v < n; ++v)
    if (survived[v]) {
      new_index[v] = uint32_t(out.original.size());
      out.original.push_back(v);
      out.mesh.positions.push_back(mesh.positions[v]);
      out.uv.push_back(uv_of[v]);
      out.quadrics.push_back(merged[v]);
    }
  // The surviving triangles, tile by tile (the second phase numbers its result itself).
  for (const TileResult& r : results)
    for (const glm::uvec3& t : r.decimation.triangles)
      out.mesh.triangles.push_back(glm::uvec3(new_index[r.vertices[r.decimation.survivors[t.x]]],
                                              new_index[r.vertices[r.decimation.survivors[t.y]]],
                                              new_index[r.vertices[r.decimation.survivors[t.z]]]));
  return out;
}

}  // namespace

uint32_t default_proxy_vertices(uint32_t vertices) {
  return std::min(vertices, std::max<uint32_t>(64, vertices / 100));
}

Proxy build_proxy(const Mesh& mesh, const param::Parameterization& param, const Options& options,
                  StageTimes* times) {
  Stopwatch clock;
  const uint32_t n = uint32_t(mesh.positions.size());
  if (param.uv.size() != n)
    throw InputError("build_proxy: the parameterization has " + std::to_string(param.uv.size()) +
                     " uv for a mesh of " + std::to_string(n) + " vertices (it belongs to another mesh)");
  if (options.target_vertices != 0 && (options.target_vertices < 4 || options.target_vertices > n))
    throw InputError("build_proxy: proxy vertex count " + std::to_string(options.target_vertices) +
                     " is out of range: it must be in [4, " + std::to_string(n) +
                     "] (the mesh's vertex count)");
  if (options.tiles > 64)
    throw InputError("build_proxy: tiles " + std::to_string(options.tiles) + " is out of range [0, 64]");
  const uint32_t target = options.target_vertices ? options.target_vertices : default_proxy_vertices(n);
  std::vector<char> is_locked(n, 0);
  if (options.guard_uv)
    for (uint32_t c : param.corners) is_locked[c] = 1;
  for (uint32_t v : options.locked_vertices) {
    if (v >= n) throw InputError("build_proxy: locked vertex " + std::to_string(v) + " is out of range");
    is_locked[v] = 1;
  }
  if (target < n && options.driver == Driver::openmesh && !options.weld_of.empty())
    throw InputError("build_proxy: a welded proxy (weld_of) needs the lazy_queue driver");
  if (!options.weld_of.empty() && options.weld_of.size() != n)
    throw InputError("build_proxy: weld_of has " + std::to_string(options.weld_of.size()) + " entries for " +
                     std::to_string(n) + " vertices");

  // Large discs: the tiles first, then the whole mesh from their survivors. Cut closed meshes
  // (weld_of) are decimated in one piece: their seam copies' checks see the whole mesh.
  const uint32_t first_phase = uint32_t(std::min<uint64_t>(n, uint64_t(options.tile_keep) * target));
  const bool tiled = options.tiles != 1 && n >= options.tile_min_vertices &&
                     options.driver == Driver::lazy_queue && options.guard_uv && options.weld_of.empty() &&
                     first_phase < n;
  Decimation decimation;
  std::vector<uint32_t> original;  // decimated vertex -> mesh vertex
  uint32_t first_phase_tiles = 1;
  Reduced reduced;
  if (tiled) {
    reduced = decimate_tiles(mesh, param.uv, {}, is_locked, options, first_phase, tile_side(options, n));
    trace("proxy: decimated the tiles");
    // The tiles' survivors are still many (8x the target and the seams; at least a tile's worth):
    // a second tiled round down to tile_keep_second x the target, so the last, whole-mesh phase
    // (one thread) starts from fewer. Its tiles are the automatic ones of the survivors (at least
    // 2 x 2); the same rules as the first. Measured in docs/BENCHMARKS.md "Proxy" (at 1M
    // vertices the proxy as close, the last phase shorter; at 250k the survivors are fewer
    // than a tile and it does not run).
    const uint32_t second = uint32_t(std::min<uint64_t>(n, uint64_t(options.tile_keep_second) * target));
    const uint32_t reduced_n = uint32_t(reduced.original.size());
    if (options.tile_keep_second > 0 && second > target &&
        reduced_n >= std::max<uint64_t>(2 * uint64_t(second), options.tile_vertices)) {
      std::vector<char> reduced_locked(reduced_n, 0);
      for (uint32_t i = 0; i < reduced_n; ++i) reduced_locked[i] = is_locked[reduced.original[i]];
      Reduced again = decimate_tiles(reduced.mesh, reduced.uv, reduced.quadrics, reduced_locked, options,
                                     second, automatic_tile_side(options, reduced_n));
      if (!again.original.empty()) {
        for (uint32_t& v : again.original) v = reduced.original[v];
        reduced = std::move(again);
      }
      trace("proxy: decimated the second round's tiles");
    }
  }
  if (!reduced.original.empty()) {
    std::vector<uint32_t> locked;
    for (uint32_t i = 0; i < reduced.original.size(); ++i)
      if (is_locked[reduced.original[i]]) locked.push_back(i);
    decimation = decimate(reduced.mesh, reduced.uv, locked, {}, options,
                          std::min<uint32_t>(target, uint32_t(reduced.original.size())), reduced.quadrics);
    original = std::move(reduced.original);
    trace("proxy: decimated the whole mesh from the tiles' survivors");
    first_phase_tiles = tile_side(options, n) * tile_side(options, n);
  } else {
    std::vector<uint32_t> locked;
    for (uint32_t v = 0; v < n; ++v)
      if (is_locked[v]) locked.push_back(v);
    decimation = decimate(mesh, param.uv, locked, options.weld_of, options, target);
    original.resize(n);
    for (uint32_t v = 0; v < n; ++v) original[v] = v;
  }

  Proxy proxy;
  proxy.target_vertices = target;
  proxy.first_phase_tiles = first_phase_tiles;
  const uint32_t pn = uint32_t(decimation.survivors.size());
  proxy.mesh.positions.resize(pn);
  proxy.uv.resize(pn);
  proxy.original_vertex.resize(pn);
  std::vector<uint32_t> proxy_of(n, UINT32_MAX);
  for (uint32_t i = 0; i < pn; ++i) {
    const uint32_t v = original[decimation.survivors[i]];
    proxy.original_vertex[i] = v;
    proxy.mesh.positions[i] = mesh.positions[v];
    proxy.uv[i] = param.uv[v];
    proxy_of[v] = i;
  }
  proxy.mesh.triangles = std::move(decimation.triangles);
  for (int k = 0; k < 4; ++k) {
    proxy.corners[k] = proxy_of[param.corners[k]];
    if (proxy.corners[k] == UINT32_MAX && options.guard_uv)
      throw Error("build_proxy: internal: corner " + std::to_string(k) + " was removed");
  }
  for (const glm::uvec3& t : proxy.mesh.triangles) {
    const double a = param::signed_uv_area(proxy.uv, t);
    proxy.uv_area_sum += a;
    if (!(a > 0.0)) ++proxy.flipped;
  }
  add_time(times, "proxy", clock.ms());
  return proxy;
}

}  // namespace meshwave::proxy
