#include "msp/spline/scan_parameterization.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"
#include "msp/core/validate.h"
#include "msp/spline/triangle_bvh.h"

namespace msp {
namespace {

//! Compressed lists: items of key k are items[first[k] .. first[k+1]).
struct Csr {
  std::vector<int> first, items;
  const int* begin(int k) const { return items.data() + first[static_cast<std::size_t>(k)]; }
  const int* end(int k) const { return items.data() + first[static_cast<std::size_t>(k) + 1]; }
};

Csr build_csr(std::size_t keys, const std::vector<std::pair<int, int>>& pairs) {
  Csr c;
  c.first.assign(keys + 1, 0);
  for (const auto& [k, v] : pairs) ++c.first[static_cast<std::size_t>(k) + 1];
  for (std::size_t k = 0; k < keys; ++k) c.first[k + 1] += c.first[k];
  c.items.resize(pairs.size());
  std::vector<int> fill(c.first.begin(), c.first.end() - 1);
  for (const auto& [k, v] : pairs) c.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(k)]++)] = v;
  return c;
}

//! The same lists with repeats removed (each list sorted): a scan edge is listed by both faces.
Csr unique_per_key(Csr c) {
  std::size_t out = 0;
  for (std::size_t k = 0; k + 1 < c.first.size(); ++k) {
    const auto b = c.items.begin() + c.first[k], e = c.items.begin() + c.first[k + 1];
    std::sort(b, e);
    const auto u = std::unique(b, e);
    c.first[k] = static_cast<int>(out);
    for (auto it = b; it != u; ++it) c.items[out++] = *it;
  }
  c.first.back() = static_cast<int>(out);
  c.items.resize(out);
  return c;
}

void check_mesh(const TriangleMesh& m, const char* which) {
  const long nv = static_cast<long>(m.n_vertices());
  for (std::size_t v = 0; v < m.n_vertices(); ++v)
    if (!m.points[v].allFinite())
      throw InvalidInput(std::string("project_scan_onto_domain: ") + which + " vertex " + std::to_string(v) +
                         " has a non-finite coordinate");
  for (std::size_t f = 0; f < m.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.triangles[f][k] < 0 || m.triangles[f][k] >= nv)
        throw InvalidInput(std::string("project_scan_onto_domain: ") + which + " face " + std::to_string(f) +
                           " has vertex index " + std::to_string(m.triangles[f][k]) + " out of range [0, " +
                           std::to_string(nv) + ")");
}

struct DomainFaces {
  std::vector<char> usable;  //!< per face: positive area, distinct corners
  std::vector<Vec3> normal;  //!< per face: unit normal (zero if not usable)
  std::size_t skipped = 0;
  double mean_edge_length = 0;  //!< over the sides of the usable faces
  double diagonal = 0;          //!< of the domain's bounding box
  Csr vertex_faces;
};

//! \throw InvalidInput if no face is usable.
DomainFaces prepare_domain(const TriangleMesh& domain) {
  DomainFaces d;
  const std::size_t nf = domain.n_faces();
  const double diag = bounding_box_diagonal(domain);
  d.diagonal = diag;
  d.usable.assign(nf, 0);
  d.normal.assign(nf, Vec3::Zero());
  double edge_sum = 0;
  std::size_t edge_count = 0;
  std::vector<std::pair<int, int>> vf;
  vf.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& t = domain.triangles[f];
    for (int v : t) vf.emplace_back(v, static_cast<int>(f));
    const Vec3 &a = domain.points[static_cast<std::size_t>(t[0])], &b = domain.points[static_cast<std::size_t>(t[1])],
               &c = domain.points[static_cast<std::size_t>(t[2])];
    const Vec3 n = (b - a).cross(c - a);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || is_degenerate_triangle(a, b, c) || !(n.norm() > 0)) {
      ++d.skipped;
      continue;
    }
    d.usable[f] = 1;
    d.normal[f] = n.normalized();
    edge_sum += (b - a).norm() + (c - b).norm() + (a - c).norm();
    edge_count += 3;
  }
  if (edge_count == 0)
    throw InvalidInput("project_scan_onto_domain: the domain has no face of positive area (" + std::to_string(nf) +
                       " faces)");
  d.mean_edge_length = edge_sum / static_cast<double>(edge_count);
  d.vertex_faces = build_csr(domain.n_vertices(), vf);
  return d;
}

struct ScanNeighbourhood {
  std::vector<Vec3> normal;  //!< per vertex: unit area-weighted normal, or zero
  Csr neighbours;            //!< per vertex: the vertices sharing an edge with it
};

ScanNeighbourhood scan_neighbourhood(const TriangleMesh& scan) {
  ScanNeighbourhood s;
  s.normal.assign(scan.n_vertices(), Vec3::Zero());
  std::vector<std::pair<int, int>> edges;
  edges.reserve(6 * scan.n_faces());
  for (const Triangle& t : scan.triangles) {
    const Vec3& p0 = scan.points[static_cast<std::size_t>(t[0])];
    const Vec3 n =
        (scan.points[static_cast<std::size_t>(t[1])] - p0).cross(scan.points[static_cast<std::size_t>(t[2])] - p0);
    for (int k = 0; k < 3; ++k) {
      s.normal[static_cast<std::size_t>(t[k])] += n;  // |n| = twice the area: area weighting
      if (t[k] != t[(k + 1) % 3]) {
        edges.emplace_back(t[k], t[(k + 1) % 3]);
        edges.emplace_back(t[(k + 1) % 3], t[k]);
      }
    }
  }
  s.neighbours = unique_per_key(build_csr(scan.n_vertices(), edges));
  for (Vec3& n : s.normal) n = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
  return s;
}

//! Faces within a number of rings (faces sharing a vertex) of a set of faces, by breadth-first
//! search with a stamp per face (no clearing between searches).
class FaceRings {
 public:
  FaceRings(const TriangleMesh& domain, const Csr& vertex_faces)
      : domain_(domain), vertex_faces_(vertex_faces), stamp_(domain.n_faces(), 0) {}
  //! Marks and returns the faces within `rings` rings of `sources`.
  const std::vector<int>& within(const std::vector<int>& sources, int rings) {
    ++current_;
    visited_.clear();
    for (int f : sources) visit(f);
    std::size_t layer_begin = 0;
    for (int r = 0; r < rings; ++r) {
      const std::size_t layer_end = visited_.size();
      for (std::size_t i = layer_begin; i < layer_end; ++i)
        for (int v : domain_.triangles[static_cast<std::size_t>(visited_[i])])
          for (const int* g = vertex_faces_.begin(v); g != vertex_faces_.end(v); ++g) visit(*g);
      layer_begin = layer_end;
    }
    return visited_;
  }
  bool marked(int f) const { return stamp_[static_cast<std::size_t>(f)] == current_; }

 private:
  void visit(int f) {
    if (stamp_[static_cast<std::size_t>(f)] == current_) return;
    stamp_[static_cast<std::size_t>(f)] = current_;
    visited_.push_back(f);
  }
  const TriangleMesh& domain_;
  const Csr& vertex_faces_;
  std::vector<unsigned> stamp_;
  unsigned current_ = 0;
  std::vector<int> visited_;
};

bool share_vertex(const Triangle& a, const Triangle& b) {
  for (int x : a)
    for (int y : b)
      if (x == y) return true;
  return false;
}

}  // namespace

const char* to_string(ScanPointStatus s) {
  switch (s) {
    case ScanPointStatus::placed:
      return "placed";
    case ScanPointStatus::reprojected:
      return "reprojected";
    case ScanPointStatus::too_far:
      return "too far";
    case ScanPointStatus::normal_test_failed:
      return "normal test failed";
    case ScanPointStatus::inconsistent:
      return "inconsistent";
  }
  return "?";
}

bool ScanProjectionOptions::is_valid(std::string* why) const {
  std::string w;
  if (!(max_normal_angle_deg > 0 && max_normal_angle_deg <= 180))
    w = "max_normal_angle_deg must be in (0, 180] (got " + format_g(max_normal_angle_deg) + ")";
  else if (max_ring_distance < 0)
    w = "max_ring_distance must be >= 0 (got " + std::to_string(max_ring_distance) + ")";
  else if (!(max_distance_factor > 0))
    w = "max_distance_factor must be > 0 (got " + format_g(max_distance_factor) + ")";
  if (why) *why = w;
  return w.empty();
}

namespace {

//! Whether a scan point with normal n may land on face f: a usable face within the normal angle.
struct FaceTest {
  const DomainFaces& dom;
  bool normal_test;
  double cos_max;
  bool operator()(int f, const Vec3& n) const {
    if (!dom.usable[static_cast<std::size_t>(f)]) return false;
    return !normal_test || n.isZero() || dom.normal[static_cast<std::size_t>(f)].dot(n) > cos_max;
  }
};

//! The consistency pass (see the file comment), on the first pass's faces in out.points.
void consistency_pass(const TriangleMesh& scan, const TriangleMesh& domain, const DomainFaces& dom,
                      const ScanNeighbourhood& sn, const FaceTest& passes, int rings, ScanParameterization& out) {
  const std::size_t nv = scan.n_vertices();
  const std::vector<Vec3>& normal = sn.normal;
  const Csr& neighbours = sn.neighbours;
  const Csr& vertex_faces = dom.vertex_faces;
  FaceRings ring(domain, vertex_faces);
  std::vector<ScanPoint> result = out.points;
  std::vector<int> source, far;
  for (std::size_t v = 0; v < nv; ++v) {
    const int f = out.points[v].face;
    if (f < 0) continue;
    const Triangle& tf = domain.triangles[static_cast<std::size_t>(f)];
    // Neighbours near f without a search: the same face, or (rings >= 1) a face sharing a vertex.
    int near = 0;
    far.clear();
    for (const int* u = neighbours.begin(static_cast<int>(v)); u != neighbours.end(static_cast<int>(v)); ++u) {
      const int g = out.points[static_cast<std::size_t>(*u)].face;
      if (g < 0) continue;
      if (g == f || (rings >= 1 && share_vertex(tf, domain.triangles[static_cast<std::size_t>(g)])))
        ++near;
      else
        far.push_back(g);
    }
    if (far.empty()) continue;
    if (rings >= 2) {
      source.assign(1, f);
      ring.within(source, rings);
      const auto n_far = static_cast<int>(far.size());
      far.erase(std::remove_if(far.begin(), far.end(), [&](int g) { return ring.marked(g); }), far.end());
      near += n_far - static_cast<int>(far.size());
    }
    if (static_cast<int>(far.size()) <= near) continue;
    // Flagged: the majority of its placed neighbours is far. Project again, onto the faces
    // within the rings of those neighbours' faces (f is not among them: it is far from each).
    ++out.flagged;
    std::sort(far.begin(), far.end());
    far.erase(std::unique(far.begin(), far.end()), far.end());
    ScanPoint best;
    best.status = ScanPointStatus::inconsistent;
    for (int g : ring.within(far, rings)) {
      if (!passes(g, normal[v])) continue;
      const Triangle& t = domain.triangles[static_cast<std::size_t>(g)];
      const ClosestPoint c = closest_point_on_triangle(scan.points[v], domain.points[static_cast<std::size_t>(t[0])],
                                                       domain.points[static_cast<std::size_t>(t[1])],
                                                       domain.points[static_cast<std::size_t>(t[2])]);
      if (c.distance <= out.max_distance && c.distance < best.distance) {
        best.face = g;
        best.barycentric = c.barycentric;
        best.distance = c.distance;
        best.status = ScanPointStatus::reprojected;
      }
    }
    result[v] = best;
  }
  out.points = std::move(result);
}

//! The counts and relative distances of the result (diag: the domain's bounding-box diagonal).
void summarise(ScanParameterization& out, const std::vector<char>& excluded_face, double diag) {
  double sum2 = 0;
  for (ScanPoint& p : out.points) {
    if (p.is_placed()) {
      ++out.placed;
      p.in_excluded_face = !excluded_face.empty() && excluded_face[static_cast<std::size_t>(p.face)];
      out.in_excluded += p.in_excluded_face;
      out.reprojected += p.status == ScanPointStatus::reprojected;
      out.max_relative_distance = std::max(out.max_relative_distance, p.distance);
      sum2 += p.distance * p.distance;
    } else {
      ++out.unplaced;
      out.too_far += p.status == ScanPointStatus::too_far;
      out.normal_test_failed += p.status == ScanPointStatus::normal_test_failed;
      out.inconsistent += p.status == ScanPointStatus::inconsistent;
    }
  }
  if (out.placed > 0 && diag > 0) {
    out.max_relative_distance /= diag;
    out.rms_relative_distance = std::sqrt(sum2 / static_cast<double>(out.placed)) / diag;
  }
}

}  // namespace

ScanParameterization project_scan_onto_domain(const TriangleMesh& scan, const TriangleMesh& domain,
                                              const ScanProjectionOptions& options) {
  const auto start = Clock::now();
  if (std::string why; !options.is_valid(&why)) throw InvalidInput("project_scan_onto_domain: " + why);
  if (!options.excluded_face.empty() && options.excluded_face.size() != domain.n_faces())
    throw InvalidInput("project_scan_onto_domain: excluded_face has " + std::to_string(options.excluded_face.size()) +
                       " entries, the domain " + std::to_string(domain.n_faces()) + " faces");
  check_mesh(scan, "scan");
  check_mesh(domain, "domain");
  ScanParameterization out;

  const DomainFaces dom = prepare_domain(domain);
  out.skipped_domain_faces = dom.skipped;
  out.mean_edge_length = dom.mean_edge_length;
  out.max_distance = options.max_distance_factor * out.mean_edge_length;
  const std::vector<char>& usable = dom.usable;
  const TriangleBvh bvh(domain);

  const std::size_t nv = scan.n_vertices();
  const ScanNeighbourhood sn = scan_neighbourhood(scan);
  const std::vector<Vec3>& normal = sn.normal;

  const bool normal_test = options.max_normal_angle_deg < 180;
  const FaceTest passes{dom, normal_test, std::cos(options.max_normal_angle_deg * std::numbers::pi / 180.0)};
  out.timings.setup = seconds_since(start);

  // First pass.
  auto t0 = Clock::now();
  out.points.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3& n = normal[v];
    if (normal_test && n.isZero()) ++out.without_normal;
    ScanPoint& p = out.points[v];
    const ClosestPoint r =
        bvh.closest_point_within(scan.points[v], out.max_distance, [&](int f) { return passes(f, n); });
    if (r.found()) {
      p.face = r.face;
      p.barycentric = r.barycentric;
      p.distance = r.distance;
      p.status = ScanPointStatus::placed;
    } else {
      const bool any = bvh.closest_point_within(scan.points[v], out.max_distance,
                                                [&](int f) { return usable[static_cast<std::size_t>(f)] != 0; })
                           .found();
      p.status = any ? ScanPointStatus::normal_test_failed : ScanPointStatus::too_far;
    }
  }
  out.timings.first_pass = seconds_since(t0);

  // Consistency pass, on the first pass's faces.
  t0 = Clock::now();
  if (options.consistency_pass)
    consistency_pass(scan, domain, dom, sn, passes, options.max_ring_distance, out);
  out.timings.consistency = seconds_since(t0);

  summarise(out, options.excluded_face, dom.diagonal);
  out.timings.total = seconds_since(start);
  return out;
}

}  // namespace msp
