#include "msp/spline/subdivision_hole_fill.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

std::string str(int i) { return std::to_string(i); }
std::size_t at(int i) { return static_cast<std::size_t>(i); }

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

//! Barycentric (face corner order) of the point (1−t) a + t b of a hole edge in slot c of its
//! domain face: a is corner c+1, b is corner c (as in spline/hole_fill.cpp).
Eigen::Vector3d edge_barycentric(int corner, double t) {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  b[(corner + 1) % 3] = 1 - t;
  b[corner] = t;
  return b;
}

//! Barycentric of (t, r) in the star face (apex, a, b) and its derivatives.
Eigen::Vector3d star_barycentric(double t, double r) { return {r, (1 - r) * (1 - t), (1 - r) * t}; }
Eigen::Vector3d star_barycentric_t(double, double r) { return {0, -(1 - r), 1 - r}; }
Eigen::Vector3d star_barycentric_r(double t, double) { return {1, -(1 - t), -t}; }

//! A uv direction of a face from a barycentric direction (corners q).
Vec2 uv_direction(const std::array<Vec2, 3>& q, const Eigen::Vector3d& db) {
  return db[0] * q[0] + db[1] * q[1] + db[2] * q[2];
}

//! One 1-to-4 split of every face: child s of face f is face 4f + s, corners
//! S0 = (c0, m01, m20), S1 = (m01, c1, m12), S2 = (m20, m12, c2), S3 = (m12, m20, m01), new
//! vertices at the edge midpoints (their positions only set the LoopSpace's uv frames).
TriangleMesh split_faces(const TriangleMesh& mesh) {
  TriangleMesh out;
  out.points = mesh.points;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto [it, fresh] = mid.emplace(std::make_pair(key.first, key.second), static_cast<int>(out.points.size()));
    if (fresh) out.points.push_back(0.5 * (mesh.points[at(a)] + mesh.points[at(b)]));
    return it->second;
  };
  for (const Triangle& t : mesh.triangles) {
    const int m01 = midpoint(t[0], t[1]), m12 = midpoint(t[1], t[2]), m20 = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], m01, m20});
    out.triangles.push_back({m01, t[1], m12});
    out.triangles.push_back({m20, m12, t[2]});
    out.triangles.push_back({m12, m20, m01});
  }
  return out;
}

}  // namespace

SubdivisionHoleSurface::Located SubdivisionHoleSurface::locate(int face, Eigen::Vector3d b, int levels) {
  Located l{face, b, 1.0};
  for (int k = 0; k < levels; ++k) {
    Eigen::Vector3d& x = l.barycentric;
    int s = 3;
    if (x[0] >= 0.5) {
      s = 0, x = Eigen::Vector3d(2 * x[0] - 1, 2 * x[1], 2 * x[2]);
    } else if (x[1] >= 0.5) {
      s = 1, x = Eigen::Vector3d(2 * x[0], 2 * x[1] - 1, 2 * x[2]);
    } else if (x[2] >= 0.5) {
      s = 2, x = Eigen::Vector3d(2 * x[0], 2 * x[1], 2 * x[2] - 1);
    } else {
      x = Eigen::Vector3d(1 - 2 * x[0], 1 - 2 * x[1], 1 - 2 * x[2]);
    }
    x = x.cwiseMax(0.0);
    x /= x.sum();
    l.face = 4 * l.face + s;
    l.scale *= s == 3 ? -2.0 : 2.0;
  }
  return l;
}

namespace {

//! Least-squares rows: triplets over the unknowns 3m + d and right-hand sides.
struct System {
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> rhs;
  int add_row(double value) {
    rhs.push_back(value);
    return static_cast<int>(rhs.size()) - 1;
  }
  //! w · (Σ_m N_m X_m − target), one row per coordinate.
  void position(const BasisRow& row, const Vec3& target, double w) {
    for (int d = 0; d < 3; ++d) {
      const int r = add_row(w * target[d]);
      for (std::size_t m = 0; m < row.size(); ++m) triplets.emplace_back(r, 3 * row.control[m] + d, w * row.value[m]);
    }
  }
  //! w · (Σ_m coef_m X_m) · n, one row.
  void normal_component(const std::vector<int>& control, const std::vector<double>& coef, const Vec3& n, double w) {
    const int r = add_row(0);
    for (std::size_t m = 0; m < control.size(); ++m)
      for (int d = 0; d < 3; ++d) triplets.emplace_back(r, 3 * control[m] + d, w * coef[m] * n[d]);
  }
  //! w · (Σ_m coef_m X_m − target), one row per coordinate.
  void vector(const std::vector<int>& control, const std::vector<double>& coef, const Vec3& target, double w) {
    for (int d = 0; d < 3; ++d) {
      const int r = add_row(w * target[d]);
      for (std::size_t m = 0; m < control.size(); ++m) triplets.emplace_back(r, 3 * control[m] + d, w * coef[m]);
    }
  }
  //! w · Σ_m coef_m X_m = 0, one row per coordinate.
  void zero(const std::vector<int>& control, const std::vector<double>& coef, double w) {
    for (int d = 0; d < 3; ++d) {
      const int r = add_row(0);
      for (std::size_t m = 0; m < control.size(); ++m) triplets.emplace_back(r, 3 * control[m] + d, w * coef[m]);
    }
  }
};

//! The local control mesh of step 2.
struct LocalMesh {
  TriangleMesh mesh;
  std::vector<int> local_vertex;  // triangulation vertex per local vertex, −1 for the apex
  std::vector<int> domain_face;   // triangulation face per local face, −1 for star faces
  std::vector<int> ring;          // ring of each local face (0 for star faces)
  std::vector<int> star_face;     // local face of patch i
};

//! Every directed edge of the local mesh once, and the two sides of an edge neighbours in the
//! triangulation too (a double edge of the triangulation would otherwise be glued).
void check_adjacency(const LocalMesh& L, const IntrinsicTriangulation& T, const HoleBoundary& hole, const std::string& name) {
  constexpr int kApexEdge = INT_MIN;
  std::map<std::pair<int, int>, int> directed;  // (u, v) → halfedge h ≥ 0, seam −1−i, or kApexEdge
  for (std::size_t lf = 0; lf < L.mesh.triangles.size(); ++lf) {
    const Triangle& t = L.mesh.triangles[lf];
    const int f = L.domain_face[lf];
    const std::array<int, 3> hs = f >= 0 ? T.face_halfedges(f) : std::array<int, 3>{};
    for (int c = 0; c < 3; ++c) {
      const int u = t[at(c)], v = t[at((c + 1) % 3)];
      const int id = f >= 0 ? hs[at(c)] : (c == 1 ? -1 - static_cast<int>(lf) : kApexEdge);
      if (!directed.emplace(std::make_pair(u, v), id).second)
        throw InvalidInput(name + "the edge from vertex " + str(L.local_vertex[at(u)]) + " to " +
                           str(L.local_vertex[at(v)]) + " appears twice in the same direction (-1: the apex)");
    }
  }
  for (const auto& [uv, id] : directed) {
    if (uv.first > uv.second) continue;
    const auto rev = directed.find({uv.second, uv.first});
    if (rev == directed.end()) continue;
    const int g = rev->second;
    bool ok = false;
    if (id == kApexEdge || g == kApexEdge) {
      ok = id == kApexEdge && g == kApexEdge;
    } else if (id >= 0 && g >= 0) {
      ok = T.twin(id) == g;
    } else if (id < 0 && g >= 0) {
      ok = hole.edges[at(-1 - id)].halfedge == g;
    } else if (id >= 0 && g < 0) {
      ok = hole.edges[at(-1 - g)].halfedge == id;
    }
    if (!ok)
      throw InvalidInput(name + "vertices " + str(L.local_vertex[at(uv.first)]) + " and " +
                         str(L.local_vertex[at(uv.second)]) +
                         " are joined by two different edges of the triangulation (a double edge) or a hole edge "
                         "meets a domain edge that is not its own");
  }
}

LocalMesh build_local_mesh(const SplineSpace& space, const HoleBoundary& hole, const std::vector<Vec3>& points,
                           int rings) {
  const IntrinsicTriangulation& T = space.triangulation();
  const std::string name = "build_subdivision_hole_fill: the local control mesh is not a simple manifold: ";
  const int n = static_cast<int>(hole.edges.size());
  LocalMesh L;
  std::vector<int> local(at(T.n_vertices()), -1);
  L.local_vertex.push_back(-1);
  L.mesh.points.push_back(hole.apex);
  auto add_vertex = [&](int v) {
    local[at(v)] = static_cast<int>(L.local_vertex.size());
    L.local_vertex.push_back(v);
    L.mesh.points.push_back(points[at(v)]);
  };
  std::vector<int> frontier;
  for (const HoleEdge& e : hole.edges) {
    if (e.vertex_a < 0 || e.vertex_a >= T.n_vertices())
      throw InvalidInput("build_subdivision_hole_fill: hole vertex " + str(e.vertex_a) +
                         " is not a triangulation vertex");
    if (local[at(e.vertex_a)] >= 0)
      throw InvalidInput(name + "the hole loop passes twice through vertex " + str(e.vertex_a));
    add_vertex(e.vertex_a);
    frontier.push_back(e.vertex_a);
  }
  // Star faces first: patch i is local face i.
  for (int i = 0; i < n; ++i) {
    const HoleEdge& e = hole.edges[at(i)];
    L.mesh.triangles.push_back({0, local[at(e.vertex_a)], local[at(e.vertex_b)]});
    L.domain_face.push_back(-1);
    L.ring.push_back(0);
    L.star_face.push_back(i);
  }
  // Domain faces by vertex.
  std::vector<std::vector<int>> vertex_faces(at(T.n_vertices()));
  for (int f = 0; f < T.n_faces(); ++f) {
    if (!space.in_domain(f)) continue;
    for (int h : T.face_halfedges(f)) vertex_faces[at(T.tail(h))].push_back(f);
  }
  std::vector<char> taken(at(T.n_faces()), 0);
  for (int ring = 1; ring <= rings; ++ring) {
    std::vector<int> next;
    for (int v : frontier)
      for (int f : vertex_faces[at(v)]) {
        if (taken[at(f)]) continue;
        taken[at(f)] = 1;
        const std::array<int, 3> hs = T.face_halfedges(f);
        const int v0 = T.tail(hs[0]), v1 = T.tail(hs[1]), v2 = T.tail(hs[2]);
        if (v0 == v1 || v1 == v2 || v2 == v0)
          throw InvalidInput(name + "domain face " + str(f) + " repeats a vertex (" + str(v0) + ", " + str(v1) + ", " +
                             str(v2) + ")");
        Triangle t{};
        for (int c = 0; c < 3; ++c) {
          const int w = T.tail(hs[at(c)]);
          if (local[at(w)] < 0) {
            add_vertex(w);
            next.push_back(w);
          }
          t[at(c)] = local[at(w)];
        }
        L.mesh.triangles.push_back(t);
        L.domain_face.push_back(f);
        L.ring.push_back(ring);
      }
    frontier = std::move(next);
  }
  check_adjacency(L, T, hole, name);
  return L;
}

}  // namespace

bool SubdivisionHoleFillOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (rings < 1) return fail("rings must be >= 1");
  if (refinement < 0 || refinement > 4) return fail("refinement must be in 0..4");
  if (face_lattice < 1) return fail("face_lattice must be >= 1");
  if (seam_samples < 1) return fail("seam_samples must be >= 1");
  for (double w : {seam_weight, normal_weight, direction_weight, apex_weight, outer_ring_weight, smoothing})
    if (!(w >= 0) || !std::isfinite(w)) return fail("weights must be finite and >= 0");
  if (!(smoothing > 0) && !(apex_weight > 0)) return fail("smoothing or apex_weight must be > 0 (well-posedness)");
  if (isolation_level < 1 || isolation_level > 10) return fail("isolation_level must be in 1..10");
  if (samples < 2) return fail("samples must be >= 2");
  return true;
}

SubdivisionHoleSurface::SubdivisionHoleSurface(std::shared_ptr<const LoopSpace> loop, std::vector<Vec3> control,
                                               std::vector<int> star_face, int refinement,
                                               std::vector<int> local_vertex, SubdivisionFitReport report)
    : loop_(std::move(loop)),
      control_(std::move(control)),
      star_face_(std::move(star_face)),
      refinement_(refinement),
      local_vertex_(std::move(local_vertex)),
      report_(report) {}

Vec3 SubdivisionHoleSurface::evaluate(int patch, double t, double r, Vec3* dt, Vec3* dr) const {
  if (patch < 0 || patch >= static_cast<int>(star_face_.size()))
    throw InvalidInput("SubdivisionHoleSurface::evaluate: patch " + str(patch) + " out of range (" +
                       str(static_cast<int>(star_face_.size())) + " patches)");
  const Located l = locate(star_face_[at(patch)], star_barycentric(t, r), refinement_);
  const SplinePoint p = loop_->evaluate(control_, l.face, l.barycentric);
  if (dt || dr) {
    const std::array<Vec2, 3> q = loop_->uv_corners(l.face);
    const Vec2 x_t = uv_direction(q, l.scale * star_barycentric_t(t, r));
    const Vec2 x_r = uv_direction(q, l.scale * star_barycentric_r(t, r));
    if (dt) *dt = p.du * x_t.x() + p.dv * x_t.y();
    if (dr) *dr = p.du * x_r.x() + p.dv * x_r.y();
  }
  return p.position;
}

const SubdivisionHoleSurface* subdivision_surface(const HoleFill& fill) {
  return dynamic_cast<const SubdivisionHoleSurface*>(fill.surface.get());
}

namespace {

//! The least-squares fit of step 3 on the refined local control mesh, and its measurements.
class LocalFit {
 public:
  using Located = SubdivisionHoleSurface::Located;
  LocalFit(const SplineSpace& space, const std::vector<Vec3>& control, const HoleBoundary& hole, const HoleFill& target,
           const LocalMesh& L, const LoopSpace& loop, int n_vertices, const SubdivisionHoleFillOptions& options,
           double diag)
      : space_(space), control_(control), hole_(hole), target_(target), L_(L), loop_(loop), options_(options),
        diag_(diag), nv_(n_vertices), n_(target.n_patches()), d_(options.face_lattice),
        apex_(locate(L.star_face[0], Eigen::Vector3d(1, 0, 0))) {}
  //! Solves (a)–(d), with the direction target at direction_weight; returns the number of rows.
  int solve(double direction_weight, std::vector<Vec3>& fitted, double& residual_rms) const;
  //! A seam sample whose limit normal opposes the spline's.
  bool folds(const std::vector<Vec3>& fitted) const;
  //! The report's distances (a)–(c) of the fitted surface.
  void measure(const std::vector<Vec3>& fitted, SubdivisionFitReport& rep) const;

 private:
  Located locate(int lf, const Eigen::Vector3d& b) const { return SubdivisionHoleSurface::locate(lf, b, options_.refinement); }
  Eigen::Vector3d lattice(int i, int j) const {
    return Eigen::Vector3d(double(d_ - i - j) / d_, double(i) / d_, double(j) / d_);
  }
  void face_rows(System& sys) const;
  //! visit(i, t, spline point, its place in the refined mesh) at every seam sample of patch i.
  template <class Visit>
  void for_each_seam_sample(Visit&& visit) const {
    for (int i = 0; i < n_; ++i) {
      const HoleEdge& e = hole_.edges[at(i)];
      for (int k = 0; k <= options_.seam_samples; ++k) {
        const double t = double(k) / options_.seam_samples;
        const SplinePoint sp = space_.evaluate(control_, e.face, edge_barycentric(e.corner, t));
        visit(i, t, sp, locate(L_.star_face[at(i)], star_barycentric(t, 0)));
      }
    }
  }
  void seam_rows(System& sys, double direction_weight) const;

  const SplineSpace& space_;
  const std::vector<Vec3>& control_;
  const HoleBoundary& hole_;
  const HoleFill& target_;
  const LocalMesh& L_;
  const LoopSpace& loop_;
  const SubdivisionHoleFillOptions& options_;
  double diag_;
  int nv_;    // vertices of the refined local mesh
  int n_, d_;  // patches, face lattice
  Located apex_;
};

void LocalFit::face_rows(System& sys) const {  // (a)
  BasisRow row;
  for (int lf = 0; lf < static_cast<int>(L_.mesh.n_faces()); ++lf) {
    const int f = L_.domain_face[at(lf)];
    if (f < 0) continue;
    const double w = (L_.ring[at(lf)] == options_.rings && options_.rings > 1 ? options_.outer_ring_weight : 1.0) / diag_;
    if (!(w > 0)) continue;
    for (int i = 0; i <= d_; ++i)
      for (int j = 0; i + j <= d_; ++j) {
        const Eigen::Vector3d b = lattice(i, j);
        const Located l = locate(lf, b);
        loop_.basis(l.face, l.barycentric, row);
        sys.position(row, space_.evaluate(control_, f, b).position, w);
      }
  }
}

void LocalFit::seam_rows(System& sys, double direction_weight) const {  // (b)
  BasisRow row;
  std::vector<double> coef;
  for_each_seam_sample([&](int i, double t, const SplinePoint& sp, const Located& l) {
    loop_.basis(l.face, l.barycentric, row);
    sys.position(row, sp.position, options_.seam_weight / diag_);
    const Vec2 x_r = uv_direction(loop_.uv_corners(l.face), l.scale * star_barycentric_r(t, 0));
    coef.resize(row.size());
    for (std::size_t m = 0; m < row.size(); ++m) coef[m] = row.du[m] * x_r.x() + row.dv[m] * x_r.y();
    const double reach = std::max((hole_.apex - sp.position).norm(), 1e-12 * diag_);
    if (options_.normal_weight > 0 && sp.normal.norm() > 0)
      sys.normal_component(row.control, coef, sp.normal, options_.normal_weight / reach);
    if (direction_weight > 0) {  // ∂S/∂r ≈ d(t), the Hermite fill's (into the hole)
      Vec3 d_t;
      target_.evaluate(i, t, 0, nullptr, &d_t);
      sys.vector(row.control, coef, d_t, direction_weight / reach);
    }
  });
}

int LocalFit::solve(double direction_weight, std::vector<Vec3>& fitted, double& residual_rms) const {
  System sys;
  face_rows(sys);
  seam_rows(sys, direction_weight);
  if (options_.apex_weight > 0) {  // (c)
    BasisRow row;
    loop_.basis(apex_.face, apex_.barycentric, row);
    sys.position(row, hole_.apex, options_.apex_weight / diag_);
  }
  if (options_.smoothing > 0) {  // (d)
    for (int lf = 0; lf < loop_.n_faces(); ++lf)
      for (const FairingNode& node : loop_.fairing_nodes(lf)) {
        const double s = std::sqrt(options_.smoothing * node.weight);
        sys.zero(node.control, node.uu, s);
        sys.zero(node.control, node.uv, s * std::numbers::sqrt2);
        sys.zero(node.control, node.vv, s);
      }
  }
  const int nv = nv_;
  const int n_rows = static_cast<int>(sys.rhs.size());
  const int n_unknowns = 3 * nv;
  Eigen::SparseMatrix<double> A(n_rows, n_unknowns);
  A.setFromTriplets(sys.triplets.begin(), sys.triplets.end());
  const Eigen::Map<const Eigen::VectorXd> y(sys.rhs.data(), n_rows);
  const Eigen::SparseMatrix<double> N = A.transpose() * A;
  const Eigen::VectorXd rhs = A.transpose() * y;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(N);
  if (solver.info() != Eigen::Success)
    throw InvalidInput("build_subdivision_hole_fill: the least-squares system is singular (" + str(n_rows) + " rows, " +
                       str(n_unknowns) + " unknowns)");
  const Eigen::VectorXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite())
    throw InvalidInput("build_subdivision_hole_fill: the least-squares solve failed");
  fitted.assign(at(nv), Vec3::Zero());
  for (int m = 0; m < nv; ++m) fitted[at(m)] = x.segment<3>(3 * m);
  residual_rms = std::sqrt((A * x - y).squaredNorm() / std::max(n_rows, 1));
  return n_rows;
}

bool LocalFit::folds(const std::vector<Vec3>& fitted) const {
  for (int i = 0; i < n_; ++i)
    for (int k = 0; k <= options_.seam_samples; ++k) {
      const double t = double(k) / options_.seam_samples;
      const HoleEdge& e = hole_.edges[at(i)];
      const Located l = locate(L_.star_face[at(i)], star_barycentric(t, 0));
      if (!(loop_.evaluate(fitted, l.face, l.barycentric)
                .normal.dot(space_.evaluate(control_, e.face, edge_barycentric(e.corner, t)).normal) > 0))
        return true;
    }
  return false;
}

void LocalFit::measure(const std::vector<Vec3>& fitted, SubdivisionFitReport& rep) const {
  double sum = 0;
  int count = 0;
  for (int lf = 0; lf < static_cast<int>(L_.mesh.n_faces()); ++lf) {
    const int f = L_.domain_face[at(lf)];
    if (f < 0) continue;
    for (int i = 0; i <= d_; ++i)
      for (int j = 0; i + j <= d_; ++j) {
        const Eigen::Vector3d b = lattice(i, j);
        const Located l = locate(lf, b);
        const double g =
            (loop_.evaluate(fitted, l.face, l.barycentric).position - space_.evaluate(control_, f, b).position).norm() /
            diag_;
        sum += g * g, ++count;
        if (L_.ring[at(lf)] < options_.rings || options_.rings == 1) rep.inner_face_max = std::max(rep.inner_face_max, g);
        rep.face_max = std::max(rep.face_max, g);
      }
  }
  rep.face_rms = std::sqrt(sum / std::max(count, 1));
  sum = 0, count = 0;
  for_each_seam_sample([&](int, double, const SplinePoint& sp, const Located& l) {
    const SplinePoint lp = loop_.evaluate(fitted, l.face, l.barycentric);
    const double g = (lp.position - sp.position).norm() / diag_;
    sum += g * g, ++count;
    rep.seam_max = std::max(rep.seam_max, g);
    rep.seam_normal_max_deg = std::max(rep.seam_normal_max_deg, angle_deg(lp.normal, sp.normal));
  });
  rep.seam_rms = std::sqrt(sum / std::max(count, 1));
  rep.apex_gap = (loop_.evaluate(fitted, apex_.face, apex_.barycentric).position - hole_.apex).norm() / diag_;
}

}  // namespace

HoleFill build_subdivision_hole_fill(const SplineSpace& space, const std::vector<Vec3>& control,
                                     const HoleBoundary& hole, const std::vector<Vec3>& points,
                                     const SubdivisionHoleFillOptions& options) {
  const auto start = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("build_subdivision_hole_fill: " + why);
  if (static_cast<int>(control.size()) != space.n_control_points())
    throw InvalidInput("build_subdivision_hole_fill: " + str(static_cast<int>(control.size())) +
                       " control points for a space of " + str(space.n_control_points()));
  HoleFillOptions hermite;
  hermite.direction = HoleDirection::chart_linear;
  hermite.samples = options.samples;
  HoleFill fill = build_hole_fill(space, control, hole, hermite);
  if (hole.empty()) return fill;
  hermite.direction = HoleDirection::tangent_projection;  // d(t) of (b): chart-free, see hole_fill.h
  const HoleFill target = build_hole_fill(space, control, hole, hermite);
  const IntrinsicTriangulation& T = space.triangulation();
  if (static_cast<int>(points.size()) != T.n_vertices())
    throw InvalidInput("build_subdivision_hole_fill: " + str(static_cast<int>(points.size())) +
                       " points for a triangulation of " + str(T.n_vertices()) + " vertices");
  const double diag = std::max(bounding_box_diagonal(control), std::numeric_limits<double>::min());

  const LocalMesh L = build_local_mesh(space, hole, points, options.rings);
  TriangleMesh refined = L.mesh;
  for (int k = 0; k < options.refinement; ++k) refined = split_faces(refined);
  std::shared_ptr<LoopSpace> loop;
  try {
    LoopOptions lo;
    lo.isolation_level = options.isolation_level;
    loop = std::make_shared<LoopSpace>(refined, lo);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("build_subdivision_hole_fill: no Loop surface on the local control mesh: ") +
                       e.what());
  }
  const int nv = static_cast<int>(refined.n_vertices());

  // ---- the least-squares system (step 3), the direction target added where the seam folds ----
  const LocalFit local_fit(space, control, hole, target, L, *loop, nv, options, diag);
  std::vector<Vec3> fitted;
  double residual_rms = 0;
  double used = 0;
  int n_rows = local_fit.solve(0, fitted, residual_rms);
  if (options.direction_weight > 0 && local_fit.folds(fitted)) {
    used = options.direction_weight;
    n_rows = local_fit.solve(used, fitted, residual_rms);
  }

  // ---- the report ----
  SubdivisionFitReport rep;
  rep.n_vertices = nv;
  rep.n_faces = loop->n_faces();
  rep.n_star_faces = fill.n_patches();
  rep.n_rows = n_rows;
  rep.n_unknowns = 3 * nv;
  rep.residual_rms = residual_rms;
  rep.direction_weight = used;
  local_fit.measure(fitted, rep);
  rep.seconds = seconds_since(start);

  std::vector<int> local_vertex = L.local_vertex;
  local_vertex.resize(at(nv), -1);
  fill.surface = std::make_shared<const SubdivisionHoleSurface>(std::move(loop), std::move(fitted), L.star_face,
                                                                options.refinement, std::move(local_vertex), rep);
  measure_hole_fill(fill, space, control, options.samples);
  fill.seconds = seconds_since(start);
  return fill;
}

}  // namespace msp
