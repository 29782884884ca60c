#include "msp/spline/spline_domain.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"

namespace msp {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;
using OpenMesh::Decimater::ModBaseT;
using OpenMesh::Decimater::ModHandleT;

//! ModQuadricT with a tie-break, priority = quadric error + length_weight · |v0 v1|⁴ (the same
//! units), which orders the collapses where the quadric error vanishes (flat regions: shortest
//! edge first) and hardly changes the order elsewhere (the quadric error of a collapse on a surface
//! of curvature κ grows like κ²|v0 v1|⁶); it also records the largest quadric error performed.
template <class MeshT>
class ModTrackedQuadricT : public OpenMesh::Decimater::ModQuadricT<MeshT> {
 public:
  typedef ModTrackedQuadricT<MeshT> Self;
  typedef ModHandleT<Self> Handle;
  using Quadric = OpenMesh::Decimater::ModQuadricT<MeshT>;
  using CollapseInfo = typename Quadric::CollapseInfo;
  explicit ModTrackedQuadricT(MeshT& mesh) : Quadric(mesh) {}
  const std::string& name() const override {
    static const std::string n("TrackedQuadric");
    return n;
  }
  float collapse_priority(const CollapseInfo& ci) override {
    const float q = Quadric::collapse_priority(ci);
    if (q < 0) return q;  // ILLEGAL_COLLAPSE
    const double l2 = (ci.p1 - ci.p0).sqrnorm();
    return static_cast<float>(q + length_weight * l2 * l2);
  }
  void postprocess_collapse(const CollapseInfo& ci) override {
    // v0's quadric is still readable (deleted elements keep their properties until garbage
    // collection), so this is the error of the collapse just performed.
    max_error = std::max(max_error, static_cast<double>(Quadric::collapse_priority(ci)));
    Quadric::postprocess_collapse(ci);
  }
  double length_weight = 0;
  double max_error = 0;
};

//! Binary module keeping the boundary within max_distance of where it was. Each boundary edge
//! (keyed by the tail of its boundary halfedge, one per boundary vertex of a manifold) remembers
//! the scan boundary vertices collapsed into it; a boundary collapse merges two boundary edges
//! into one and is legal only if every vertex the merged edge stands for — the collapsed vertex
//! and both chains — lies within max_distance of the new segment. So the domain's boundary is
//! within max_distance of every scan boundary vertex (a discrete one-sided Hausdorff bound; a
//! bound rather than the penalty of Garland & Heckbert's boundary planes, §6.1).
template <class MeshT>
class ModBoundaryDeviationT : public ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModBoundaryDeviationT, MeshT, BoundaryDeviation);
  explicit ModBoundaryDeviationT(MeshT& mesh) : Base(mesh, true) { mesh.add_property(chain_); }
  ~ModBoundaryDeviationT() override { Base::mesh().remove_property(chain_); }
  void initialize() override {
    for (auto v : Base::mesh().vertices()) Base::mesh().property(chain_, v).clear();
  }
  float collapse_priority(const CollapseInfo& ci) override {
    const Merge m = merge(ci);
    if (!m.tail.is_valid()) return float(Base::LEGAL_COLLAPSE);  // v0 interior: the boundary stays
    const MeshT& mesh = Base::mesh();
    const OpenMesh::Vec3d a = mesh.point(m.tail), b = mesh.point(m.head);
    auto near = [&](typename MeshT::VertexHandle v) {
      const OpenMesh::Vec3d ab = b - a, p = mesh.point(v);
      const double len2 = ab.sqrnorm();
      const double t = len2 > 0 ? std::clamp(((p - a) | ab) / len2, 0.0, 1.0) : 0.0;
      return (p - (a + t * ab)).sqrnorm() <= max_distance2;
    };
    if (!near(ci.v0)) return float(Base::ILLEGAL_COLLAPSE);
    for (auto c : {m.tail, ci.v0})
      for (int v : mesh.property(chain_, c))
        if (!near(typename MeshT::VertexHandle(v))) return float(Base::ILLEGAL_COLLAPSE);
    return float(Base::LEGAL_COLLAPSE);
  }
  void preprocess_collapse(const CollapseInfo& ci) override {
    const Merge m = merge(ci);
    if (!m.tail.is_valid()) return;
    MeshT& mesh = Base::mesh();
    std::vector<int>& into = mesh.property(chain_, m.tail);
    into.push_back(ci.v0.idx());
    const std::vector<int>& from = mesh.property(chain_, ci.v0);
    into.insert(into.end(), from.begin(), from.end());
  }
  double max_distance2 = 0;  //!< model units²

 private:
  //! The boundary edge tail → head that a boundary collapse of v0 into v1 creates; invalid
  //! handles when v0 is interior (then the boundary does not change).
  struct Merge {
    typename MeshT::VertexHandle tail, head;
  };
  Merge merge(const CollapseInfo& ci) {
    const MeshT& mesh = Base::mesh();
    if (!mesh.is_boundary(ci.v0)) return Merge();
    if (mesh.is_boundary(ci.v0v1))  // boundary runs w → v0 → v1: new edge w → v1
      return {mesh.from_vertex_handle(mesh.prev_halfedge_handle(ci.v0v1)), ci.v1};
    if (mesh.is_boundary(ci.v1v0))  // boundary runs v1 → v0 → x: new edge v1 → x
      return {ci.v1, mesh.to_vertex_handle(mesh.next_halfedge_handle(ci.v1v0))};
    return Merge();  // an interior edge between boundary vertices: refused by the decimater itself
  }
  OpenMesh::VPropHandleT<std::vector<int>> chain_;  //!< per boundary-edge tail: the vertices collapsed into the edge
};

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : "; ") + l;
  return out;
}

//! Refuses what the decimater cannot take (see the precondition in the header).
Topology checked_topology(const TriangleMesh& scan) {
  const Topology topo = compute_topology(scan);
  const ValidationReport report = validate_mesh(scan, topo);
  std::vector<std::string> problems;
  if (report.has_errors() || !report.inconsistent_edges.empty() || !report.isolated_vertices.empty()) {
    for (const std::string& line : report.messages("scan"))
      if (line.find("duplicate vertices") == std::string::npos &&
          line.find("connected components") == std::string::npos)
        problems.push_back(line);
  }
  if (topo.components.size() != 1)
    problems.push_back("scan: " + std::to_string(topo.components.size()) + " connected components (need exactly one)");
  if (!problems.empty()) throw InvalidInput("decimate_to_domain: " + join(problems));
  return topo;
}

//! Per face: the smallest corner angle (degrees) and the aspect ratio (longest edge / its height).
void shape_stats(const TriangleMesh& m, DomainStats& s) {
  s.min_angle_deg = 180.0;
  s.max_aspect_ratio = 0.0;
  for (const Triangle& t : m.triangles) {
    const Vec3 p[3] = {m.points[static_cast<std::size_t>(t[0])], m.points[static_cast<std::size_t>(t[1])],
                       m.points[static_cast<std::size_t>(t[2])]};
    double longest2 = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / std::numbers::pi;
      s.min_angle_deg = std::min(s.min_angle_deg, angle);
      longest2 = std::max(longest2, u.squaredNorm());
    }
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    s.max_aspect_ratio = std::max(s.max_aspect_ratio, twice_area > 0 ? longest2 / twice_area : HUGE_VAL);
  }
  if (m.triangles.empty()) s.min_angle_deg = 0;
}

//! The halfedge collapses (see the file comment) of the scan down to `target` vertices, into out's
//! mesh, scan_vertex, ok, message and collapse stats; diagonal: the scan's.
void collapse_to_target(const TriangleMesh& scan, double diagonal, const DomainOptions& options, std::size_t target,
                        SplineDomain& out) {
  Mesh mesh;
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_face_status();
  mesh.request_face_normals();
  std::vector<Mesh::VertexHandle> vh;
  vh.reserve(scan.n_vertices());
  for (const Vec3& p : scan.points) vh.push_back(mesh.add_vertex(Mesh::Point(p.x(), p.y(), p.z())));
  OpenMesh::VPropHandleT<int> source;
  mesh.add_property(source);
  for (std::size_t v = 0; v < vh.size(); ++v) mesh.property(source, vh[v]) = static_cast<int>(v);
  for (std::size_t f = 0; f < scan.n_faces(); ++f) {
    const Triangle& t = scan.triangles[f];
    if (!mesh.add_face(vh[static_cast<std::size_t>(t[0])], vh[static_cast<std::size_t>(t[1])],
                       vh[static_cast<std::size_t>(t[2])])
             .is_valid())
      throw InvalidInput("decimate_to_domain: OpenMesh refused scan face " + std::to_string(f) +
                         " (a complex edge or vertex the validation did not catch)");
  }
  mesh.update_face_normals();

  OpenMesh::Decimater::DecimaterT<Mesh> decimater(mesh);
  ModTrackedQuadricT<Mesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle normals;
  OpenMesh::Decimater::ModAspectRatioT<Mesh>::Handle aspect;
  ModBoundaryDeviationT<Mesh>::Handle boundary;
  decimater.add(quadric);  // non-binary: the priority
  decimater.module(quadric).length_weight = options.length_weight;
  decimater.add(normals);
  decimater.module(normals).set_max_normal_deviation(options.max_normal_deviation_deg);
  decimater.add(aspect);
  decimater.module(aspect).set_aspect_ratio(static_cast<float>(options.max_aspect_ratio));
  if (std::isfinite(options.max_boundary_deviation) && out.boundary_loops > 0) {
    decimater.add(boundary);
    const double d = options.max_boundary_deviation * diagonal;
    decimater.module(boundary).max_distance2 = d * d;
  }
  if (!decimater.initialize()) throw SolverError("decimate_to_domain: OpenMesh's decimater did not initialise");
  out.stats.collapses = decimater.decimate_to(target);
  out.stats.max_quadric_error = decimater.module(quadric).max_error;
  mesh.garbage_collection();

  out.mesh.points.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Mesh::Point& p = mesh.point(v);
    out.mesh.points.emplace_back(p[0], p[1], p[2]);
    out.scan_vertex.push_back(mesh.property(source, v));
  }
  out.mesh.triangles.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Triangle t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) t[static_cast<std::size_t>(k++)] = v.idx();
    out.mesh.triangles.push_back(t);
  }
  out.ok = out.mesh.n_vertices() == target;
  if (!out.ok) {
    out.message = "the decimater stopped at " + std::to_string(out.mesh.n_vertices()) + " vertices (target " +
                  std::to_string(target) + "): every remaining collapse breaks the link condition or a constraint " +
                  "(normal deviation <= " + format_g(options.max_normal_deviation_deg) +
                  " deg, aspect ratio <= " + format_g(options.max_aspect_ratio);
    if (boundary.is_valid())
      out.message += ", boundary deviation <= " + format_g(options.max_boundary_deviation) + " of the diagonal";
    out.message += ")";
  }
}

//! The collapses keep the topology by construction; check it rather than trust it.
void check_topology_kept(const SplineDomain& out) {
  const Topology after = compute_topology(out.mesh);
  std::vector<std::string> changed;
  if (after.euler_characteristic != out.euler_characteristic)
    changed.push_back("Euler characteristic " + std::to_string(out.euler_characteristic) + " -> " +
                      std::to_string(after.euler_characteristic));
  if (after.boundary_loops.size() != out.boundary_loops)
    changed.push_back("boundary loops " + std::to_string(out.boundary_loops) + " -> " +
                      std::to_string(after.boundary_loops.size()));
  if (after.components.size() != 1) changed.push_back(std::to_string(after.components.size()) + " components");
  if (!after.manifold) changed.push_back("no longer manifold");
  if (!after.inconsistent_edges.empty() || !after.orientable) changed.push_back("no longer consistently oriented");
  if (after.used_vertices != out.mesh.n_vertices()) changed.push_back("unused vertices left");
  if (!changed.empty()) throw InvalidInput("decimate_to_domain: decimation changed the topology: " + join(changed));
}

}  // namespace

bool DomainOptions::is_valid(std::string* why) const {
  std::string w;
  if (target_vertices < 3)
    w = "target_vertices must be at least 3 (got " + std::to_string(target_vertices) + ")";
  else if (!(max_normal_deviation_deg > 0 && max_normal_deviation_deg <= 180))
    w = "max_normal_deviation_deg must be in (0, 180] (got " + format_g(max_normal_deviation_deg) + ")";
  else if (!(max_aspect_ratio > 2.0 / std::sqrt(3.0)))
    w = "max_aspect_ratio must exceed 2/sqrt(3), the equilateral triangle's (got " + format_g(max_aspect_ratio) + ")";
  else if (!(length_weight >= 0 && std::isfinite(length_weight)))
    w = "length_weight must be finite and >= 0 (got " + format_g(length_weight) + ")";
  else if (!(max_boundary_deviation >= 0))
    w = "max_boundary_deviation must be >= 0 (got " + format_g(max_boundary_deviation) + ")";
  if (why) *why = w;
  return w.empty();
}

int minimum_domain_vertices(long chi, std::size_t boundary_loops) {
  if (boundary_loops > 0) return static_cast<int>(std::max<std::size_t>(3, 3 * boundary_loops));
  if (chi == -2) return 10;  // genus 2: Jungerman & Ringel 1980
  return static_cast<int>(std::ceil((7.0 + std::sqrt(49.0 - 24.0 * static_cast<double>(chi))) / 2.0 - 1e-12));
}

PreparedScan prepare_scan(const TriangleMesh& scan) {
  PreparedScan p;
  p.mesh = &scan;
  p.topology = checked_topology(scan);
  p.diagonal = bounding_box_diagonal(scan);
  return p;
}

SplineDomain decimate_to_domain(const TriangleMesh& scan, const DomainOptions& options) {
  const auto start = Clock::now();
  if (std::string why; !options.is_valid(&why)) throw InvalidInput("decimate_to_domain: " + why);
  SplineDomain out = decimate_to_domain(prepare_scan(scan), options);
  out.stats.seconds = seconds_since(start);
  return out;
}

SplineDomain decimate_to_domain(const PreparedScan& prepared, const DomainOptions& options) {
  const auto start = Clock::now();
  if (std::string why; !options.is_valid(&why)) throw InvalidInput("decimate_to_domain: " + why);
  const TriangleMesh& scan = *prepared.mesh;
  const Topology& topo = prepared.topology;
  SplineDomain out;
  out.euler_characteristic = topo.euler_characteristic;
  out.boundary_loops = topo.boundary_loops.size();
  const int needed = minimum_domain_vertices(out.euler_characteristic, out.boundary_loops);
  if (options.target_vertices < needed)
    throw InvalidInput("decimate_to_domain: target_vertices " + std::to_string(options.target_vertices) +
                       " is below the " + std::to_string(needed) +
                       " vertices a triangulation with Euler characteristic " +
                       std::to_string(out.euler_characteristic) + " and " + std::to_string(out.boundary_loops) +
                       " boundary loops needs");
  out.stats.vertices_before = scan.n_vertices();
  out.stats.faces_before = scan.n_faces();
  const auto target = static_cast<std::size_t>(options.target_vertices);

  if (scan.n_vertices() <= target) {
    out.mesh = scan;
    out.scan_vertex.resize(scan.n_vertices());
    for (std::size_t v = 0; v < scan.n_vertices(); ++v) out.scan_vertex[v] = static_cast<int>(v);
    out.unchanged = out.ok = true;
  } else {
    collapse_to_target(scan, prepared.diagonal, options, target, out);
    check_topology_kept(out);
  }
  out.stats.vertices_after = out.mesh.n_vertices();
  out.stats.faces_after = out.mesh.n_faces();
  shape_stats(out.mesh, out.stats);
  out.stats.seconds = seconds_since(start);
  return out;
}

int split_boundary_edges(SplineDomain& domain) {
  TriangleMesh& m = domain.mesh;
  // Directed edge a → b of a face, and the face; a boundary edge's reverse is in no face.
  std::map<std::pair<int, int>, std::size_t> face_of;
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) face_of[{m.triangles[f][k], m.triangles[f][(k + 1) % 3]}] = f;
  std::vector<std::pair<int, int>> boundary;
  for (const auto& [edge, f] : face_of)
    if (!face_of.count({edge.second, edge.first})) boundary.push_back(edge);
  for (const auto& [a, b] : boundary) {
    const std::size_t f = face_of.at({a, b});
    Triangle t = m.triangles[f];
    while (t[0] != a) t = {t[1], t[2], t[0]};  // t = (a, b, c)
    const int c = t[2], mid = static_cast<int>(m.points.size());
    m.points.push_back(0.5 * (m.points[static_cast<std::size_t>(a)] + m.points[static_cast<std::size_t>(b)]));
    domain.scan_vertex.push_back(-1);
    m.triangles[f] = {a, mid, c};
    m.triangles.push_back({mid, b, c});
    face_of.erase({a, b});
    face_of[{a, mid}] = f;
    face_of[{mid, c}] = f;  // (c, a) stays f's
    face_of[{mid, b}] = m.triangles.size() - 1;
    face_of[{b, c}] = m.triangles.size() - 1;
    face_of[{c, mid}] = m.triangles.size() - 1;
  }
  domain.stats.vertices_after = m.points.size();
  domain.stats.faces_after = m.triangles.size();
  shape_stats(m, domain.stats);
  return static_cast<int>(boundary.size());
}

}  // namespace msp
