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

SplineTessellation tessellate_spline(const SplineSpace& space, const std::vector<Vec3>& control, const HoleFill* hole,
                                     const ChartAtlas* uv_atlas, const SplineTessellationOptions& options) {
  const auto start = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("tessellate_spline: " + why);
  if (static_cast<int>(control.size()) != space.n_control_points())
    throw InvalidInput("tessellate_spline: " + str(static_cast<int>(control.size())) +
                       " control points for a space of " + str(space.n_control_points()));
  const IntrinsicTriangulation& tri = space.triangulation();
  if (hole && hole->n_patches() > 0 && !uv_atlas)
    throw InvalidInput("tessellate_spline: a hole fill needs the atlas its patches live in");
  const int K = options.subdivisions;
  const double diag = std::max(bounding_box_diagonal(control), std::numeric_limits<double>::min());
  SplineTessellation out;
  out.subdivisions = K;

  std::vector<int> at_vertex(static_cast<std::size_t>(tri.n_vertices()), -1);
  std::vector<int> at_edge(static_cast<std::size_t>(tri.n_edges()) * static_cast<std::size_t>(K - 1), -1);
  auto edge_slot = [&](int h, int m) -> int& {  // point m/K from tail(h) along halfedge h
    const int e = tri.edge(h);
    const int idx = tri.edge_halfedge(e) == h ? m : K - m;
    return at_edge[static_cast<std::size_t>(e) * static_cast<std::size_t>(K - 1) + static_cast<std::size_t>(idx - 1)];
  };
  auto add_vertex = [&](const Vec3& p, const Vec3& n, const TessellationVertexSource& s) {
    out.mesh.points.push_back(p);
    out.normals.push_back(n);
    if (!(n.norm() > 0)) ++out.zero_normals;
    out.source.push_back(s);
    return static_cast<int>(out.mesh.points.size()) - 1;
  };
  //! The shared vertex in `slot`, created from (p, n, s) if missing; otherwise p measures C⁰.
  auto shared = [&](int& slot, const Vec3& p, const Vec3& n, const TessellationVertexSource& s) {
    if (slot < 0)
      slot = add_vertex(p, n, s);
    else
      out.max_shared_gap =
          std::max(out.max_shared_gap, (out.mesh.points[static_cast<std::size_t>(slot)] - p).norm() / diag);
    return slot;
  };
  const auto cells = grid_triangles(K);
  const int grid_size = grid_index(K, 0, K) + 1;
  std::vector<int> local(static_cast<std::size_t>(grid_size));

  // ---- spline faces ----
  for (int f = 0; f < space.n_faces(); ++f) {
    if (!space.in_domain(f)) continue;
    std::array<Vec2, 3> uv0 = space.uv_corners(f);
    if (uv_atlas) {
      const int local = uv_atlas->local_face(0, f);
      if (local < 0) throw InvalidInput("tessellate_spline: domain face " + str(f) + " is not in chart 0");
      uv0 = uv_atlas->charts[0].corner_uv[static_cast<std::size_t>(local)];
    }
    const std::array<int, 3> hs = tri.face_halfedges(f);
    for (int k = 0; k <= K; ++k)
      for (int j = 0; j + k <= K; ++j) {
        const int i = K - j - k;
        TessellationVertexSource s;
        s.face = f;
        s.barycentric = Eigen::Vector3d(i, j, k) / K;
        const SplinePoint sp = space.evaluate(control, f, s.barycentric);
        int& id = local[static_cast<std::size_t>(grid_index(K, j, k))];
        if (i == K || j == K || k == K) {
          const int corner = i == K ? 0 : j == K ? 1 : 2;
          id = shared(at_vertex[static_cast<std::size_t>(tri.tail(hs[static_cast<std::size_t>(corner)]))], sp.position,
                      sp.normal, s);
        } else if (k == 0 || i == 0 || j == 0) {
          const int side = k == 0 ? 0 : i == 0 ? 1 : 2;
          const int m = side == 0 ? j : side == 1 ? k : i;
          id = shared(edge_slot(hs[static_cast<std::size_t>(side)], m), sp.position, sp.normal, s);
        } else {
          id = add_vertex(sp.position, sp.normal, s);
        }
      }
    for (const auto& cell : cells) {
      Triangle t;
      std::array<Vec2, 3> uv;
      for (int c = 0; c < 3; ++c) {
        const int j = cell[static_cast<std::size_t>(c)][0], k = cell[static_cast<std::size_t>(c)][1];
        t[static_cast<std::size_t>(c)] = local[static_cast<std::size_t>(grid_index(K, j, k))];
        uv[static_cast<std::size_t>(c)] = (double(K - j - k) * uv0[0] + double(j) * uv0[1] + double(k) * uv0[2]) / K;
      }
      out.mesh.triangles.push_back(t);
      out.corner_uv.push_back(uv);
      out.triangle_face.push_back(f);
      out.triangle_patch.push_back(-1);
    }
  }
  out.spline_vertices = static_cast<int>(out.mesh.n_vertices());
  out.spline_triangles = static_cast<int>(out.mesh.n_faces());

  // ---- hole patches: triangle (a, b, P*) ----
  if (hole && hole->n_patches() > 0) {
    const int n = hole->n_patches();
    std::vector<int> at_ray(static_cast<std::size_t>(n) * static_cast<std::size_t>(K - 1), -1);
    int apex = -1;
    for (int p = 0; p < n; ++p) {
      const HolePatch& patch = hole->patches[static_cast<std::size_t>(p)];
      const int h = patch.edge.halfedge;
      if (patch.edge.face < 0 || patch.edge.face >= space.n_faces() || !space.in_domain(patch.edge.face) || h < 0 ||
          h >= tri.n_halfedges() || tri.face(h) != patch.edge.face)
        throw InvalidInput("tessellate_spline: hole patch " + str(p) + " does not lie on a domain face's halfedge");
      Eigen::Matrix3d to_central = Eigen::Matrix3d::Identity();
      if (patch.chart >= 0) {
        to_central = uv_atlas->transition(patch.chart, 0, patch.edge.face);
      } else {  // the face's uv frame → chart 0: the rigid motion matching the face's first edge
        const int local = uv_atlas->local_face(0, patch.edge.face);
        if (local < 0) throw InvalidInput("tessellate_spline: hole patch " + str(p) + "'s face is not in chart 0");
        const std::array<Vec2, 3> from = space.uv_corners(patch.edge.face);
        const std::array<Vec2, 3>& to = uv_atlas->charts[0].corner_uv[static_cast<std::size_t>(local)];
        const Vec2 ef = from[1] - from[0], et = to[1] - to[0];
        const Eigen::Matrix2d rot = Eigen::Rotation2Dd(std::atan2(et.y(), et.x()) - std::atan2(ef.y(), ef.x())).toRotationMatrix();
        to_central.topLeftCorner<2, 2>() = rot;
        to_central.topRightCorner<2, 1>() = to[0] - rot * from[0];
      }
      for (int k = 0; k <= K; ++k)
        for (int j = 0; j + k <= K; ++j) {
          const int i = K - j - k;
          TessellationVertexSource s;
          s.patch = p;
          s.r = double(k) / K;
          s.t = k < K ? double(j) / (K - k) : 0.0;
          int& id = local[static_cast<std::size_t>(grid_index(K, j, k))];
          if (k == K) {
            id = shared(apex, hole->apex, hole->apex_normal, s);
          } else if (k == 0) {  // the seam: the spline's vertices
            const Vec3 q = hole->evaluate(p, s.t, 0);
            if (j == 0)
              id = shared(at_vertex[static_cast<std::size_t>(patch.edge.vertex_a)], q, Vec3::Zero(), s);
            else if (j == K)
              id = shared(at_vertex[static_cast<std::size_t>(patch.edge.vertex_b)], q, Vec3::Zero(), s);
            else
              id = shared(edge_slot(h, K - j), q, Vec3::Zero(), s);
          } else if (j == 0 || i == 0) {  // a shared ray, positioned by the patch where it is t = 0
            const int own = j == 0 ? patch.loop_a : patch.loop_b, before = (own + n - 1) % n;
            int& slot = at_ray[static_cast<std::size_t>(own) * static_cast<std::size_t>(K - 1) +
                               static_cast<std::size_t>(k - 1)];
            if (slot < 0) {
              TessellationVertexSource rs = s;
              rs.patch = own;
              rs.t = 0;
              const Vec3 sum = hole->normal(own, 0, s.r) + hole->normal(before, 1, s.r);
              slot =
                  add_vertex(hole->evaluate(own, 0, s.r), sum.norm() > 0 ? Vec3(sum.normalized()) : Vec3::Zero(), rs);
            }
            id = shared(slot, hole->evaluate(p, s.t, s.r), Vec3::Zero(), s);
          } else {
            id = add_vertex(hole->evaluate(p, s.t, s.r), hole->normal(p, s.t, s.r), s);
          }
        }
      for (const auto& cell : cells) {
        Triangle t;
        std::array<Vec2, 3> uv;
        for (int c = 0; c < 3; ++c) {
          const int j = cell[static_cast<std::size_t>(c)][0], k = cell[static_cast<std::size_t>(c)][1];
          t[static_cast<std::size_t>(c)] = local[static_cast<std::size_t>(grid_index(K, j, k))];
          const double tt = k < K ? double(j) / (K - k) : 0.5;
          uv[static_cast<std::size_t>(c)] = apply_motion(to_central, hole->chart_uv(p, tt, double(k) / K));
        }
        out.mesh.triangles.push_back(t);
        out.corner_uv.push_back(uv);
        out.triangle_face.push_back(-1);
        out.triangle_patch.push_back(p);
      }
    }
  }
  out.hole_vertices = static_cast<int>(out.mesh.n_vertices()) - out.spline_vertices;
  out.hole_triangles = static_cast<int>(out.mesh.n_faces()) - out.spline_triangles;
  check_edges(out);
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace msp
