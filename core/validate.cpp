#include "msp/core/validate.h"

#include "msp/core/tolerances.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace msp {

bool is_degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  if (!a.allFinite() || !b.allFinite() || !c.allFinite()) return false;
  // The corner opposite the longest edge is the origin: the two shorter edges span the
  // triangle, which keeps the cross product's rounding smallest.
  const Vec3 ab = b - a, bc = c - b, ca = a - c;
  const double lab = ab.norm(), lbc = bc.norm(), lca = ca.norm();
  const double longest = std::max({lab, lbc, lca});
  if (!(longest > 0)) return true;  // all three corners at one point
  if (!std::isfinite(longest)) return false;
  Vec3 u, v;
  if (longest == lab) u = -ca, v = bc;       // from c: to a and to b
  else if (longest == lbc) u = ab, v = -ca;  // from a: to b and to c
  else u = bc, v = -ab;                      // from b: to c and to a
  return (u / longest).cross(v / longest).norm() <= tolerance::degenerate_face_altitude;
}

ValidationReport validate_mesh(const TriangleMesh& mesh, const Topology& topology) {
  ValidationReport r;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v)
    if (!mesh.points[v].allFinite()) r.non_finite_vertices.add({static_cast<int>(v)});

  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      r.degenerate_faces.add({static_cast<int>(f)});
      continue;
    }
    const Vec3& a = mesh.points[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh.points[static_cast<std::size_t>(t[1])];
    const Vec3& c = mesh.points[static_cast<std::size_t>(t[2])];
    if (is_degenerate_triangle(a, b, c)) r.degenerate_faces.add({static_cast<int>(f)});
  }

  std::vector<int> order(mesh.n_vertices());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int i, int j) {
    const Vec3 &p = mesh.points[static_cast<std::size_t>(i)], &q = mesh.points[static_cast<std::size_t>(j)];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return i < j;
  };
  std::sort(order.begin(), order.end(), less);
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto i = static_cast<std::size_t>(order[k]), j = static_cast<std::size_t>(order[k - 1]);
    if (mesh.points[i] == mesh.points[j] && mesh.points[i].allFinite()) {
      // order is sorted by index within equal points, so order[k-1] is an earlier copy
      r.duplicate_vertices.add({order[k], order[k - 1]});
    }
  }
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v)
    if (topology.vertex_component[v] < 0) r.isolated_vertices.add({static_cast<int>(v)});

  r.non_manifold_edges = topology.non_manifold_edges;
  r.non_manifold_vertices = topology.non_manifold_vertices;
  r.inconsistent_edges = topology.inconsistent_edges;
  r.non_orientable_components = topology.non_orientable_components;
  r.components = topology.components.size();
  return r;
}

bool ValidationReport::has_errors() const {
  return !non_finite_vertices.empty() || !degenerate_faces.empty() || !non_manifold_edges.empty() ||
         !non_manifold_vertices.empty() || !non_orientable_components.empty();
}

bool ValidationReport::has_repairable() const {
  return !duplicate_vertices.empty() || !isolated_vertices.empty() ||
         (!inconsistent_edges.empty() && non_orientable_components.empty());
}

namespace {

std::string join_examples(const DefectSample& s, const char* kind, const std::vector<int>& source_face) {
  std::string out;
  for (const auto& e : s.examples) {
    if (!out.empty()) out += ", ";
    if (std::string(kind) == "face") {
      const int f = e[0];
      const int file_face = source_face.empty() ? f : source_face[static_cast<std::size_t>(f)];
      out += std::to_string(file_face);
    } else if (std::string(kind) == "edge") {
      out += std::to_string(e[0]) + "-" + std::to_string(e[1]);
    } else {
      out += std::to_string(e[0]);
    }
  }
  if (s.count > s.examples.size()) out += ", ...";
  return out;
}

}  // namespace

std::vector<std::string> ValidationReport::messages(const std::string& path, const std::vector<int>& source_face) const {
  std::vector<std::string> lines;
  auto say = [&](const DefectSample& s, const char* what, const char* kind, const char* severity) {
    if (s.empty()) return;
    static const std::map<std::string, std::string> plural{
        {"vertex", "vertices"}, {"face", "faces"}, {"edge", "edges"}, {"component", "components"}};
    lines.push_back(path + ": " + severity + ": " + std::to_string(s.count) + " " + what + " (" + plural.at(kind) + " " +
                    join_examples(s, kind, source_face) + ")");
  };
  say(non_finite_vertices, "vertices with NaN or infinite coordinates", "vertex", "error");
  say(degenerate_faces, "degenerate faces (coincident or collinear corners)", "face", "error");
  say(non_manifold_edges, "non-manifold edges (more than two faces)", "edge", "error");
  say(non_manifold_vertices, "non-manifold vertices (faces form several fans)", "vertex", "error");
  say(non_orientable_components, "non-orientable components (Moebius-like)", "component", "error");
  const char* orient_severity = non_orientable_components.empty() ? "repairable" : "error";
  say(inconsistent_edges, "edges between inconsistently oriented faces", "edge", orient_severity);
  say(duplicate_vertices, "duplicate vertices (same coordinates as an earlier vertex)", "vertex", "repairable");
  say(isolated_vertices, "isolated vertices (used by no face)", "vertex", "repairable");
  if (components > 1)
    lines.push_back(path + ": warning: " + std::to_string(components) +
                    " connected components (commands that need one surface will refuse it)");
  return lines;
}

}  // namespace msp
