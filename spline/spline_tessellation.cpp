#include "msp/spline/spline_tessellation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>
#include <tuple>

#include "msp/atlas/charts/rigid_motion.h"
#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

std::string str(int i) { return std::to_string(i); }

//! Index of grid point (j, k) (i = K − j − k) in a row-by-row layout of the triangle grid.
int grid_index(int K, int j, int k) { return k * (K + 1) - k * (k - 1) / 2 + j; }

//! The K² triangles of the grid as grid point triples (i, j, k) → (j, k), counter-clockwise in
//! the corner order (V0, V1, V2).
std::vector<std::array<std::array<int, 2>, 3>> grid_triangles(int K) {
  std::vector<std::array<std::array<int, 2>, 3>> t;
  for (int k = 0; k < K; ++k)
    for (int j = 0; j + k < K; ++j) {
      t.push_back({{{j, k}, {j + 1, k}, {j, k + 1}}});  // (i+1, j, k), (i, j+1, k), (i, j, k+1)
      if (j + k + 2 <= K) t.push_back({{{j + 1, k + 1}, {j, k + 1}, {j + 1, k}}});
    }
  return t;
}

//! Counts output edges by their number of triangles and orientation.
void check_edges(SplineTessellation& out) {
  std::vector<std::array<int, 3>> edges;  // (min, max, +1 if min→max else −1)
  edges.reserve(3 * out.mesh.n_faces());
  for (const Triangle& t : out.mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) ++out.degenerate_triangles;
    for (int c = 0; c < 3; ++c) {
      const int a = t[c], b = t[(c + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), a < b ? 1 : -1});
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
    if (j - i == 1)
      ++out.boundary_edges;
    else if (j - i > 2)
      ++out.non_manifold_edges;
    else if (edges[i][2] == edges[i + 1][2])
      ++out.misoriented_edges;
    i = j;
  }
  out.watertight = out.boundary_edges == 0 && out.non_manifold_edges == 0;
}

}  // namespace

bool SplineTessellationOptions::is_valid(std::string* why) const {
  if (subdivisions >= 1 && subdivisions <= 1024) return true;
  if (why) *why = "subdivisions must be in [1, 1024]";
  return false;
}

SplineTessellation tessellate_spline(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                     const HoleFill* hole, const SplineTessellationOptions& options) {
  return tessellate_spline(static_cast<const SplineSpace&>(space), control, hole, &space.atlas(), options);
}

namespace {

//! The output mesh as it is assembled: vertices shared along domain edges, at domain vertices,
//! along the hole's rays and at its apex, each created by the first face or patch that reaches it
//! (a later one measures the C⁰ gap there).
class Tessellator {
 public:
  Tessellator(const SplineSpace& space, const std::vector<Vec3>& control, int K)
      : space_(space), tri_(space.triangulation()), control_(control), K_(K),
        diag_(std::max(bounding_box_diagonal(control), std::numeric_limits<double>::min())),
        at_vertex_(static_cast<std::size_t>(tri_.n_vertices()), -1),
        at_edge_(static_cast<std::size_t>(tri_.n_edges()) * static_cast<std::size_t>(K - 1), -1),
        cells_(grid_triangles(K)), local_(static_cast<std::size_t>(grid_index(K, 0, K) + 1)) {
    out.subdivisions = K;
  }
  //! The K² triangles of domain face f, uvs from chart 0 of uv_atlas (else the face's uv frame).
  void spline_face(int f, const ChartAtlas* uv_atlas);
  //! The K² triangles of hole patch p (triangle (a, b, P*)), uvs in chart 0 of uv_atlas.
  void hole_patch(const HoleFill& hole, int p, const ChartAtlas& uv_atlas, std::vector<int>& at_ray, int& apex);
  SplineTessellation out;

 private:
  int& edge_slot(int h, int m) {  // point m/K from tail(h) along halfedge h
    const int e = tri_.edge(h);
    const int idx = tri_.edge_halfedge(e) == h ? m : K_ - m;
    return at_edge_[static_cast<std::size_t>(e) * static_cast<std::size_t>(K_ - 1) + static_cast<std::size_t>(idx - 1)];
  }
  int add_vertex(const Vec3& p, const Vec3& n, const TessellationVertexSource& s) {
    out.mesh.points.push_back(p);
    out.normals.push_back(n);
    if (!(n.norm() > 0)) ++out.zero_normals;
    out.source.push_back(s);
    return static_cast<int>(out.mesh.points.size()) - 1;
  }
  //! The shared vertex in `slot`, created from (p, n, s) if missing; otherwise p measures C⁰.
  int shared(int& slot, const Vec3& p, const Vec3& n, const TessellationVertexSource& s) {
    if (slot < 0)
      slot = add_vertex(p, n, s);
    else
      out.max_shared_gap = std::max(out.max_shared_gap, (out.mesh.points[static_cast<std::size_t>(slot)] - p).norm() / diag_);
    return slot;
  }
  //! The K² grid cells of the face or patch whose grid points are in local_, with the chart
  //! coordinates uv_at(j, k) at grid point (j, k).
  template <class UvAt>
  void add_cells(int face, int patch, UvAt&& uv_at) {
    for (const auto& cell : cells_) {
      Triangle t;
      std::array<Vec2, 3> uv;
      for (int c = 0; c < 3; ++c) {
        const int j = cell[static_cast<std::size_t>(c)][0], k = cell[static_cast<std::size_t>(c)][1];
        t[static_cast<std::size_t>(c)] = local_[static_cast<std::size_t>(grid_index(K_, j, k))];
        uv[static_cast<std::size_t>(c)] = uv_at(j, k);
      }
      out.mesh.triangles.push_back(t);
      out.corner_uv.push_back(uv);
      out.triangle_face.push_back(face);
      out.triangle_patch.push_back(patch);
    }
  }
  int hole_vertex(const HoleFill& hole, int p, int j, int k, std::vector<int>& at_ray, int& apex);
  //! Chart coordinates of patch p's (face's) frame → chart 0 of the atlas.
  Eigen::Matrix3d patch_to_central(const HolePatch& patch, int p, const ChartAtlas& uv_atlas) const;

  const SplineSpace& space_;
  const IntrinsicTriangulation& tri_;
  const std::vector<Vec3>& control_;
  int K_;
  double diag_;
  std::vector<int> at_vertex_, at_edge_;
  std::vector<std::array<std::array<int, 2>, 3>> cells_;
  std::vector<int> local_;
};

void Tessellator::spline_face(int f, const ChartAtlas* uv_atlas) {
  const int K = K_;
  std::array<Vec2, 3> uv0 = space_.uv_corners(f);
  if (uv_atlas) {
    const int local = uv_atlas->local_face(0, f);
    if (local < 0) throw InvalidInput("tessellate_spline: domain face " + str(f) + " is not in chart 0");
    uv0 = uv_atlas->charts[0].corner_uv[static_cast<std::size_t>(local)];
  }
  const std::array<int, 3> hs = tri_.face_halfedges(f);
  for (int k = 0; k <= K; ++k)
    for (int j = 0; j + k <= K; ++j) {
      const int i = K - j - k;
      TessellationVertexSource s;
      s.face = f;
      s.barycentric = Eigen::Vector3d(i, j, k) / K;
      const SplinePoint sp = space_.evaluate(control_, f, s.barycentric);
      int& id = local_[static_cast<std::size_t>(grid_index(K, j, k))];
      if (i == K || j == K || k == K) {
        const int corner = i == K ? 0 : j == K ? 1 : 2;
        id = shared(at_vertex_[static_cast<std::size_t>(tri_.tail(hs[static_cast<std::size_t>(corner)]))], sp.position,
                    sp.normal, s);
      } else if (k == 0 || i == 0 || j == 0) {
        const int side = k == 0 ? 0 : i == 0 ? 1 : 2;
        const int m = side == 0 ? j : side == 1 ? k : i;
        id = shared(edge_slot(hs[static_cast<std::size_t>(side)], m), sp.position, sp.normal, s);
      } else {
        id = add_vertex(sp.position, sp.normal, s);
      }
    }
  add_cells(f, -1, [&](int j, int k) {
    return Vec2((double(K - j - k) * uv0[0] + double(j) * uv0[1] + double(k) * uv0[2]) / K);
  });
}

Eigen::Matrix3d Tessellator::patch_to_central(const HolePatch& patch, int p, const ChartAtlas& uv_atlas) const {
  if (patch.chart >= 0) return uv_atlas.transition(patch.chart, 0, patch.edge.face);
  // The face's uv frame → chart 0: the rigid motion matching the face's first edge.
  Eigen::Matrix3d to_central = Eigen::Matrix3d::Identity();
  const int local = uv_atlas.local_face(0, patch.edge.face);
  if (local < 0) throw InvalidInput("tessellate_spline: hole patch " + str(p) + "'s face is not in chart 0");
  const std::array<Vec2, 3> from = space_.uv_corners(patch.edge.face);
  const std::array<Vec2, 3>& to = uv_atlas.charts[0].corner_uv[static_cast<std::size_t>(local)];
  const Vec2 ef = from[1] - from[0], et = to[1] - to[0];
  const Eigen::Matrix2d rot = Eigen::Rotation2Dd(std::atan2(et.y(), et.x()) - std::atan2(ef.y(), ef.x())).toRotationMatrix();
  to_central.topLeftCorner<2, 2>() = rot;
  to_central.topRightCorner<2, 1>() = to[0] - rot * from[0];
  return to_central;
}

//! Grid point (j, k) of hole patch p: the apex, a seam point (the spline's vertex), a point of a
//! ray shared with the neighbouring patch (positioned by the patch where it is t = 0), or an
//! interior point.
int Tessellator::hole_vertex(const HoleFill& hole, int p, int j, int k, std::vector<int>& at_ray, int& apex) {
  const int K = K_, n = hole.n_patches(), i = K - j - k;
  const HolePatch& patch = hole.patches[static_cast<std::size_t>(p)];
  TessellationVertexSource s;
  s.patch = p;
  s.r = double(k) / K;
  s.t = k < K ? double(j) / (K - k) : 0.0;
  if (k == K) return shared(apex, hole.apex, hole.apex_normal, s);
  if (k == 0) {
    const Vec3 q = hole.evaluate(p, s.t, 0);
    if (j == 0) return shared(at_vertex_[static_cast<std::size_t>(patch.edge.vertex_a)], q, Vec3::Zero(), s);
    if (j == K) return shared(at_vertex_[static_cast<std::size_t>(patch.edge.vertex_b)], q, Vec3::Zero(), s);
    return shared(edge_slot(patch.edge.halfedge, K - j), q, Vec3::Zero(), s);
  }
  if (j == 0 || i == 0) {
    const int own = j == 0 ? patch.loop_a : patch.loop_b, before = (own + n - 1) % n;
    int& slot = at_ray[static_cast<std::size_t>(own) * static_cast<std::size_t>(K - 1) + static_cast<std::size_t>(k - 1)];
    if (slot < 0) {
      TessellationVertexSource rs = s;
      rs.patch = own;
      rs.t = 0;
      const Vec3 sum = hole.normal(own, 0, s.r) + hole.normal(before, 1, s.r);
      slot = add_vertex(hole.evaluate(own, 0, s.r), sum.norm() > 0 ? Vec3(sum.normalized()) : Vec3::Zero(), rs);
    }
    return shared(slot, hole.evaluate(p, s.t, s.r), Vec3::Zero(), s);
  }
  return add_vertex(hole.evaluate(p, s.t, s.r), hole.normal(p, s.t, s.r), s);
}

void Tessellator::hole_patch(const HoleFill& hole, int p, const ChartAtlas& uv_atlas, std::vector<int>& at_ray,
                             int& apex) {
  const int K = K_;
  const HolePatch& patch = hole.patches[static_cast<std::size_t>(p)];
  const int h = patch.edge.halfedge;
  if (patch.edge.face < 0 || patch.edge.face >= space_.n_faces() || !space_.in_domain(patch.edge.face) || h < 0 ||
      h >= tri_.n_halfedges() || tri_.face(h) != patch.edge.face)
    throw InvalidInput("tessellate_spline: hole patch " + str(p) + " does not lie on a domain face's halfedge");
  const Eigen::Matrix3d to_central = patch_to_central(patch, p, uv_atlas);
  for (int k = 0; k <= K; ++k)
    for (int j = 0; j + k <= K; ++j) local_[static_cast<std::size_t>(grid_index(K, j, k))] = hole_vertex(hole, p, j, k, at_ray, apex);
  add_cells(-1, p, [&](int j, int k) {
    const double tt = k < K ? double(j) / (K - k) : 0.5;
    return apply_motion(to_central, hole.chart_uv(p, tt, double(k) / K));
  });
}

}  // namespace

SplineTessellation tessellate_spline(const SplineSpace& space, const std::vector<Vec3>& control, const HoleFill* hole,
                                     const ChartAtlas* uv_atlas, const SplineTessellationOptions& options) {
  const auto start = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("tessellate_spline: " + why);
  if (static_cast<int>(control.size()) != space.n_control_points())
    throw InvalidInput("tessellate_spline: " + str(static_cast<int>(control.size())) +
                       " control points for a space of " + str(space.n_control_points()));
  if (hole && hole->n_patches() > 0 && !uv_atlas)
    throw InvalidInput("tessellate_spline: a hole fill needs the atlas its patches live in");
  const int K = options.subdivisions;
  Tessellator tess(space, control, K);
  SplineTessellation& out = tess.out;
  for (int f = 0; f < space.n_faces(); ++f)
    if (space.in_domain(f)) tess.spline_face(f, uv_atlas);
  out.spline_vertices = static_cast<int>(out.mesh.n_vertices());
  out.spline_triangles = static_cast<int>(out.mesh.n_faces());
  if (hole && hole->n_patches() > 0) {
    std::vector<int> at_ray(static_cast<std::size_t>(hole->n_patches()) * static_cast<std::size_t>(K - 1), -1);
    int apex = -1;
    for (int p = 0; p < hole->n_patches(); ++p) tess.hole_patch(*hole, p, *uv_atlas, at_ray, apex);
  }
  out.hole_vertices = static_cast<int>(out.mesh.n_vertices()) - out.spline_vertices;
  out.hole_triangles = static_cast<int>(out.mesh.n_faces()) - out.spline_triangles;
  check_edges(out);
  out.seconds = seconds_since(start);
  return std::move(out);
}

}  // namespace msp
