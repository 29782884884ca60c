#include "msp/core/degenerate_repair.h"

#include "msp/core/face_shape.h"
#include "msp/core/tolerances.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace msp {

namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

//! The mesh with vertex-to-face lists that may hold stale entries: every query checks the face.
class LocalMesh {
 public:
  explicit LocalMesh(TriangleMesh& m) : mesh(m), alive(m.n_faces(), 1), at(m.n_vertices()) {
    for (std::size_t f = 0; f < m.n_faces(); ++f)
      for (int v : m.triangles[f]) at[static_cast<std::size_t>(v)].push_back(static_cast<int>(f));
  }
  TriangleMesh& mesh;
  std::vector<char> alive;
  std::vector<std::vector<int>> at;

  const Vec3& p(int v) const { return mesh.points[static_cast<std::size_t>(v)]; }
  const Triangle& tri(int f) const { return mesh.triangles[static_cast<std::size_t>(f)]; }
  bool has(int f, int v) const { const Triangle& t = tri(f); return t[0] == v || t[1] == v || t[2] == v; }
  std::vector<int> faces_at(int v) const {
    std::vector<int> out;
    for (int f : at[static_cast<std::size_t>(v)])
      if (alive[static_cast<std::size_t>(f)] && has(f, v) && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
    return out;
  }
  std::vector<int> faces_on(int a, int b) const {
    std::vector<int> out;
    for (int f : faces_at(a))
      if (has(f, b)) out.push_back(f);
    return out;
  }
  std::vector<int> neighbours(int v) const {
    std::vector<int> out;
    for (int f : faces_at(v))
      for (int w : tri(f))
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  bool on_boundary(int v) const {
    for (int w : neighbours(v))
      if (faces_on(v, w).size() == 1) return true;
    return false;
  }
  Vec3 normal(const Triangle& t) const { return (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])); }
  double area(int f) const { return 0.5 * normal(tri(f)).norm(); }
  //! The corner opposite the edge a-b of face f.
  int third(int f, int a, int b) const {
    for (int w : tri(f))
      if (w != a && w != b) return w;
    return -1;
  }
};

bool flip_cap(LocalMesh& m, int f, int k, DegenerateRepairResult& r) {
  const Triangle t = m.tri(f);
  const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)],
            c = t[static_cast<std::size_t>((k + 2) % 3)];
  const double moved = distance_to_segment(m.p(c), m.p(a), m.p(b));
  std::vector<int> across = m.faces_on(a, b);
  across.erase(std::remove(across.begin(), across.end(), f), across.end());
  if (across.empty()) {  // a cap on the boundary: remove it
    r.removed_area += m.area(f);
    m.alive[static_cast<std::size_t>(f)] = 0;
    ++r.faces_removed;
    r.max_displacement = std::max(r.max_displacement, moved);
    return true;
  }
  if (across.size() != 1) return false;
  const int g = across[0];
  const Triangle& u = m.tri(g);
  int d = -1;
  for (std::size_t j = 0; j < 3; ++j)
    if (u[j] == b && u[(j + 1) % 3] == a) d = u[(j + 2) % 3];
  if (d < 0 || d == c || !m.faces_on(c, d).empty()) return false;  // inconsistent, doubled, or c-d exists
  const Triangle t1{a, d, c}, t2{d, b, c};
  const Vec3 ng = m.normal(u);
  if (m.normal(t1).dot(ng) <= 0 || m.normal(t2).dot(ng) <= 0) return false;
  m.mesh.triangles[static_cast<std::size_t>(f)] = t1;
  m.mesh.triangles[static_cast<std::size_t>(g)] = t2;
  m.at[static_cast<std::size_t>(d)].push_back(f);
  m.at[static_cast<std::size_t>(c)].push_back(g);
  ++r.flips;
  r.max_displacement = std::max(r.max_displacement, moved);
  return true;
}

bool collapse_needle(LocalMesh& m, int p, int q, DegenerateRepairResult& r) {
  const std::vector<int> on_edge = m.faces_on(p, q);
  if (on_edge.empty() || on_edge.size() > 2) return false;
  std::vector<int> far;
  for (int f : on_edge) far.push_back(m.third(f, p, q));
  std::sort(far.begin(), far.end());
  const std::vector<int> np = m.neighbours(p), nq = m.neighbours(q);
  std::vector<int> common;
  std::set_intersection(np.begin(), np.end(), nq.begin(), nq.end(), std::back_inserter(common));
  common.erase(std::remove(common.begin(), common.end(), p), common.end());
  common.erase(std::remove(common.begin(), common.end(), q), common.end());
  if (common != far) return false;  // link condition
  const bool bp = m.on_boundary(p), bq = m.on_boundary(q);
  if (bp && bq && on_edge.size() == 2) return false;  // would pinch the surface
  const int keep = bq && !bp ? q : p, gone = keep == p ? q : p;
  std::vector<std::pair<int, Triangle>> moved;
  for (int f : m.faces_at(gone)) {
    if (std::find(on_edge.begin(), on_edge.end(), f) != on_edge.end()) continue;
    Triangle t = m.tri(f);
    for (int& v : t)
      if (v == gone) v = keep;
    const Vec3 before = m.normal(m.tri(f));
    if (before.squaredNorm() > 0 && m.normal(t).dot(before) < 0) return false;  // a face would turn over
    moved.emplace_back(f, t);
  }
  for (int f : on_edge) {
    r.removed_area += m.area(f);
    m.alive[static_cast<std::size_t>(f)] = 0;
    ++r.faces_removed;
  }
  for (const auto& [f, t] : moved) {
    m.mesh.triangles[static_cast<std::size_t>(f)] = t;
    m.at[static_cast<std::size_t>(keep)].push_back(f);
  }
  ++r.collapses;
  r.max_displacement = std::max(r.max_displacement, (m.p(p) - m.p(q)).norm());
  return true;
}

bool degenerate(const LocalMesh& m, int f) {
  const Triangle& t = m.tri(f);
  return face_is_degenerate(m.p(t[0]), m.p(t[1]), m.p(t[2]));
}

bool fix(LocalMesh& m, int f, DegenerateRepairResult& r) {
  const Triangle t = m.tri(f);
  std::array<double, 3> len{};
  for (std::size_t k = 0; k < 3; ++k) len[k] = (m.p(t[(k + 1) % 3]) - m.p(t[k])).norm();
  const auto longest = static_cast<int>(std::max_element(len.begin(), len.end()) - len.begin());
  const auto shortest = static_cast<int>(std::min_element(len.begin(), len.end()) - len.begin());
  if (!std::isfinite(len[0] + len[1] + len[2])) return false;
  if (len[static_cast<std::size_t>(shortest)] <= tolerance::degenerate_face_altitude * len[static_cast<std::size_t>(longest)])
    return collapse_needle(m, t[static_cast<std::size_t>(shortest)], t[static_cast<std::size_t>((shortest + 1) % 3)], r);
  return flip_cap(m, f, longest, r);
}

}  // namespace

DegenerateRepairResult remove_degenerate_faces(TriangleMesh& mesh) {
  DegenerateRepairResult r;
  LocalMesh m(mesh);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      m.alive[f] = 0;
      ++r.faces_removed;
    }
  }
  // Each operation removes a degenerate face or leaves the mesh as it was; a few sweeps catch
  // the faces that an earlier operation made removable (a needle whose neighbour was a cap).
  for (int sweep = 0; sweep < 16; ++sweep) {
    bool progress = false;
    for (std::size_t f = 0; f < mesh.n_faces(); ++f)
      if (m.alive[f] && degenerate(m, static_cast<int>(f)) && fix(m, static_cast<int>(f), r)) progress = true;
    if (!progress) break;
  }
  std::vector<Triangle> kept;
  kept.reserve(mesh.n_faces());
  for (std::size_t f = 0; f < mesh.n_faces(); ++f)
    if (m.alive[f]) {
      kept.push_back(mesh.triangles[f]);
      if (degenerate(m, static_cast<int>(f))) ++r.remaining;
    }
  mesh.triangles = std::move(kept);
  return r;
}

}  // namespace msp
