#include "msp/spline/powell_sabin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>

#include "msp/atlas/charts/rigid_motion.h"
#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;
using Row9 = Eigen::Matrix<double, 1, 9>;

//! The incenter of the triangle with side lengths opposite its corners.
Vec2 incenter_of(const Vec2& a, const Vec2& b, const Vec2& c, double opp_a, double opp_b, double opp_c) {
  return (opp_a * a + opp_b * b + opp_c * c) / (opp_a + opp_b + opp_c);
}

//! Bernstein weights of a quadratic net (P0, P1, P2, m01, m12, m20) at barycentrics l, and their
//! partial derivatives with respect to l0, l1, l2.
void quadratic_bernstein(const Eigen::Vector3d& l, std::array<double, 6>& w, std::array<std::array<double, 3>, 6>& dw) {
  w = {l[0] * l[0], l[1] * l[1], l[2] * l[2], 2 * l[0] * l[1], 2 * l[1] * l[2], 2 * l[2] * l[0]};
  dw = {{{2 * l[0], 0, 0},
         {0, 2 * l[1], 0},
         {0, 0, 2 * l[2]},
         {2 * l[1], 2 * l[0], 0},
         {0, 2 * l[2], 2 * l[1]},
         {2 * l[2], 0, 2 * l[0]}}};
}

//! Chart positions of the seven split points (V0..V2, R0..R2, Z) of a face.
std::array<Vec2, 7> split_points(const std::array<Vec2, 3>& p, const Eigen::Vector3d& z, const std::array<double, 3>& s) {
  std::array<Vec2, 7> x;
  for (int i = 0; i < 3; ++i) {
    x[i] = p[i];
    x[3 + i] = (1 - s[i]) * p[i] + s[i] * p[(i + 1) % 3];
  }
  x[6] = z[0] * p[0] + z[1] * p[1] + z[2] * p[2];
  return x;
}

//! Indices of a mini-triangle's three vertices among the seven split points.
std::array<int, 3> mini_vertices(int mini) {
  const int i = mini / 2;
  if (mini % 2 == 0) return {i, 3 + i, 6};
  return {3 + i, (i + 1) % 3, 6};
}

}  // namespace

bool PowellSabinOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (triangle_orientations < 3) return fail("triangle_orientations must be >= 3");
  if (!(triangle_margin >= 0 && triangle_margin < 0.1)) return fail("triangle_margin must be in [0, 0.1)");
  return true;
}

PowellSabinSpace::PowellSabinSpace(const IntrinsicTriangulation& tri, const ChartAtlas& atlas,
                                   const PowellSabinOptions& options)
    : tri_(&tri), atlas_(&atlas) {
  const auto start = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("PowellSabinSpace: " + why);
  if (atlas.model != MotionModel::rigid)
    throw InvalidInput("PowellSabinSpace: the atlas must be affine (rigid model), not projective");
  const int nf = tri.n_faces(), nv = tri.n_vertices();
  if (static_cast<int>(atlas.excluded_face.size()) != nf || static_cast<int>(atlas.face_charts.size()) != nf)
    throw InvalidInput("PowellSabinSpace: the atlas was not built on this triangulation");

  in_domain_.assign(nf, 0);
  for (int f = 0; f < nf; ++f) in_domain_[f] = !atlas.excluded_face[f] && !atlas.face_charts[f].empty();
  n_domain_faces_ = static_cast<int>(std::count(in_domain_.begin(), in_domain_.end(), 1));

  // Incenters (barycentrics from the side lengths: z_k ∝ the side opposite corner k).
  incenter_.assign(nf, Eigen::Vector3d::Constant(1.0 / 3));
  for (int f = 0; f < nf; ++f) {
    const std::array<int, 3> hs = tri.face_halfedges(f);
    Eigen::Vector3d z;
    for (int k = 0; k < 3; ++k) z[k] = tri.length(tri.edge(hs[(k + 1) % 3]));
    incenter_[f] = z / z.sum();
  }
  // Edge split parameters by unfolding each interior domain edge's diamond.
  split_.assign(nf, {0.5, 0.5, 0.5});
  for (int f = 0; f < nf; ++f) {
    if (!in_domain_[f]) continue;
    const std::array<int, 3> hs = tri.face_halfedges(f);
    for (int i = 0; i < 3; ++i) {
      const int h = hs[i], t = tri.twin(h);
      if (t < 0 || !in_domain_[tri.face(t)]) continue;
      const double l = tri.length(tri.edge(h));
      const double ac = tri.length(tri.edge(tri.prev(h))), bc = tri.length(tri.edge(tri.next(h)));
      const double ad = tri.length(tri.edge(tri.next(t))), bd = tri.length(tri.edge(tri.prev(t)));
      const Vec2 a(0, 0), b(l, 0), c = triangle_apex(l, ac, bc, 1), d = triangle_apex(l, ad, bd, -1);
      const Vec2 z1 = incenter_of(a, b, c, bc, ac, l), z2 = incenter_of(a, b, d, bd, ad, l);
      const double x = z1.x() + (z2.x() - z1.x()) * z1.y() / (z1.y() - z2.y());
      const double s = x / l;
      if (!(s > 0 && s < 1))
        throw InvalidInput("PowellSabinSpace: edge " + std::to_string(tri.edge(h)) +
                           ": the incenters' segment does not cross the edge inside (degenerate triangle; s = " +
                           format_g(s) + ", sides " + format_g(l) + " " + format_g(ac) + " " + format_g(bc) + " | " +
                           format_g(ad) + " " + format_g(bd) + "; " + std::to_string(tri.n_degenerate_faces()) + " degenerate faces)");
      split_[f][i] = s;
    }
  }

  // Domain vertices, outgoing halfedges.
  out_.assign(nv, {});
  for (int h = 0; h < tri.n_halfedges(); ++h) out_[tri.tail(h)].push_back(h);
  vertex_slot_.assign(nv, -1);
  for (int v = 0; v < nv; ++v)
    for (int h : out_[v])
      if (in_domain_[tri.face(h)]) {
        vertex_slot_[v] = static_cast<int>(domain_vertex_.size());
        domain_vertex_.push_back(v);
        break;
      }

  face_frame_ = face_frames(tri);
  star_motion_ = develop_stars(tri, in_domain_, face_frame_, out_, "PowellSabinSpace").motion;

  // Home charts (atlas): the star chart centred at v, else the central chart; checked below.
  home_chart_.assign(nv, -1);
  for (int v : domain_vertex_) home_chart_[v] = 0;
  for (std::size_t c = 0; c < atlas.charts.size(); ++c)
    for (int v : atlas.charts[c].centre_vertices)
      if (vertex_slot_[v] >= 0) home_chart_[v] = static_cast<int>(c);

  star_ps_triangle_.assign(nv, {});
  ps_triangle_.assign(nv, {});
  for (int v : domain_vertex_) {
    star_ps_triangle_[v] = smallest_equilateral_triangle(ps_points(v), options.triangle_orientations, options.triangle_margin);
    const Eigen::Matrix3d m = star_to_home_chart(v);  // throws if the home chart misses a star face
    for (int j = 0; j < 3; ++j) ps_triangle_[v][j] = apply_motion(m, star_ps_triangle_[v][j]);
  }

  assembly_chart_.assign(nf, -1);
  chart_rotation_.assign(nf, Eigen::Matrix2d::Identity());
  bezier_.assign(nf, FaceBezierMap{});
  for (int f = 0; f < nf; ++f) {
    if (!in_domain_[f]) continue;
    assembly_chart_[f] = atlas.face_charts[f].front()[0];
    const std::array<Vec2, 3> c = corner_uv(f, assembly_chart_[f]);
    const double angle = std::atan2((c[1] - c[0]).y(), (c[1] - c[0]).x());
    chart_rotation_[f] << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    std::array<std::array<Vec2, 3>, 3> q;
    const std::array<int, 3> hs = tri.face_halfedges(f);
    for (int i = 0; i < 3; ++i) {
      const StarMotion& m = star_motion_[hs[i]];
      for (int j = 0; j < 3; ++j) q[i][j] = m.rotation.transpose() * (star_ps_triangle_[tri.tail(hs[i])][j] - m.translation);
    }
    bezier_[f] = assemble_bezier_map(face_frame_[f], q, incenter_[f], split_[f]);
  }
  seconds = seconds_since(start);
}

std::array<Vec2, 3> PowellSabinSpace::star_corner_uv(int h) const {
  const StarMotion& m = star_motion_[h];
  const std::array<Vec2, 3>& p = face_frame_[tri_->face(h)];
  return {m.rotation * p[0] + m.translation, m.rotation * p[1] + m.translation, m.rotation * p[2] + m.translation};
}

std::vector<Vec2> PowellSabinSpace::ps_points(int v) const {
  const IntrinsicTriangulation& tri = *tri_;
  std::vector<Vec2> pts;
  if (vertex_slot_[v] < 0) return pts;
  pts.push_back(Vec2::Zero());  // v is the origin of its star frame
  for (int h : out_[v]) {
    if (!in_domain_[tri.face(h)]) continue;
    const int f = tri.face(h);
    const std::array<int, 3> hs = tri.face_halfedges(f);
    const int i = static_cast<int>(std::find(hs.begin(), hs.end(), h) - hs.begin());
    const std::array<Vec2, 3> p = star_corner_uv(h);
    const std::array<Vec2, 7> x = split_points(p, incenter_[f], split_[f]);
    pts.push_back(0.5 * (p[i] + x[3 + i]));            // toward R_i
    pts.push_back(0.5 * (p[i] + x[3 + (i + 2) % 3]));  // toward R_{i−1}
    pts.push_back(0.5 * (p[i] + x[6]));                // toward Z
  }
  return pts;
}

Eigen::Matrix3d PowellSabinSpace::star_to_home_chart(int v) const {
  const IntrinsicTriangulation& tri = *tri_;
  const int chart = home_chart_[v];
  const AtlasChart& c = atlas_->charts[chart];
  const double tol = 1e-9 * std::max(c.diameter, atlas_->layout_diameter);
  // 2D Procrustes (rotation + translation) from the star frame to the home chart over the star's
  // corners; v must have one position there (its star glued around it).
  std::vector<Vec2> from, to;
  for (int h : out_[v]) {
    if (!in_domain_[tri.face(h)]) continue;
    const int f = tri.face(h);
    const int local = atlas_->local_face(chart, f);
    if (local < 0)
      throw InvalidInput("PowellSabinSpace: vertex " + std::to_string(v) + ": its home chart " +
                         std::to_string(chart) + " does not contain face " + std::to_string(f) + " of its star");
    const std::array<int, 3> hs = tri.face_halfedges(f);
    const int i = static_cast<int>(std::find(hs.begin(), hs.end(), h) - hs.begin());
    const std::array<Vec2, 3>& q = c.corner_uv[local];
    if (!to.empty() && (q[i] - to.front()).norm() > tol)
      throw InvalidInput("PowellSabinSpace: vertex " + std::to_string(v) + " has two positions in its home chart " +
                         std::to_string(chart) + " (its star is not glued there)");
    const std::array<Vec2, 3> p = star_corner_uv(h);
    for (int k = 0; k < 3; ++k) from.push_back(p[(i + k) % 3]), to.push_back(q[(i + k) % 3]);
  }
  Vec2 cf = Vec2::Zero(), ct = Vec2::Zero();
  for (std::size_t k = 0; k < from.size(); ++k) cf += from[k], ct += to[k];
  cf /= static_cast<double>(from.size()), ct /= static_cast<double>(to.size());
  double dot = 0, cross = 0;
  for (std::size_t k = 0; k < from.size(); ++k) {
    const Vec2 a = from[k] - cf, b = to[k] - ct;
    dot += a.dot(b), cross += a.x() * b.y() - a.y() * b.x();
  }
  const double angle = std::atan2(cross, dot);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  m.topRightCorner<2, 1>() = ct - m.topLeftCorner<2, 2>() * cf;
  return m;
}

std::array<int, 9> PowellSabinSpace::face_controls(int face) const {
  const std::array<int, 3> hs = tri_->face_halfedges(face);
  std::array<int, 9> c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[3 * i + j] = control_index(tri_->tail(hs[i]), j);
  return c;
}

std::array<Vec2, 3> PowellSabinSpace::corner_uv(int face, int chart) const {
  if (chart < 0) chart = assembly_chart_[face];
  const int local = atlas_->local_face(chart, face);
  if (local < 0)
    throw InvalidInput("PowellSabinSpace: face " + std::to_string(face) + " is not in chart " + std::to_string(chart));
  return atlas_->charts[chart].corner_uv[local];
}

std::array<Vec2, 3> PowellSabinSpace::mini_triangle_uv(int face, int mini, int chart) const {
  const std::array<Vec2, 7> x =
      split_points(chart < 0 ? face_frame_[face] : corner_uv(face, chart), incenter_[face], split_[face]);
  const std::array<int, 3> v = mini_vertices(mini);
  return {x[v[0]], x[v[1]], x[v[2]]};
}

FaceBezierMap PowellSabinSpace::bezier_map(int face, int chart) const {
  if (chart < 0) return bezier_[face];
  const std::array<int, 3> hs = tri_->face_halfedges(face);
  // Each corner's PS triangle carried into this chart through the atlas transition.
  std::array<std::array<Vec2, 3>, 3> q;
  for (int i = 0; i < 3; ++i) {
    const int v = tri_->tail(hs[i]);
    const Eigen::Matrix3d m = atlas_->transition(home_chart_[v], chart, face);
    for (int j = 0; j < 3; ++j) q[i][j] = apply_motion(m, ps_triangle_[v][j]);
  }
  return assemble_bezier_map(corner_uv(face, chart), q, incenter_[face], split_[face]);
}

FaceBezierMap assemble_bezier_map(const std::array<Vec2, 3>& p, const std::array<std::array<Vec2, 3>, 3>& q,
                                  const Eigen::Vector3d& z, const std::array<double, 3>& s) {
  const std::array<Vec2, 7> x = split_points(p, z, s);
  FaceBezierMap map;
  auto tangent = [&](int ordinate, int corner, const Vec2& point) {
    const Eigen::Vector3d beta = barycentric_in(q[corner], point);
    for (int j = 0; j < 3; ++j) map.matrix(ordinate, 3 * corner + j) = beta[j];
  };
  for (int i = 0; i < 3; ++i) {
    const int n = (i + 1) % 3;
    tangent(i, i, p[i]);
    tangent(7 + i, i, 0.5 * (p[i] + x[3 + i]));   // mid(V_i, R_i)
    tangent(10 + i, n, 0.5 * (x[3 + i] + p[n]));  // mid(R_i, V_{i+1})
    tangent(13 + i, i, 0.5 * (p[i] + x[6]));      // mid(V_i, Z)
  }
  for (int i = 0; i < 3; ++i) {
    const int n = (i + 1) % 3;
    map.matrix.row(3 + i) = (1 - s[i]) * map.matrix.row(7 + i) + s[i] * map.matrix.row(10 + i);
    map.matrix.row(16 + i) = (1 - s[i]) * map.matrix.row(13 + i) + s[i] * map.matrix.row(13 + n);
  }
  map.matrix.row(6) = z[0] * map.matrix.row(13) + z[1] * map.matrix.row(14) + z[2] * map.matrix.row(15);
  return map;
}

namespace {

//! Weights (and chart derivatives) of the nine control points at a point, from a face's map.
void basis_from_map(const FaceBezierMap& map, const std::array<Vec2, 3>& p, const Eigen::Vector3d& z,
                    const std::array<double, 3>& s, const Eigen::Vector3d& barycentric, std::array<double, 9>& w,
                    std::array<double, 9>& du, std::array<double, 9>& dv) {
  const MiniTrianglePoint mp = locate_in_split(z, s, barycentric);
  const std::array<int, 6> net = mini_triangle_net(mp.mini);
  const std::array<Vec2, 7> x = split_points(p, z, s);
  const std::array<int, 3> mv = mini_vertices(mp.mini);
  const Eigen::Matrix<double, 3, 2> grad = barycentric_gradients({x[mv[0]], x[mv[1]], x[mv[2]]});
  std::array<double, 6> b{};
  std::array<std::array<double, 3>, 6> db{};
  quadratic_bernstein(mp.barycentric, b, db);
  Row9 rw = Row9::Zero(), ru = Row9::Zero(), rv = Row9::Zero();
  for (int n = 0; n < 6; ++n) {
    const auto row = map.matrix.row(net[n]);
    rw += b[n] * row;
    const double gu = db[n][0] * grad(0, 0) + db[n][1] * grad(1, 0) + db[n][2] * grad(2, 0);
    const double gv = db[n][0] * grad(0, 1) + db[n][1] * grad(1, 1) + db[n][2] * grad(2, 1);
    ru += gu * row;
    rv += gv * row;
  }
  for (int m = 0; m < 9; ++m) w[m] = rw[m], du[m] = ru[m], dv[m] = rv[m];
}

SplinePoint combine(const std::array<int, 9>& control, const std::array<double, 9>& w, const std::array<double, 9>& du,
                    const std::array<double, 9>& dv, const std::vector<Vec3>& points) {
  SplinePoint r;
  for (int m = 0; m < 9; ++m) {
    const Vec3& c = points[static_cast<std::size_t>(control[m])];
    r.position += w[m] * c;
    r.du += du[m] * c;
    r.dv += dv[m] * c;
  }
  const Vec3 n = r.du.cross(r.dv);
  if (n.norm() > 0) r.normal = n.normalized();
  return r;
}

}  // namespace

namespace {
//! Derivatives w.r.t. frame coordinates carried into another frame x' = R x + t: ∂/∂x' = ∂/∂x Rᵀ.
void rotate_derivatives(const Eigen::Matrix2d& r, std::array<double, 9>& du, std::array<double, 9>& dv) {
  for (int m = 0; m < 9; ++m) {
    const double u = du[m], v = dv[m];
    du[m] = r(0, 0) * u + r(0, 1) * v;
    dv[m] = r(1, 0) * u + r(1, 1) * v;
  }
}
}  // namespace

SplineBasisValues PowellSabinSpace::basis(int face, const Eigen::Vector3d& barycentric) const {
  SplineBasisValues r;
  r.control = face_controls(face);
  basis_from_map(bezier_[face], face_frame_[face], incenter_[face], split_[face], barycentric, r.weight, r.du, r.dv);
  rotate_derivatives(chart_rotation_[face], r.du, r.dv);
  return r;
}

SplinePoint PowellSabinSpace::evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const {
  const SplineBasisValues b = basis(face, barycentric);
  return combine(b.control, b.weight, b.du, b.dv, control);
}

SplinePoint PowellSabinSpace::evaluate_in_star(const std::vector<Vec3>& control, int halfedge,
                                               const Eigen::Vector3d& barycentric) const {
  const int face = tri_->face(halfedge);
  std::array<double, 9> w{}, du{}, dv{};
  basis_from_map(bezier_[face], face_frame_[face], incenter_[face], split_[face], barycentric, w, du, dv);
  rotate_derivatives(star_motion_[halfedge].rotation, du, dv);
  return combine(face_controls(face), w, du, dv, control);
}

SplinePoint PowellSabinSpace::evaluate_in_vertex_chart(const std::vector<Vec3>& control, int face,
                                                       const Eigen::Vector3d& barycentric, int corner) const {
  const std::array<int, 3> hs = tri_->face_halfedges(face);
  const StarMotion& to = star_motion_[hs[corner]];
  std::array<std::array<Vec2, 3>, 3> q;
  for (int i = 0; i < 3; ++i) {
    const StarMotion& from = star_motion_[hs[i]];  // star of corner i → face frame → star of `corner`
    for (int j = 0; j < 3; ++j) {
      const Vec2 x = from.rotation.transpose() * (star_ps_triangle_[tri_->tail(hs[i])][j] - from.translation);
      q[i][j] = to.rotation * x + to.translation;
    }
  }
  const std::array<Vec2, 3> p = star_corner_uv(hs[corner]);
  std::array<double, 9> w{}, du{}, dv{};
  basis_from_map(assemble_bezier_map(p, q, incenter_[face], split_[face]), p, incenter_[face], split_[face], barycentric,
                 w, du, dv);
  return combine(face_controls(face), w, du, dv, control);
}

SplinePoint PowellSabinSpace::evaluate_in_chart(const std::vector<Vec3>& control, int face,
                                                const Eigen::Vector3d& barycentric, int chart) const {
  std::array<double, 9> w{}, du{}, dv{};
  basis_from_map(bezier_map(face, chart), corner_uv(face, chart), incenter_[face], split_[face], barycentric, w, du, dv);
  return combine(face_controls(face), w, du, dv, control);
}

std::array<Vec3, 19> PowellSabinSpace::ordinates(const std::vector<Vec3>& control, int face) const {
  const std::array<int, 9> c = face_controls(face);
  std::array<Vec3, 19> b;
  for (int k = 0; k < 19; ++k) {
    b[k] = Vec3::Zero();
    for (int m = 0; m < 9; ++m) b[k] += bezier_[face].matrix(k, m) * control[static_cast<std::size_t>(c[m])];
  }
  return b;
}


void PowellSabinSpace::basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const {
  const SplineBasisValues b = basis(face, barycentric);
  row.clear();
  for (int m = 0; m < 9; ++m) row.add(b.control[m], b.weight[m], b.du[m], b.dv[m]);
}

std::vector<FairingNode> PowellSabinSpace::fairing_nodes(int face) const {
  std::vector<FairingNode> nodes;
  if (!in_domain(face)) return nodes;
  const std::array<int, 9> c = face_controls(face);
  for (int mini = 0; mini < 6; ++mini) {
    const ThinPlateRows tp = thin_plate_rows(*this, face, mini);
    FairingNode n;
    n.control.assign(c.begin(), c.end());
    for (int m = 0; m < 9; ++m) {
      n.uu.push_back(tp.coeff(0, m));
      n.uv.push_back(tp.coeff(1, m));
      n.vv.push_back(tp.coeff(2, m));
    }
    n.weight = tp.area;
    nodes.push_back(std::move(n));
  }
  return nodes;
}

std::vector<Vec3> PowellSabinSpace::initial_controls(const std::vector<Vec3>& points) const {
  return tangent_plane_controls(*this, points);
}

ThinPlateRows thin_plate_rows(const PowellSabinSpace& space, int face, int mini) {
  const std::array<Eigen::Vector2d, 3> x = space.mini_triangle_uv(face, mini);
  const Eigen::Matrix<double, 3, 2> g = barycentric_gradients(x);
  const std::array<int, 6> net = mini_triangle_net(mini);
  const FaceBezierMap& map = space.cached_bezier_map(face);
  // f = Σ_ab M_ab λ_a λ_b with M_aa = b_a, M_ab = M_ba = b_ab: Hessian 2 Gᵀ M G.
  ThinPlateRows r;
  const std::array<std::array<int, 2>, 6> pair{{{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {2, 0}}};
  for (int n = 0; n < 6; ++n) {
    const int a = pair[n][0], b = pair[n][1];
    const double k = a == b ? 2.0 : 4.0;  // M_ab and M_ba for a midpoint
    const double uu = k * g(a, 0) * g(b, 0);
    const double vv = k * g(a, 1) * g(b, 1);
    const double uv = a == b ? 2.0 * g(a, 0) * g(a, 1) : 2.0 * (g(a, 0) * g(b, 1) + g(b, 0) * g(a, 1));
    r.coeff.row(0) += uu * map.matrix.row(net[n]);
    r.coeff.row(1) += uv * map.matrix.row(net[n]);
    r.coeff.row(2) += vv * map.matrix.row(net[n]);
  }
  r.area = 0.5 * std::abs((x[1] - x[0]).x() * (x[2] - x[0]).y() - (x[1] - x[0]).y() * (x[2] - x[0]).x());
  return r;
}

std::vector<Vec3> tangent_plane_controls(const PowellSabinSpace& space, const std::vector<Vec3>& points) {
  const IntrinsicTriangulation& tri = space.triangulation();
  std::vector<Vec3> control(static_cast<std::size_t>(space.n_control_points()), Vec3::Zero());
  std::vector<std::vector<int>> out(static_cast<std::size_t>(tri.n_vertices()));
  for (int h = 0; h < tri.n_halfedges(); ++h) out[static_cast<std::size_t>(tri.tail(h))].push_back(h);
  for (int i = 0; i < space.n_domain_vertices(); ++i) {
    const int v = space.domain_vertex(i);
    const Vec3& pv = points[static_cast<std::size_t>(v)];
    // Least squares J: (uv_w − uv_v) ↦ (p_w − p_v) over the star's corners.
    Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
    Eigen::Matrix<double, 2, 3> atb = Eigen::Matrix<double, 2, 3>::Zero();
    const Eigen::Vector2d uv_v = Eigen::Vector2d::Zero();  // v is the origin of its star frame
    for (int h : out[static_cast<std::size_t>(v)]) {
      const int f = tri.face(h);
      if (!space.in_domain(f)) continue;
      const std::array<int, 3> hs = tri.face_halfedges(f);
      const int c = static_cast<int>(std::find(hs.begin(), hs.end(), h) - hs.begin());
      const std::array<Eigen::Vector2d, 3> uv = space.star_corner_uv(h);
      for (int k = 1; k < 3; ++k) {
        const Eigen::Vector2d du = uv[(c + k) % 3] - uv[c];
        const Vec3 dp = points[static_cast<std::size_t>(tri.tail(hs[(c + k) % 3]))] - pv;
        ata += du * du.transpose();
        atb += du * dp.transpose();
      }
    }
    const Eigen::Matrix<double, 2, 3> jt = ata.ldlt().solve(atb);  // Jᵀ
    for (int j = 0; j < 3; ++j)
      control[static_cast<std::size_t>(space.control_index(v, j))] =
          pv + jt.transpose() * (space.star_ps_triangle(v)[j] - uv_v);
  }
  return control;
}

}  // namespace msp
