#pragma once
//! Manifold Powell–Sabin splines on an affine atlas: C¹ piecewise quadratic
//! surfaces s: M \ star(v*) → ℝ³ over the triangulation of a flat metric, with the normalised
//! B-spline basis of Dierckx, "On calculating normalized Powell-Sabin B-splines", CAGD 15
//! (1997), and the manifold construction of Gu, He, Jin, Luo, Qin, Yau, "Manifold splines with
//! a single extraordinary point" (2008), §5 (there with triangular B-splines; Powell–Sabin is
//! the alternative it names).
//!
//! The 6-split (Powell & Sabin 1977). Every domain triangle t = (V0, V1, V2) is split at its
//! incenter Z_t — the incenter is defined by the edge lengths, hence invariant under the
//! atlas's rigid transition maps — into six mini-triangles (V_i, R_i, Z), (R_i, V_{i+1}, Z),
//! where R_i on edge V_i V_{i+1} is where the segment Z_t Z_t' between the incenters of the two
//! triangles of the edge crosses it (the midpoint on a boundary edge of the spline domain).
//! Both are stored intrinsically: Z as barycentric coordinates of t, R_i as the parameter s_i
//! of R_i = (1 − s_i) V_i + s_i V_{i+1}, computed by unfolding the edge's diamond from the flat
//! metric's lengths; no chart is needed and every chart sees the same split.
//!
//! The basis. Each domain vertex v carries three control points c_{v,0..2} ∈ ℝ³ attached to the
//! corners Q_{v,j} of its PS triangle, a triangle of v's chart containing v's PS points: v
//! itself and the midpoints of the mini-triangle edges at v (toward every R and Z around v).
//! The tangent plane of s at v is the affine function L_v(p) = Σ_j β_j(p) c_{v,j}, β the
//! barycentric coordinates of p with respect to Q_v (Dierckx 1997, §3): the Bézier ordinates
//! of the quadratic pieces at v and at those midpoints are values of L_v; the ordinates at R_i,
//! at mid(R_i, Z) and at Z follow from the C¹ conditions inside t:
//!   b(R_i) = (1−s_i) b(mid(V_i,R_i)) + s_i b(mid(R_i,V_{i+1})),
//!   b(mid(R_i,Z)) = (1−s_i) b(mid(V_i,Z)) + s_i b(mid(V_{i+1},Z)),
//!   b(Z) = Σ_k z_k b(mid(V_k,Z))   (z = the barycentric coordinates of Z).
//! With R on the segment between adjacent incenters the result is C¹ across the macro edges too
//! (Powell & Sabin 1977, §4; Lai & Schumaker, "Spline functions on triangulations", §6.3). Each
//! of the 19 distinct ordinates of a triangle is a convex combination of the nine control
//! points of its three vertices whenever every PS point lies in its PS triangle: the basis is
//! non-negative and sums to one.
//!
//! PS triangles. Dierckx chooses a triangle of small area containing the PS points; msp takes
//! the smallest *equilateral* one (the orientation minimising the sum of the three support
//! values, sampled and refined), which keeps the tangent-plane map well conditioned.
//!
//! Charts. Q_v lives in v's home chart: the atlas chart whose centre vertices include v (chain
//! and node charts) or else the central chart — a chart holding v's whole star (minus the
//! singular vertex's star), glued around v. A triangle's ordinates are assembled in one chart C
//! that contains it: every Q_v is carried into C by the atlas transition map
//! transition(home(v), C, t). Since the transitions are rigid and the construction is affine
//! invariant, the ordinates (hence the surface) do not depend on C (tests/powell_sabin_test.cpp
//! measures it per chart).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/core/triangle_mesh.h"
#include "msp/spline/spline_space.h"
#include "msp/spline/star_frames.h"

namespace msp {

struct PowellSabinOptions {
  //! Orientations sampled for the smallest equilateral PS triangle (then refined by golden
  //! section around the best sample).
  int triangle_orientations = 48;
  //! A PS triangle is enlarged by this fraction of its inradius, so that PS points on its
  //! boundary get barycentric coordinates ≥ 0 despite rounding.
  double triangle_margin = 1e-9;
  bool is_valid(std::string* why = nullptr) const;
};

//! The basis functions that do not vanish on one face at one point: weight[m] for control point
//! index control[m], m = 0..8 (the three control points of each corner vertex, corner order).
struct SplineBasisValues {
  std::array<int, 9> control{};
  std::array<double, 9> weight{};
  std::array<double, 9> du{}, dv{};  //!< derivatives w.r.t. the face's assembly-chart coordinates
};

//! The 19 Bézier ordinates of one domain triangle as combinations of its nine control points:
//! ordinate k = Σ_m matrix(k, m) c_{control[m]}. Ordinate order: V0..V2, R0..R2, Z, then the
//! midpoints mid(V_i,R_i) (i=0..2), mid(R_i,V_{i+1}), mid(V_i,Z), mid(R_i,Z).
struct FaceBezierMap {
  Eigen::Matrix<double, 19, 9> matrix = Eigen::Matrix<double, 19, 9>::Zero();
};

class PowellSabinSpace final : public SplineSpace {
 public:
  //! \param tri the triangulation the atlas was built on (its current metric is the flat one)
  //! \param atlas the affine atlas (rigid model); its excluded faces are not in the domain
  //! \throw InvalidInput if the atlas is projective, sizes disagree, a vertex has no home chart
  //!        holding its whole star, or a PS triangle cannot be built (degenerate star).
  PowellSabinSpace(const IntrinsicTriangulation& tri, const ChartAtlas& atlas, const PowellSabinOptions& options = {});

  std::string scheme() const override { return "powell-sabin"; }
  int degree() const override { return 2; }
  bool in_domain(int face) const override { return in_domain_[face] != 0; }
  int n_domain_faces() const { return n_domain_faces_; }
  int n_domain_vertices() const { return static_cast<int>(domain_vertex_.size()); }
  int n_control_points() const override { return 3 * n_domain_vertices(); }
  //! Triangulation vertex of domain vertex i / domain index of triangulation vertex v (−1: none).
  int domain_vertex(int i) const { return domain_vertex_[i]; }
  int vertex_slot(int v) const { return vertex_slot_[v]; }
  //! Control point j (0..2) of triangulation vertex v: index 3·vertex_slot(v) + j.
  int control_index(int v, int j) const { return 3 * vertex_slot_[v] + j; }

  //! The home chart (atlas) of triangulation vertex v and its PS triangle there (−1 / empty if v
  //! is not a domain vertex).
  int home_chart(int v) const { return home_chart_[v]; }
  const std::array<Eigen::Vector2d, 3>& ps_triangle(int v) const { return ps_triangle_[v]; }
  //! v's star frame: its star developed from the flat metric's lengths with v at the origin —
  //! v's own chart, at full relative precision however small the conformal factor makes it (the
  //! atlas charts share one frame per chart and lose digits on tiny faces far from its origin).
  //! The PS triangle is built there and carried into the home chart by a rigid fit.
  const std::array<Eigen::Vector2d, 3>& star_ps_triangle(int v) const { return star_ps_triangle_[v]; }
  //! The PS points of v in its star frame (v first), as the triangle was built from.
  std::vector<Eigen::Vector2d> ps_points(int v) const;
  //! Corners of face(h) in the star frame of tail(h) (h an outgoing halfedge of a domain vertex
  //! in a domain face).
  std::array<Eigen::Vector2d, 3> star_corner_uv(int halfedge) const;
  //! Corners of a face in its own frame (corner 0 at the origin, corner 1 on the +x axis).
  const std::array<Eigen::Vector2d, 3>& face_frame(int face) const { return face_frame_[face]; }

  //! Split data of a face (corner order of AtlasChart::corner_uv): incenter barycentrics and s_i.
  const Eigen::Vector3d& incenter(int face) const { return incenter_[face]; }
  double split_parameter(int face, int corner) const { return split_[face][corner]; }
  //! The chart the face's ordinates are assembled in (its first chart: the central chart).
  int assembly_chart(int face) const { return assembly_chart_[face]; }
  const IntrinsicTriangulation& triangulation() const override { return *tri_; }
  const ChartAtlas& atlas() const { return *atlas_; }

  //! The 19×9 map of a domain face assembled in `chart` (an atlas chart containing the face,
  //! the PS triangles carried in by the atlas transitions; −1: the cached map, assembled in the
  //! face's own frame from the star frames).
  FaceBezierMap bezier_map(int face, int chart = -1) const;
  const FaceBezierMap& cached_bezier_map(int face) const { return bezier_[face]; }
  //! Control point indices of a face's nine basis functions (corner order, j = 0..2 each).
  std::array<int, 9> face_controls(int face) const;

  //! Basis values at a point (barycentric coordinates of the face, summing to 1) in the
  //! assembly chart. \pre in_domain(face).
  SplineBasisValues basis(int face, const Eigen::Vector3d& barycentric) const;
  //! SplineSpace: the same as a row; uv_corners = corner_uv(face) (the assembly chart).
  void basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const override;
  std::array<Eigen::Vector2d, 3> uv_corners(int face) const override { return corner_uv(face); }
  //! SplineSpace: the exact thin-plate energy, one node per mini-triangle (thin_plate_rows).
  std::vector<FairingNode> fairing_nodes(int face) const override;
  //! SplineSpace: tangent_plane_controls.
  std::vector<Vec3> initial_controls(const std::vector<Vec3>& points) const override;
  //! s and its derivatives at a point, given all control points.
  SplinePoint evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const override;
  //! The same with derivatives in the star frame of tail(halfedge), halfedge a side of the face
  //! (the precise frame for comparing two faces of one star).
  SplinePoint evaluate_in_star(const std::vector<Vec3>& control, int halfedge, const Eigen::Vector3d& barycentric) const;
  //! The same assembled in the star frame (chart) of the face's corner `corner` — the other
  //! corners' PS triangles carried in by the rigid transition maps between star frames through
  //! this face — and differentiated there.
  SplinePoint evaluate_in_vertex_chart(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric,
                                       int corner) const;
  //! The same assembled and differentiated in an atlas chart containing the face.
  SplinePoint evaluate_in_chart(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric,
                                int chart) const;

  //! The Bézier ordinates (19) of a face in its assembly chart.
  std::array<Vec3, 19> ordinates(const std::vector<Vec3>& control, int face) const;
  //! Corner coordinates of a face in a chart (the atlas's), for derivatives and fairing.
  std::array<Eigen::Vector2d, 3> corner_uv(int face, int chart = -1) const;
  //! Chart coordinates of mini-triangle `mini`'s vertices (order as in locate_in_split).
  std::array<Eigen::Vector2d, 3> mini_triangle_uv(int face, int mini, int chart = -1) const;

  double seconds = 0;  //!< construction time

 private:
  const IntrinsicTriangulation* tri_;
  const ChartAtlas* atlas_;
  std::vector<char> in_domain_;
  int n_domain_faces_ = 0;
  std::vector<int> domain_vertex_, vertex_slot_, home_chart_, assembly_chart_;
  std::vector<std::vector<int>> out_;  // outgoing halfedges per vertex
  std::vector<StarMotion> star_motion_;  // per halfedge
  std::vector<std::array<Eigen::Vector2d, 3>> face_frame_, star_ps_triangle_;
  std::vector<Eigen::Matrix2d> chart_rotation_;  // face frame → assembly chart (linear part)
  Eigen::Matrix3d star_to_home_chart(int v) const;
  std::vector<std::array<Eigen::Vector2d, 3>> ps_triangle_;
  std::vector<Eigen::Vector3d> incenter_;
  std::vector<std::array<double, 3>> split_;
  std::vector<FaceBezierMap> bezier_;
};

//! The 19×9 ordinate map of a face with corners p (any frame), the corners' PS triangles q[i] in
//! the same frame, incenter barycentrics z and split parameters s (the rules in the file comment).
FaceBezierMap assemble_bezier_map(const std::array<Eigen::Vector2d, 3>& p,
                                  const std::array<std::array<Eigen::Vector2d, 3>, 3>& q, const Eigen::Vector3d& z,
                                  const std::array<double, 3>& s);

//! The six mini-triangles of the 6-split in barycentric coordinates of the face: mini k = 2i
//! is (V_i, R_i, Z), k = 2i+1 is (R_i, V_{i+1}, Z). Given a point's face barycentrics, the mini
//! triangle containing it and its barycentric coordinates there (vertex order as listed).
struct MiniTrianglePoint {
  int mini = 0;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};
MiniTrianglePoint locate_in_split(const Eigen::Vector3d& incenter, const std::array<double, 3>& split,
                                  const Eigen::Vector3d& barycentric);

//! Indices into the 19 ordinates of mini-triangle k's quadratic net: vertices P0, P1, P2, then
//! the midpoints of P0P1, P1P2, P2P0.
std::array<int, 6> mini_triangle_net(int mini);

//! The smallest equilateral triangle containing the points (orientation search as in
//! PowellSabinOptions), enlarged by margin × inradius. \throw InvalidInput if < 1 point or not
//! finite.
std::array<Eigen::Vector2d, 3> smallest_equilateral_triangle(const std::vector<Eigen::Vector2d>& points,
                                                             int orientations = 48, double margin = 1e-9);

//! The thin-plate weights of one mini-triangle: s_uu, s_uv, s_vv = Σ_m coeff(·, m) c_{control[m]}
//! in the face's own frame (face_frame; the energy is invariant under its rotation into a chart),
//! and the mini-triangle's area. Its second derivatives are constant: the rule is exact.
struct ThinPlateRows {
  Eigen::Matrix<double, 3, 9> coeff = Eigen::Matrix<double, 3, 9>::Zero();
  double area = 0;
};
ThinPlateRows thin_plate_rows(const PowellSabinSpace& space, int face, int mini);

//! Control points that put every tangent plane on the domain mesh: c_{v,j} = p_v + J_v (Q_{v,j} −
//! v), J_v the least-squares linear map from v's star frame to the 3D points
//! (a smooth start, and the reference the hole fill tests use).
std::vector<Vec3> tangent_plane_controls(const PowellSabinSpace& space, const std::vector<Vec3>& points);

}  // namespace msp
