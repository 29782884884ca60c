#include "msp/spline/hole_fill.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;
using Mat32 = Eigen::Matrix<double, 3, 2>;

std::string str(int i) { return std::to_string(i); }

//! Angle between two vectors in degrees (atan2 form: accurate for small angles).
double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

Mat32 jacobian_of(const SplinePoint& p) {
  Mat32 j;
  j.col(0) = p.du;
  j.col(1) = p.dv;
  return j;
}

//! Barycentric coordinates (face corner order) of the point (1−t) a + t b of a hole edge whose
//! domain halfedge is slot c: a is corner c+1, b is corner c.
Eigen::Vector3d edge_barycentric(int corner, double t) {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  b[(corner + 1) % 3] = 1 - t;
  b[corner] = t;
  return b;
}

}  // namespace

bool HoleFillOptions::is_valid(std::string* why) const {
  if (samples >= 2) return true;
  if (why) *why = "samples must be >= 2";
  return false;
}

Vec3 default_hole_apex(const FlatAtlasResult& r, const TriangleMesh& domain_mesh) {
  const int sv = r.atlas.singular_vertex;
  if (sv >= 0) {
    if (static_cast<std::size_t>(sv) >= r.metric.mesh.n_vertices())
      throw InvalidInput("default_hole_apex: singular vertex " + str(sv) + " is not a vertex of the metric's mesh");
    return r.metric.mesh.points[static_cast<std::size_t>(sv)];
  }
  for (const SingularVertexReport& s : r.metric.singular_vertices)
    if (s.star_removed) {
      if (s.vertex < 0 || static_cast<std::size_t>(s.vertex) >= domain_mesh.n_vertices())
        throw InvalidInput("default_hole_apex: the removed singular vertex " + str(s.vertex) +
                           " is not a vertex of the domain mesh (" + str(static_cast<int>(domain_mesh.n_vertices())) +
                           " vertices)");
      return domain_mesh.points[static_cast<std::size_t>(s.vertex)];
    }
  throw InvalidInput("default_hole_apex: the atlas has no singular vertex");
}

HoleBoundary find_hole_boundary(const FlatAtlasResult& r, const TriangleMesh& domain_mesh) {
  HoleBoundary hole;
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  const ChartAtlas& atlas = r.atlas;
  int removed = -1;
  for (const SingularVertexReport& s : r.metric.singular_vertices)
    if (s.star_removed) removed = s.vertex;
  if (atlas.singular_vertex < 0 && removed < 0) return hole;
  if (static_cast<int>(atlas.excluded_face.size()) != tri.n_faces() ||
      static_cast<int>(atlas.face_charts.size()) != tri.n_faces())
    throw InvalidInput("find_hole_boundary: the atlas was not built on the metric's triangulation");
  auto in_domain = [&](int f) { return !atlas.excluded_face[f] && !atlas.face_charts[f].empty(); };
  const int nh = tri.n_halfedges();
  std::vector<char> seam(static_cast<std::size_t>(nh), 0);
  int n_seam = 0, first = -1;
  for (int h = 0; h < nh; ++h) {
    if (!in_domain(tri.face(h))) continue;
    const int tw = tri.twin(h);
    if (tw < 0 ? removed >= 0 : !in_domain(tri.face(tw))) {
      seam[h] = 1, ++n_seam;
      if (first < 0) first = h;
    }
  }
  if (n_seam == 0) throw InvalidInput("find_hole_boundary: the singular vertex's star has no boundary in the domain");
  // Walk with the domain on the left: the next seam halfedge at head(h) is found by turning
  // clockwise around it through domain faces.
  std::vector<int> walk;
  int h = first;
  do {
    walk.push_back(h);
    int g = tri.next(h), guard = 0;
    while (!seam[g]) {
      const int tw = tri.twin(g);
      if (tw < 0 || ++guard > nh)
        throw InvalidInput("find_hole_boundary: turning around vertex " + str(tri.head(h)) + " from seam halfedge " +
                           str(h) + " meets a boundary that is not the hole");
      g = tri.next(tw);
    }
    h = g;
    if (static_cast<int>(walk.size()) > n_seam) throw InvalidInput("find_hole_boundary: the seam walk does not close");
  } while (h != first);
  if (static_cast<int>(walk.size()) != n_seam)
    throw InvalidInput("find_hole_boundary: the hole boundary has more than one loop (" +
                       str(static_cast<int>(walk.size())) + " of " + str(n_seam) +
                       " seam edges in the loop of halfedge " + str(first) + ")");
  std::reverse(walk.begin(), walk.end());  // the hole on the left
  for (int s : walk) {
    HoleEdge e;
    e.face = tri.face(s);
    e.halfedge = s;
    const std::array<int, 3> hs = tri.face_halfedges(e.face);
    e.corner = static_cast<int>(std::find(hs.begin(), hs.end(), s) - hs.begin());
    e.vertex_a = tri.head(s);
    e.vertex_b = tri.tail(s);
    hole.edges.push_back(e);
  }
  hole.star_removed = removed >= 0;
  hole.singular_vertex = hole.star_removed ? removed : atlas.singular_vertex;
  if (hole.star_removed) {  // the loop must be v*'s link in the input mesh
    if (static_cast<std::size_t>(removed) >= domain_mesh.n_vertices())
      throw InvalidInput("find_hole_boundary: the removed singular vertex " + str(removed) +
                         " is not in the domain mesh");
    std::set<int> link;
    for (const Triangle& t : domain_mesh.triangles)
      for (int c = 0; c < 3; ++c)
        if (t[c] == removed) link.insert({t[(c + 1) % 3], t[(c + 2) % 3]});
    for (const HoleEdge& e : hole.edges) {
      const int v = e.vertex_a;
      const int input = v < static_cast<int>(r.metric.input_vertex.size()) ? r.metric.input_vertex[v] : -1;
      if (!link.count(input))
        throw InvalidInput("find_hole_boundary: hole vertex " + str(v) + " (input vertex " + str(input) +
                           ") is not a neighbour of the removed singular vertex " + str(removed) +
                           " in the domain mesh");
    }
  }
  hole.apex = default_hole_apex(r, domain_mesh);
  return hole;
}

// ---- the patch ----

namespace {

//! The seam at t: c(t) from its quadratic Bézier piece, J(t) affine on the piece (exact for the
//! 6-split) and its piecewise-constant derivative.
struct SeamFrame {
  Vec3 c;
  Mat32 j, j_t;
};
//! Edge point (1−t) a + t b of a patch, evaluated on the fill's seam space.
SplinePoint seam_point(const HoleFill& fill, const HolePatch& p, double t) {
  return fill.seam_space->evaluate(fill.seam_control, p.edge.face, edge_barycentric(p.edge.corner, t));
}

SeamFrame seam_frame(const HoleFill& fill, const HolePatch& p, double t) {
  SeamFrame f;
  if (fill.seam_space) {  // evaluated: J' by central differences inside [0, 1]
    const SplinePoint sp = seam_point(fill, p, t);
    f.c = sp.position;
    f.j = jacobian_of(sp);
    constexpr double step = 1e-5;
    const double t0 = std::max(0.0, t - step), t1 = std::min(1.0, t + step);
    f.j_t = (jacobian_of(seam_point(fill, p, t1)) - jacobian_of(seam_point(fill, p, t0))) / (t1 - t0);
    return f;
  }
  const double ts = p.split_t;
  if (t < ts) {
    const double w = t / ts;
    f.c = (1 - w) * (1 - w) * p.seam[0] + 2 * w * (1 - w) * p.seam[1] + w * w * p.seam[2];
    f.j_t = (p.jacobian[1] - p.jacobian[0]) / ts;
    f.j = p.jacobian[0] + t * f.j_t;
  } else {
    const double w = (t - ts) / (1 - ts);
    f.c = (1 - w) * (1 - w) * p.seam[2] + 2 * w * (1 - w) * p.seam[3] + w * w * p.seam[4];
    f.j_t = (p.jacobian[2] - p.jacobian[1]) / (1 - ts);
    f.j = p.jacobian[1] + (t - ts) * f.j_t;
  }
  return f;
}

//! d(t) and d'(t) (HoleDirection).
void cross_direction(const HolePatch& p, HoleDirection mode, double t, const SeamFrame& f, const Vec3& apex, Vec3& d,
                     Vec3& d_t) {
  if (mode == HoleDirection::chart_linear) {
    const Vec2 dir = (1 - t) * p.direction_a + t * p.direction_b;
    d = f.j * dir;
    d_t = f.j_t * dir + f.j * (p.direction_b - p.direction_a);
    return;
  }
  const bool apex_chord = mode == HoleDirection::toward_apex;
  const Vec3 w = apex_chord ? Vec3(apex - f.c) : Vec3((1 - t) * p.tangent_a + t * p.tangent_b);
  const Vec3 w_t = apex_chord ? Vec3(-(f.j * (p.uv_b - p.uv_a))) : Vec3(p.tangent_b - p.tangent_a);
  const Vec3 nr = f.j.col(0).cross(f.j.col(1));
  const Vec3 nr_t = f.j_t.col(0).cross(f.j.col(1)) + f.j.col(0).cross(f.j_t.col(1));
  const double len = nr.norm();
  const Vec3 n = nr / len, n_t = (nr_t - n * n.dot(nr_t)) / len;
  d = w - n * n.dot(w);
  d_t = w_t - n_t * n.dot(w) - n * (n_t.dot(w) + n.dot(w_t));
}

}  // namespace

Vec3 HoleFill::evaluate(int patch, double t, double r, Vec3* dt, Vec3* dr) const {
  if (patch < 0 || patch >= n_patches())
    throw InvalidInput("HoleFill::evaluate: patch " + str(patch) + " out of range (" + str(n_patches()) + " patches)");
  if (surface) return surface->evaluate(patch, t, r, dt, dr);
  const HolePatch& p = patches[static_cast<std::size_t>(patch)];
  const SeamFrame f = seam_frame(*this, p, t);
  Vec3 d, d_t;
  cross_direction(p, direction, t, f, apex, d, d_t);
  const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - apex_normal * apex_normal.transpose();
  const Vec3 m = proj * (apex - f.c);
  const double r2 = r * r, r3 = r2 * r;
  const double h00 = 2 * r3 - 3 * r2 + 1, h10 = r3 - 2 * r2 + r, h01 = -2 * r3 + 3 * r2, h11 = r3 - r2;
  if (dt) {
    const Vec3 c_t = f.j * (p.uv_b - p.uv_a);
    *dt = h00 * c_t + h10 * d_t - h11 * (proj * c_t);
  }
  if (dr) *dr = (6 * r2 - 6 * r) * f.c + (3 * r2 - 4 * r + 1) * d + (6 * r - 6 * r2) * apex + (3 * r2 - 2 * r) * m;
  return h00 * f.c + h10 * d + h01 * apex + h11 * m;
}

Vec3 HoleFill::normal(int patch, double t, double r) const {
  if (r >= 1) return apex_normal;
  Vec3 st, sr;
  evaluate(patch, t, r, &st, &sr);
  const Vec3 n = st.cross(sr);
  return n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
}

Eigen::Vector2d HoleFill::chart_uv(int patch, double t, double r) const {
  if (patch < 0 || patch >= n_patches())
    throw InvalidInput("HoleFill::chart_uv: patch " + str(patch) + " out of range (" + str(n_patches()) + " patches)");
  const HolePatch& p = patches[static_cast<std::size_t>(patch)];
  Vec2 dir = (1 - t) * p.direction_a + t * p.direction_b;
  if (direction != HoleDirection::chart_linear) {  // D(t) = J⁺ d(t), J⁺ = (JᵀJ)⁻¹Jᵀ
    const SeamFrame f = seam_frame(*this, p, t);
    const Vec3 w = direction == HoleDirection::toward_apex ? Vec3(apex - f.c) : Vec3((1 - t) * p.tangent_a + t * p.tangent_b);
    dir = (f.j.transpose() * f.j).inverse() * (f.j.transpose() * w);
  }
  return (1 - t) * p.uv_a + t * p.uv_b + r * dir;
}

namespace {

//! Checks one hole edge against the space; message prefix names it.
void check_edge(const SplineSpace& space, const HoleEdge& e, int i) {
  const IntrinsicTriangulation& tri = space.triangulation();
  const std::string name = "build_hole_fill: hole edge " + str(i);
  if (e.face < 0 || e.face >= space.n_faces() || !space.in_domain(e.face))
    throw InvalidInput(name + ": face " + str(e.face) + " is not a domain face");
  if (e.corner < 0 || e.corner > 2 || tri.face_halfedges(e.face)[static_cast<std::size_t>(e.corner)] != e.halfedge)
    throw InvalidInput(name + ": corner " + str(e.corner) + " of face " + str(e.face) + " is not halfedge " +
                       str(e.halfedge));
  if (tri.head(e.halfedge) != e.vertex_a || tri.tail(e.halfedge) != e.vertex_b)
    throw InvalidInput(name + ": vertices " + str(e.vertex_a) + " -> " + str(e.vertex_b) +
                       " are not head -> tail of halfedge " + str(e.halfedge));
}

//! θ at hole-loop vertex a = head(h_in): the corner angles of the domain fan from face(h_in)
//! clockwise to face(h_out), h_out the domain halfedge of the previous hole edge (tail a).
double domain_angle(const SplineSpace& space, int h_in, int h_out) {
  const IntrinsicTriangulation& tri = space.triangulation();
  double theta = 0;
  int g = tri.next(h_in);
  for (int guard = 0;; ++guard) {
    theta += tri.opposite_angle(tri.next(g));
    if (g == h_out) return theta;
    const int tw = tri.twin(g);
    if (tw < 0 || !space.in_domain(tri.face(tw)) || guard > tri.n_halfedges())
      throw InvalidInput("build_hole_fill: the domain fan at vertex " + str(tri.tail(g)) + " from halfedge " +
                         str(h_in) + " does not reach halfedge " + str(h_out) + " (not one hole loop)");
    g = tri.next(tw);
  }
}

//! The rotation from face(h_in)'s uv frame to face(h_out)'s, composed across the shared edges of
//! the domain fan at a = head(h_in) = tail(h_out) (the walk of domain_angle).
Eigen::Matrix2d fan_rotation(const SplineSpace& space, int h_in, int h_out) {
  const IntrinsicTriangulation& tri = space.triangulation();
  auto slot = [&](int h) {
    const std::array<int, 3> hs = tri.face_halfedges(tri.face(h));
    return static_cast<int>(std::find(hs.begin(), hs.end(), h) - hs.begin());
  };
  double angle = 0;
  int g = tri.next(h_in);
  for (int guard = 0; g != h_out; ++guard) {
    const int tw = tri.twin(g);
    if (tw < 0 || !space.in_domain(tri.face(tw)) || guard > tri.n_halfedges())
      throw InvalidInput("build_hole_fill: the domain fan at vertex " + str(tri.tail(g)) + " does not reach halfedge " +
                         str(h_out));
    const std::array<Vec2, 3> pf = space.uv_corners(tri.face(g)), pg = space.uv_corners(tri.face(tw));
    const int i = slot(g), j = slot(tw);
    const Vec2 ef = pf[static_cast<std::size_t>((i + 1) % 3)] - pf[static_cast<std::size_t>(i)];  // tail(g) → head(g)
    const Vec2 eg = pg[static_cast<std::size_t>(j)] - pg[static_cast<std::size_t>((j + 1) % 3)];  // the same in face(tw)
    angle += std::atan2(eg.y(), eg.x()) - std::atan2(ef.y(), ef.x());
    g = tri.next(tw);
  }
  return Eigen::Rotation2Dd(angle).toRotationMatrix();
}

//! The checks both builds share, and the fill they start from (apex and direction set; empty
//! when the hole is).
HoleFill start_fill(const SplineSpace& space, const std::vector<Vec3>& control, const HoleBoundary& hole,
                    const HoleFillOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("build_hole_fill: " + why);
  if (static_cast<int>(control.size()) != space.n_control_points())
    throw InvalidInput("build_hole_fill: " + str(static_cast<int>(control.size())) + " control points for a space of " +
                       str(space.n_control_points()));
  if (!hole.apex.allFinite()) throw InvalidInput("build_hole_fill: the apex P* is not finite");
  HoleFill fill;
  fill.apex = hole.apex;
  fill.direction = options.direction;
  const int n = static_cast<int>(hole.edges.size());
  for (int i = 0; i < n; ++i) {
    check_edge(space, hole.edges[static_cast<std::size_t>(i)], i);
    if (hole.edges[static_cast<std::size_t>(i)].vertex_b != hole.edges[static_cast<std::size_t>((i + 1) % n)].vertex_a)
      throw InvalidInput("build_hole_fill: hole edge " + str(i) + " ends at vertex " +
                         str(hole.edges[static_cast<std::size_t>(i)].vertex_b) + ", the next one starts elsewhere");
  }
  return fill;
}

//! D_a at hole-loop vertex a: the outgoing hole edge's direction `edge` (a chart or frame
//! holding the face) rotated by π − θ/2 into the hole, scaled so that |J_a D_a| = |P* − c(a)|
//! (sp: the spline at a, differentiated in the same chart).
Vec2 hole_direction(const Vec2& edge, double theta, const SplinePoint& sp, const Vec3& apex, double diag, int vertex) {
  const double reach = (apex - sp.position).norm();
  if (!(reach > 1e-12 * diag)) throw InvalidInput("build_hole_fill: the apex lies on the seam at vertex " + str(vertex));
  const Vec2 delta = Eigen::Rotation2Dd(std::numbers::pi - theta / 2) * edge.normalized();
  const double along = (jacobian_of(sp) * delta).norm();
  if (!(along > 1e-12 * reach))
    throw InvalidInput("build_hole_fill: the spline's Jacobian vanishes toward the hole at vertex " + str(vertex));
  return delta * (reach / along);
}

//! Adds the spline's normals at samples + 1 points of the face's side from corner c
//! (edge_barycentric) to sum, one by one.
void add_seam_normals(Vec3& sum, const SplineSpace& space, const std::vector<Vec3>& control, int face, int c,
                      int samples) {
  for (int k = 0; k <= samples; ++k) sum += space.evaluate(control, face, edge_barycentric(c, double(k) / samples)).normal;
}

//! N from the spline normals summed along the seam (n patches), then the measurements.
void finish_hole_fill(HoleFill& fill, const Vec3& normal_sum, int n, const SplineSpace& space,
                      const std::vector<Vec3>& control, int samples) {
  if (!(normal_sum.norm() > 1e-9 * n * (samples + 1)))
    throw InvalidInput("build_hole_fill: the spline normals along the seam cancel; no apex normal");
  fill.apex_normal = normal_sum.normalized();
  measure_hole_fill(fill, space, control, samples);
}

}  // namespace

HoleFill build_hole_fill(const PowellSabinSpace& space, const std::vector<Vec3>& control, const HoleBoundary& hole,
                         const HoleFillOptions& options) {
  const auto start = Clock::now();
  HoleFill fill = start_fill(space, control, hole, options);
  if (hole.empty()) return fill;
  const double diag = std::max(bounding_box_diagonal(control), std::numeric_limits<double>::min());
  const ChartAtlas& atlas = space.atlas();
  const int n = static_cast<int>(hole.edges.size());

  // D_a per loop position, in a's home chart.
  fill.home_direction.resize(static_cast<std::size_t>(n));
  fill.home_chart.resize(static_cast<std::size_t>(n));
  fill.domain_angle.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const HoleEdge& e = hole.edges[static_cast<std::size_t>(i)];
    const HoleEdge& prev = hole.edges[static_cast<std::size_t>((i + n - 1) % n)];
    const double theta = domain_angle(space, e.halfedge, prev.halfedge);
    const int home = space.home_chart(e.vertex_a);
    const std::array<Vec2, 3> uv = space.corner_uv(e.face, home);
    const Vec2 edge = uv[static_cast<std::size_t>(e.corner)] - uv[static_cast<std::size_t>((e.corner + 1) % 3)];
    const SplinePoint sp = space.evaluate_in_chart(control, e.face, edge_barycentric(e.corner, 0), home);
    fill.home_direction[static_cast<std::size_t>(i)] = hole_direction(edge, theta, sp, hole.apex, diag, e.vertex_a);
    fill.home_chart[static_cast<std::size_t>(i)] = home;
    fill.domain_angle[static_cast<std::size_t>(i)] = theta;
  }

  // Patches in their faces' assembly charts; the apex normal from the seam normals.
  Vec3 normal_sum = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const HoleEdge& e = hole.edges[static_cast<std::size_t>(i)];
    HolePatch p;
    p.edge = e;
    p.chart = space.assembly_chart(e.face);
    p.loop_a = i;
    p.loop_b = (i + 1) % n;
    const int c = e.corner;
    p.split_t = 1 - space.split_parameter(e.face, c);
    const std::array<Vec3, 19> ord = space.ordinates(control, e.face);
    p.seam = {ord[static_cast<std::size_t>((c + 1) % 3)], ord[static_cast<std::size_t>(10 + c)],
              ord[static_cast<std::size_t>(3 + c)], ord[static_cast<std::size_t>(7 + c)],
              ord[static_cast<std::size_t>(c)]};
    const std::array<double, 3> nodes{0.0, p.split_t, 1.0};
    for (int k = 0; k < 3; ++k)
      p.jacobian[static_cast<std::size_t>(k)] =
          jacobian_of(space.evaluate(control, e.face, edge_barycentric(c, nodes[k])));
    const std::array<Vec2, 3> uv = space.corner_uv(e.face, p.chart);
    p.uv_a = uv[static_cast<std::size_t>((c + 1) % 3)];
    p.uv_b = uv[static_cast<std::size_t>(c)];
    auto carried = [&](int loop, int vertex) {
      const Eigen::Matrix3d m = atlas.transition(space.home_chart(vertex), p.chart, e.face);
      return Vec2(m.topLeftCorner<2, 2>() * fill.home_direction[static_cast<std::size_t>(loop)]);
    };
    p.direction_a = carried(p.loop_a, e.vertex_a);
    p.direction_b = carried(p.loop_b, e.vertex_b);
    p.tangent_a = p.jacobian[0] * p.direction_a;
    p.tangent_b = p.jacobian[2] * p.direction_b;
    add_seam_normals(normal_sum, space, control, e.face, c, options.samples);
    fill.patches.push_back(p);
  }
  finish_hole_fill(fill, normal_sum, n, space, control, options.samples);
  fill.seconds = seconds_since(start);
  return fill;
}

void measure_hole_fill(HoleFill& fill, const SplineSpace& space, const std::vector<Vec3>& control, int ns) {
  const int n = fill.n_patches();
  const double diag = std::max(bounding_box_diagonal(control), std::numeric_limits<double>::min());
  fill.hole_gap = fill.hole_normal_jump_deg = fill.internal_gap = fill.internal_normal_jump_deg = 0;
  fill.flipped = fill.samples_against_apex_normal = fill.degenerate_seam_samples = 0;
  for (int i = 0; i < n; ++i) {
    const HolePatch& p = fill.patches[static_cast<std::size_t>(i)];
    for (int k = 0; k <= ns; ++k) {
      const double t = double(k) / ns;
      const SplinePoint sp = space.evaluate(control, p.edge.face, edge_barycentric(p.edge.corner, t));
      Vec3 st, sr;
      const Vec3 s0 = fill.evaluate(i, t, 0, &st, &sr);
      fill.hole_gap = std::max(fill.hole_gap, (s0 - sp.position).norm() / diag);
      const Vec3 pn = st.cross(sr);
      // Where the spline itself has no tangent plane (|du × dv| at rounding level relative to
      // |du||dv|), its normal is noise: such samples are counted, not measured.
      if (sp.du.cross(sp.dv).norm() <= 1e-10 * sp.du.norm() * sp.dv.norm()) {
        ++fill.degenerate_seam_samples;
      } else {
        if (!(pn.norm() > 0) || pn.dot(sp.normal) <= 0) ++fill.flipped;
        fill.hole_normal_jump_deg = std::max(fill.hole_normal_jump_deg, angle_deg(pn, sp.normal));
      }
      for (int q = 1; q < ns; ++q)
        if (!(fill.normal(i, t, double(q) / ns).dot(fill.apex_normal) > 0)) ++fill.samples_against_apex_normal;
    }
    const int next = (i + 1) % n;
    for (int q = 0; q < ns; ++q) {
      const double r = double(q) / ns;
      const Vec3 a = fill.evaluate(i, 1, r), b = fill.evaluate(next, 0, r);
      fill.internal_gap = std::max(fill.internal_gap, (a - b).norm() / diag);
      const Vec3 na = fill.normal(i, 1, r), nb = fill.normal(next, 0, r);
      if (na.norm() > 0 && nb.norm() > 0)
        fill.internal_normal_jump_deg = std::max(fill.internal_normal_jump_deg, angle_deg(na, nb));
    }
  }
}

HoleFill build_hole_fill(const SplineSpace& space, const std::vector<Vec3>& control, const HoleBoundary& hole,
                         const HoleFillOptions& options) {
  if (const auto* ps = dynamic_cast<const PowellSabinSpace*>(&space)) return build_hole_fill(*ps, control, hole, options);
  const auto start = Clock::now();
  HoleFill fill = start_fill(space, control, hole, options);
  if (hole.empty()) return fill;
  fill.seam_space = &space;
  fill.seam_control = control;
  const double diag = std::max(bounding_box_diagonal(control), std::numeric_limits<double>::min());
  const int n = static_cast<int>(hole.edges.size());
  // D_a per loop position, in the uv frame of the outgoing hole edge's face.
  fill.home_direction.resize(static_cast<std::size_t>(n));
  fill.home_chart.assign(static_cast<std::size_t>(n), -1);
  fill.domain_angle.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const HoleEdge& e = hole.edges[static_cast<std::size_t>(i)];
    const HoleEdge& prev = hole.edges[static_cast<std::size_t>((i + n - 1) % n)];
    const double theta = domain_angle(space, e.halfedge, prev.halfedge);
    const std::array<Vec2, 3> uv = space.uv_corners(e.face);
    const Vec2 edge = uv[static_cast<std::size_t>(e.corner)] - uv[static_cast<std::size_t>((e.corner + 1) % 3)];
    const SplinePoint sp = space.evaluate(control, e.face, edge_barycentric(e.corner, 0));
    fill.home_direction[static_cast<std::size_t>(i)] = hole_direction(edge, theta, sp, hole.apex, diag, e.vertex_a);
    fill.domain_angle[static_cast<std::size_t>(i)] = theta;
  }
  Vec3 normal_sum = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const HoleEdge& e = hole.edges[static_cast<std::size_t>(i)];
    const HoleEdge& next = hole.edges[static_cast<std::size_t>((i + 1) % n)];
    HolePatch p;
    p.edge = e;
    p.chart = -1;
    p.loop_a = i;
    p.loop_b = (i + 1) % n;
    p.split_t = 0.5;  // unused: the seam is evaluated
    p.seam.fill(Vec3::Zero());
    const int c = e.corner;
    const std::array<Vec2, 3> uv = space.uv_corners(e.face);
    p.uv_a = uv[static_cast<std::size_t>((c + 1) % 3)];
    p.uv_b = uv[static_cast<std::size_t>(c)];
    p.jacobian[0] = jacobian_of(space.evaluate(control, e.face, edge_barycentric(c, 0)));
    p.jacobian[2] = jacobian_of(space.evaluate(control, e.face, edge_barycentric(c, 1)));
    p.jacobian[1] = 0.5 * (p.jacobian[0] + p.jacobian[2]);
    p.direction_a = fill.home_direction[static_cast<std::size_t>(p.loop_a)];
    p.direction_b = fan_rotation(space, next.halfedge, e.halfedge) * fill.home_direction[static_cast<std::size_t>(p.loop_b)];
    p.tangent_a = p.jacobian[0] * p.direction_a;
    p.tangent_b = p.jacobian[2] * p.direction_b;
    add_seam_normals(normal_sum, space, control, e.face, c, options.samples);
    fill.patches.push_back(p);
  }
  finish_hole_fill(fill, normal_sum, n, space, control, options.samples);
  fill.seconds = seconds_since(start);
  return fill;
}

}  // namespace msp
