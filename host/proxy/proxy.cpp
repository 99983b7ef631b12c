#include "host/proxy/proxy.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
// QuadricT.hh needs OpenMesh's vector traits from the mesh header above.
#include <OpenMesh/Core/Geometry/QuadricT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <cfloat>
#include <limits>
#include <queue>
#include <string>

#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/proxy/locate.h"

namespace meshwave {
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
bool uv_collapse_ok(OMesh& m, OpenMesh::VPropHandleT<glm::dvec2> uv, OMesh::HalfedgeHandle v0v1,
                    double min_shape) {
  const auto v0 = m.from_vertex_handle(v0v1), v1 = m.to_vertex_handle(v0v1);
  const auto fl = m.face_handle(v0v1), fr = m.face_handle(m.opposite_halfedge_handle(v0v1));
  const glm::dvec2 u0 = m.property(uv, v0), u1 = m.property(uv, v1);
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
        p[k] = vh == v0 ? u1 : m.property(uv, vh);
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

  void setup(OpenMesh::VPropHandleT<glm::dvec2> uv, double min_shape) {
    uv_ = uv;
    min_shape_ = min_shape;
  }

  float collapse_priority(const CollapseInfo& ci) override {
    return uv_collapse_ok(Base::mesh(), uv_, ci.v0v1, min_shape_) ? Base::LEGAL_COLLAPSE
                                                                  : Base::ILLEGAL_COLLAPSE;
  }

 private:
  OpenMesh::VPropHandleT<glm::dvec2> uv_;
  double min_shape_ = 1e-9;
};

// The lazy-queue driver (ProxyDriver::lazy_queue): the same cost as ModQuadricT (area-weighted
// plane quadrics, cost (Q0 + Q1)(p1) of collapsing v0 into v1), the same topological tests as
// OpenMesh's is_collapse_ok + BaseDecimaterT::is_collapse_legal, and the uv guard.
class LazyDecimator {
 public:
  LazyDecimator(OMesh& m, OpenMesh::VPropHandleT<glm::dvec2> uv, bool guard, double min_shape)
      : m_(m),
        uv_(uv),
        guard_(guard),
        min_shape_(min_shape),
        q_(m.n_vertices()),
        stamp_(m.n_vertices(), 0),
        tag_(m.n_vertices(), 0),
        live_(m.n_vertices()) {
    for (auto fh : m_.faces()) {
      OMesh::Point p[3];
      OMesh::VertexHandle v[3];
      int k = 0;
      for (auto vh : m_.fv_range(fh)) v[k] = vh, p[k++] = m_.point(vh);
      OpenMesh::Vec3d n = (p[1] - p[0]) % (p[2] - p[0]);
      double area = n.norm();
      if (area > FLT_MIN) {
        n /= area;
        area *= 0.5;
      }
      OpenMesh::Geometry::Quadricd q(n[0], n[1], n[2], -(p[0] | n));
      q *= area;
      for (int i = 0; i < 3; ++i) q_[v[i].idx()] += q;
    }
  }

  // Entries are lower bounds: evaluate() queues a vertex's cheapest collapse without testing
  // it (most entries go stale before they reach the top). A popped untested entry whose
  // collapse is legal is the vertex's cheapest legal collapse, so it is taken; otherwise the
  // vertex is re-queued with its cheapest legal collapse (tested). The collapse order is that
  // of testing every candidate eagerly (except where a cheaper collapse became legal after its
  // vertex was last evaluated: found here, missed there), at a fraction of the legality tests
  // (98k collapses of a 100k-vertex disc: 114k tests, 366k heap entries).
  void decimate_to(size_t target) {
    for (auto vh : m_.vertices()) evaluate(vh);
    size_t alive = m_.n_vertices();
    while (alive > target && !heap_.empty()) {
      const Entry e = heap_.top();
      heap_.pop();
      const OMesh::VertexHandle v0(e.vertex);
      if (m_.status(v0).deleted() || e.stamp != stamp_[e.vertex]) continue;  // stale
      live_[e.vertex].halfedge = -1;  // popped: no live entry until it is queued again
      const OMesh::HalfedgeHandle h(e.halfedge);
      if (!legal(h)) {  // not tested yet, or the neighbourhood changed since it was queued
        evaluate_legal(v0, e.tested ? -1 : e.halfedge);
        continue;
      }
      const OMesh::VertexHandle v1 = m_.to_vertex_handle(h);
      q_[v1.idx()] += q_[v0.idx()];
      m_.collapse(h);
      --alive;
      evaluate(v1);
      for (auto vh : m_.vv_range(v1)) evaluate(vh);
    }
  }

 private:
  // Ordered by quadric cost, then (equal costs, e.g. 0 everywhere on a flat region) by edge
  // length, so flat regions are thinned evenly instead of collapsing into a growing fan.
  struct Entry {
    double cost;
    double length2;
    int vertex;
    uint32_t stamp;
    int halfedge;
    bool tested;  // legality tested when queued (else the entry is a lower bound)
    bool operator>(const Entry& o) const {
      if (cost != o.cost) return cost > o.cost;
      if (length2 != o.length2) return length2 > o.length2;
      return vertex > o.vertex;
    }
  };

  // One outgoing collapse of a vertex: cost, length and its position in circulation order
  // (the last tie-break, as the eager loop had it).
  struct Candidate {
    double cost;
    double length2;
    int order;
    int halfedge;
    bool operator<(const Candidate& o) const {
      if (cost != o.cost) return cost < o.cost;
      if (length2 != o.length2) return length2 < o.length2;
      return order < o.order;
    }
  };

  // Fills candidates_ with v's outgoing collapses; false when v may not move at all.
  bool collect(OMesh::VertexHandle v) {
    candidates_.clear();
    if (m_.status(v).deleted() || m_.status(v).locked()) return false;
    const OpenMesh::Geometry::Quadricd& q0 = q_[v.idx()];
    const OMesh::Point p0 = m_.point(v);
    int order = 0;
    for (auto h : m_.voh_range(v)) {
      const auto v1 = m_.to_vertex_handle(h);
      OpenMesh::Geometry::Quadricd q = q0;
      q += q_[v1.idx()];
      const OMesh::Point& p1 = m_.point(v1);
      candidates_.push_back({q(p1), (p1 - p0).sqrnorm(), order++, h.idx()});
    }
    return true;
  }

  // Queues v's cheapest outgoing collapse, untested (a lower bound of its cheapest legal one).
  // When v's live entry already holds exactly that collapse, nothing is queued (after a
  // collapse most neighbours' cheapest collapse is unchanged; this keeps the heap small).
  void evaluate(OMesh::VertexHandle v) {
    const int i = v.idx();
    if (!collect(v) || candidates_.empty()) {
      ++stamp_[i];
      live_[i].halfedge = -1;
      return;
    }
    const Candidate best = *std::min_element(candidates_.begin(), candidates_.end());
    const Live& live = live_[i];
    if (live.halfedge == best.halfedge && live.cost == best.cost && live.length2 == best.length2) return;
    push(i, best.cost, best.length2, best.halfedge, false);
  }

  void push(int vertex, double cost, double length2, int halfedge, bool tested) {
    const uint32_t s = ++stamp_[vertex];
    live_[vertex] = {cost, length2, halfedge};
    heap_.push({cost, length2, vertex, s, halfedge, tested});
  }

  // Queues v's cheapest legal outgoing collapse (tested in cost order until one passes);
  // `known_illegal` (or -1) was just found illegal and is skipped.
  void evaluate_legal(OMesh::VertexHandle v, int known_illegal) {
    const int i = v.idx();
    ++stamp_[i];
    live_[i].halfedge = -1;
    if (!collect(v)) return;
    std::sort(candidates_.begin(), candidates_.end());
    for (const Candidate& c : candidates_)
      if (c.halfedge != known_illegal && legal(OMesh::HalfedgeHandle(c.halfedge))) {
        push(i, c.cost, c.length2, c.halfedge, true);
        return;
      }
  }

  bool legal(OMesh::HalfedgeHandle h) {
    const auto v0 = m_.from_vertex_handle(h), v1 = m_.to_vertex_handle(h);
    if (m_.status(m_.edge_handle(h)).deleted() || m_.status(v0).deleted() || m_.status(v1).deleted())
      return false;
    if (m_.status(v0).locked()) return false;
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
    // A tetrahedron-like configuration (vl, vr of valence 3 joined by an edge).
    if (has_l && has_r && valence_is_3(vl) && valence_is_3(vr) && m_.find_halfedge(vl, vr).is_valid())
      return false;
    // v0 needs at least 2 incident faces.
    if (m_.cw_rotated_halfedge_handle(m_.cw_rotated_halfedge_handle(h)) == h) return false;
    return !guard_ || uv_collapse_ok(m_, uv_, h, min_shape_);
  }

  bool valence_is_3(OMesh::VertexHandle v) const {
    int count = 0;
    for (auto h : m_.voh_range(v)) {
      (void)h;
      if (++count > 3) return false;
    }
    return count == 3;
  }

  OMesh& m_;
  OpenMesh::VPropHandleT<glm::dvec2> uv_;
  bool guard_;
  double min_shape_;
  std::vector<OpenMesh::Geometry::Quadricd> q_;
  std::vector<uint32_t> stamp_;
  std::vector<uint32_t> tag_;
  uint32_t tag_id_ = 0;
  // Per vertex: the collapse its live (newest, not yet popped) heap entry holds; halfedge -1: none.
  struct Live {
    double cost = 0.0, length2 = 0.0;
    int halfedge = -1;
  };
  std::vector<Live> live_;
  std::vector<Candidate> candidates_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

}  // namespace

uint32_t default_proxy_vertices(uint32_t vertices) {
  return std::min(vertices, std::max<uint32_t>(64, vertices / 100));
}

Proxy build_proxy(const Mesh& mesh, const Parameterization& param, const ProxyOptions& options) {
  Stopwatch clock;
  const uint32_t n = uint32_t(mesh.positions.size());
  if (param.uv.size() != n)
    throw InputError("build_proxy: the parameterization has " + std::to_string(param.uv.size()) +
                     " uv for a mesh of " + std::to_string(n) + " vertices (it belongs to another mesh)");
  if (options.target_vertices != 0 && (options.target_vertices < 4 || options.target_vertices > n))
    throw InputError("build_proxy: proxy vertex count " + std::to_string(options.target_vertices) +
                     " is out of range: it must be in [4, " + std::to_string(n) +
                     "] (the mesh's vertex count)");
  const uint32_t target = options.target_vertices ? options.target_vertices : default_proxy_vertices(n);

  OMesh om;
  om.reserve(n, size_t(n) + mesh.triangles.size(), mesh.triangles.size());
  OpenMesh::VPropHandleT<glm::dvec2> uv_prop;
  OpenMesh::VPropHandleT<uint32_t> index_prop;
  om.add_property(uv_prop);
  om.add_property(index_prop);
  for (uint32_t v = 0; v < n; ++v) {
    const auto vh =
        om.add_vertex(OMesh::Point(mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z));
    om.property(uv_prop, vh) = param.uv[v];
    om.property(index_prop, vh) = v;
  }
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    const auto fh = om.add_face(OMesh::VertexHandle(int(tri.x)), OMesh::VertexHandle(int(tri.y)),
                                OMesh::VertexHandle(int(tri.z)));
    if (!fh.is_valid())
      throw TopologyError(
          "build_proxy: triangle " + std::to_string(t) +
          " makes the mesh non-manifold (OpenMesh refused it); the proxy needs a manifold disc");
  }
  if (options.guard_uv)
    for (uint32_t c : param.corners) om.status(OMesh::VertexHandle(int(c))).set_locked(true);

  if (target < n && options.driver == ProxyDriver::lazy_queue) {
    LazyDecimator decimator(om, uv_prop, options.guard_uv, options.min_uv_shape);
    decimator.decimate_to(target);
    om.garbage_collection();
  } else if (target < n) {
    OpenMesh::Decimater::DecimaterT<OMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
    ModUvGuardT<OMesh>::Handle guard;
    decimater.add(quadric);
    if (options.guard_uv) {
      decimater.add(guard);
      decimater.module(guard).setup(uv_prop, options.min_uv_shape);
    }
    if (!decimater.initialize()) throw Error("build_proxy: the OpenMesh decimater did not initialize");
    decimater.decimate_to(target);
    om.garbage_collection();
  }

  Proxy proxy;
  proxy.target_vertices = target;
  const uint32_t pn = uint32_t(om.n_vertices());
  proxy.mesh.positions.resize(pn);
  proxy.uv.resize(pn);
  proxy.original_vertex.resize(pn);
  std::vector<uint32_t> proxy_of(n, UINT32_MAX);
  for (auto vh : om.vertices()) {
    const uint32_t i = uint32_t(vh.idx());
    const auto p = om.point(vh);
    proxy.mesh.positions[i] = {p[0], p[1], p[2]};
    proxy.uv[i] = om.property(uv_prop, vh);
    proxy.original_vertex[i] = om.property(index_prop, vh);
    proxy_of[proxy.original_vertex[i]] = i;
  }
  proxy.mesh.triangles.reserve(om.n_faces());
  for (auto fh : om.faces()) {
    glm::uvec3 t;
    int k = 0;
    for (auto vh : om.fv_range(fh)) t[k++] = uint32_t(vh.idx());
    proxy.mesh.triangles.push_back(t);
  }
  for (int k = 0; k < 4; ++k) {
    proxy.corners[k] = proxy_of[param.corners[k]];
    if (proxy.corners[k] == UINT32_MAX && options.guard_uv)
      throw Error("build_proxy: internal: corner " + std::to_string(k) + " was removed");
  }
  for (const glm::uvec3& t : proxy.mesh.triangles) {
    const double a = signed_uv_area(proxy.uv, t);
    proxy.uv_area_sum += a;
    if (!(a > 0.0)) ++proxy.flipped;
  }
  proxy.ms = clock.ms();

  if (options.locate_vertices) {
    Stopwatch locate_clock;
    proxy.locations.resize(n);
    proxy.located_by_fallback = locate_points(proxy.locations, param.uv, proxy.uv, proxy.mesh.triangles);
    proxy.locate_ms = locate_clock.ms();
  }
  return proxy;
}

}  // namespace meshwave
