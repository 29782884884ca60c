#pragma once
//! Manifold triangular B-splines: the DMS spline space of Dahmen, Micchelli, Seidel,
//! "Blossoming begets B-spline bases built better by B-patches", Math. Comp. 59 (1992), on the
//! flat metric's triangulation, evaluated as in Fong & Seidel, "An implementation of triangular
//! B-spline surfaces over arbitrary triangulations", CAGD 10 (1993), and made manifold as in
//! Gu, He, Jin, Luo, Qin, Yau, "Manifold splines with a single extraordinary point" (2008), §5.
//!
//! Knot clouds. Every domain vertex i carries n + 1 knots t_{i,0} = i, t_{i,1..n} (n the degree),
//! stored in i's star frame (its star developed from the flat metric's lengths, i at the
//! origin, its first outgoing halfedge along +x, as PowellSabinSpace's star frames):
//!   t_{i,k} = ρ_i (cos θ_{i,k}, sin θ_{i,k}),  θ_{i,k} = θ_i + 2π k φ,  φ = 0.6180339887…,
//! θ_i = 2π φ i (golden-angle steps: no two directions equal or antipodal), ρ_i =
//! DmsOptions::cloud_fraction × the smallest inradius of the faces of i's star.
//!
//! Basis (DMS 1992, Thm. 4.1). For a domain triangle I = (i, j, k) (counter-clockwise, corner
//! order of IntrinsicTriangulation::face_halfedges) and β = (β0, β1, β2), |β| = n:
//!   V_β^I = {t_{i,0..β0}, t_{j,0..β1}, t_{k,0..β2}}   (n + 3 knots),
//!   d_β^I = det[t_{j,β1} − t_{i,β0}, t_{k,β2} − t_{i,β0}] > 0,
//!   N_β^I(x) = d_β^I M(x|V_β^I)   (M: spline/simplex_spline.h, ∫M = n!/(n+2)!).
//! The DMS condition — every triangle (t_{i,a}, t_{j,b}, t_{k,c}), 0 ≤ a, b, c ≤ n, of every
//! domain face positively oriented — is checked at construction (ρ is halved at the face's
//! vertices until it holds; min_knot_determinant_ratio() reports min det/(2·area)). Then the
//! N_β^I are non-negative, sum to one, and reproduce the polynomials of degree n through the
//! blossom f of F: F = Σ_I Σ_β f(t_{i,0..β0−1}, t_{j,0..β1−1}, t_{k,0..β2−1}) N_β^I (DMS 1992,
//! Thm. 4.2); they are C^{n−1} where the knots are in general position. The pieces are
//! polynomial only between the knot lines, not on a whole face.
//!
//! Evaluation. supp N_β^I ⊂ conv(V_β^I) ⊂ I grown by ρ, so at a point of face F only the
//! triangles of the stars of F's corners contribute. Each face F keeps its lifts: those
//! triangles G unfolded into F's own frame (corner 0 at the origin, corner 1 on +x) by the
//! rigid motions of the star development (star frame of a corner of F ← G's frame), keyed by
//! (face, motion) — never by vertex ids, since after intrinsic flips a face may repeat a vertex
//! and a vertex pair may bound several edges; a triangle reached twice with different motions
//! (a short loop) gives two lifts whose functions add up. A lift's knot clouds are carried from
//! the star frames by the same rigid motions, so the values do not depend on the face the point
//! is given in (chart independence: tests/dms_space_test.cpp).
//!
//! Evaluation cost. A lift is evaluated in its own face's frame (the point moved there by the
//! inverse motion; gradients rotated back), where its knots, d_β and the box of every cloud
//! prefix are stored once per face. The DMS sets V(a, b, c) = {t_{i,0..a−1}, t_{j,0..b−1},
//! t_{k,0..c−1}} (V_β = V(β + 1)) with W = the last knot of each cloud (DMS 1992, §4) recur to
//! V(a−1, b, c), V(a, b−1, c), V(a, b, c−1): all sets with a, b, c ≥ 1 are filled bottom-up in a
//! dense table (C(n+3, 3) entries), values and first derivatives together (∇M(V) = n Σ ∇λ_w
//! M(V∖w) reuses the children), no hashing, no allocation. A set whose prefix boxes miss the
//! point is zero. Sets that have lost a whole cloud hug an edge; they are skipped when their
//! knots lie strictly (beyond a rounding margin) on one side of the line through the point
//! parallel to that edge, else SimplexSplineMemo evaluates them (greedy W, bitmask memo). A
//! lift whose knot box misses the point is skipped (timings: bench/spline_eval_bench.cpp).
//!
//! Domain boundary. Faces outside the domain (atlas.excluded_face: the singular vertex's star;
//! the mesh boundary) carry no basis functions. The domain's functions still sum to one up to
//! the boundary when the boundary vertices' clouds are placed so that some completion of the
//! triangulation beyond the boundary has functions vanishing on the domain — then the DMS
//! identities of the completed triangulation hold on the domain with the domain's functions
//! alone. A boundary vertex v with domain angle θ_v (its star frame's fan from the ray at 0 to
//! the ray at θ_v):
//!   θ_v ≥ π (a reflex corner: the hole loop of genus ≥ 2, holes in open scans): t_{v,1..n} on
//!     the two boundary rays, alternately, at distances ρ_v (n+k)/(2n). The exterior sector is
//!     convex; every triangle of a completion beyond v has its knots in it.
//!   θ_v < π (a convex corner: an open scan's outer boundary, the removed star of genus 0):
//!     t_{v,1..n} on the exterior bisector, at angle π + θ_v/2, at the same distances. A ghost
//!     triangle across a boundary edge vw then has all its knots in the closed outer half-plane
//!     of the line vw, and a fan of ghost triangles filling v's exterior (each spanning less
//!     than π, one ghost vertex on the bisector) has its knots in cones of v that miss the
//!     domain sector.
//! tests/dms_space_test.cpp checks the partition of unity and the reproduction of polynomials
//! up to the boundary of a disk and of an annulus with both kinds of corner, n = 2..5. The
//! splines lose smoothness on the knot lines through the collinear knots, which meet the domain
//! only at v.
//!
//! Controls: (n+1)(n+2)/2 per domain face, index offset(face) + index(β) (multi_indices()
//! order). initial_controls: the paper's uniform subdivision c_β^I = (β0 p_i + β1 p_j + β2 p_k)/n.
//! Fairing: midpoint quadrature on a k × k split of each face (k = fairing_grid), optionally graded
//! towards the corners (graded_fairing); not exact, since the DMS pieces are not polynomial on a
//! face.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/spline/simplex_spline.h"
#include "msp/spline/spline_space.h"
#include "msp/spline/star_frames.h"

namespace msp {

struct DmsOptions {
  static constexpr int max_degree = 5;  //!< the evaluator's tables are sized for it
  int degree = 3;               //!< n, 1 ≤ n ≤ 5 (3(n+1) ≤ 18 knots per triangle)
  double cloud_fraction = 0.15; //!< ρ_i / smallest inradius of i's star faces, in (0, 0.5]
  //! k: k² midpoint nodes per face, 1 ≤ k ≤ 64 (too few leave modes that oscillate between the
  //! nodes unfaired, where the data do not determine the controls).
  int fairing_grid = 8;
  //! Grade the grid's corner cells towards the corners down to ρ_v / 2, at most three 1-to-4
  //! splits (DmsSpace::fairing_nodes).
  //! It holds down the bends within the knot clouds, where the plain grid has no node and a scan
  //! rarely a point (the surface overshoots there otherwise). The price: a node within ρ_v of v
  //! sees the functions of all of v's star, so every star becomes one dense block of the normal
  //! equations (several times the fit's time and memory on large domains).
  bool graded_fairing = true;
  bool is_valid(std::string* why = nullptr) const;
};

//! A triangle G unfolded into a face's frame: x_face = rotation · x_G + translation.
struct DmsLift {
  int face = -1;
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Vector2d box_min = Eigen::Vector2d::Zero(), box_max = Eigen::Vector2d::Zero();  //!< of its knots
};

//! One basis function at a point with derivatives up to second order (face frame).
struct DmsBasisValue {
  int control = -1;
  int lift = -1;  //!< index into lifts(face)
  int beta = -1;  //!< index into multi_indices()
  SimplexSplineValue n;  //!< N_β^I and its derivatives
};

class DmsSpace final : public SplineSpace {
 public:
  //! \throw InvalidInput for invalid options, a projective atlas or one of another
  //!        triangulation, a vertex whose domain faces form several fans, a boundary vertex
  //!        whose domain angle is 2π or more, or a face where the DMS condition cannot be met
  //!        (named).
  DmsSpace(const IntrinsicTriangulation& tri, const ChartAtlas& atlas, const DmsOptions& options = {});

  std::string scheme() const override { return "dms"; }
  int degree() const override { return n_; }
  const IntrinsicTriangulation& triangulation() const override { return *tri_; }
  bool in_domain(int face) const override { return in_domain_[face] != 0; }
  int n_control_points() const override { return n_domain_faces_ * n_beta(); }
  //! The face's own frame: corner 0 at the origin, corner 1 on +x, corner 2 above.
  std::array<Eigen::Vector2d, 3> uv_corners(int face) const override { return face_frame_[face]; }
  void basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const override;
  //! Sums the basis functions directly (no BasisRow): the same sums as the default.
  SplinePoint evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const override;
  std::vector<FairingNode> fairing_nodes(int face) const override;
  std::vector<Vec3> initial_controls(const std::vector<Vec3>& points) const override;

  //! The basis functions not vanishing at a point with derivatives up to `derivatives` (0..2);
  //! barycentric coordinates of the face (slightly outside the face is allowed). \pre in_domain.
  void basis_values(int face, const Eigen::Vector3d& barycentric, int derivatives, std::vector<DmsBasisValue>& out) const;

  int n_beta() const { return static_cast<int>(beta_.size()); }
  //! The multi-indices β, |β| = n, in control order.
  const std::vector<std::array<int, 3>>& multi_indices() const { return beta_; }
  //! Control index of (face, β index); −1 outside the domain.
  int control_index(int face, int beta) const { return offset_[face] < 0 ? -1 : offset_[face] + beta; }
  int n_domain_faces() const { return n_domain_faces_; }
  //! Knot cloud of vertex v in its star frame (empty if v is not a domain vertex) and ρ_v.
  const std::vector<Eigen::Vector2d>& knot_cloud(int v) const { return cloud_[v]; }
  double cloud_radius(int v) const { return radius_[v]; }
  //! Whether v is a domain vertex on the domain boundary (its domain faces do not close up).
  bool is_boundary_vertex(int v) const { return boundary_vertex_[v] != 0; }
  //! The 3(n+1) knots of a domain face in its own frame, cloud-major: t_{corner c, r} at
  //! c(n+1) + r.
  const std::vector<Eigen::Vector2d>& face_knots(int face) const { return face_knots_[face]; }
  //! The triangles that may contribute on a face, unfolded into its frame (lifts(face)[0] is the
  //! face itself, identity motion).
  const std::vector<DmsLift>& lifts(int face) const { return lifts_[face]; }
  //! Knots of lift l of a face in the face's frame (as face_knots).
  std::vector<Eigen::Vector2d> lift_knots(int face, int lift) const;
  //! d_β^I of a domain face and β index.
  double knot_determinant(int face, int beta) const { return det_[face][beta]; }
  //! min over domain faces and knot triples of det(t_{i,a}, t_{j,b}, t_{k,c}) / (2 area(I)).
  double min_knot_determinant_ratio() const { return min_ratio_; }
  double max_cloud_radius() const;
  double seconds = 0;  //!< construction time

 private:
  const IntrinsicTriangulation* tri_;
  int n_ = 3, grid_ = 4;
  bool graded_ = false;
  std::vector<char> in_domain_, boundary_vertex_;
  int n_domain_faces_ = 0;
  std::vector<int> offset_;
  std::vector<std::array<int, 3>> beta_;
  std::vector<std::uint32_t> beta_mask_;
  std::vector<std::array<int, 3>> beta_w_;
  std::vector<std::vector<int>> out_;
  std::vector<StarMotion> star_motion_;
  std::vector<std::array<Eigen::Vector2d, 3>> face_frame_;
  std::vector<std::vector<Eigen::Vector2d>> cloud_, face_knots_;
  std::vector<double> radius_;
  std::vector<double> fan_angle_;
  std::vector<unsigned char> boundary_mask_;  // per face: bit c = side opposite c on the boundary, bit 3+c = corner c a boundary vertex
  bool on_boundary(int face, const Eigen::Vector3d& barycentric) const;  // a boundary vertex's domain angle (its star frame's last boundary ray)
  std::vector<std::vector<double>> det_;
  std::vector<std::vector<DmsLift>> lifts_;
  double min_ratio_ = 0;
  // The evaluator's copies, flat (one random face costs few cache lines): the knots of every
  // face G in G's frame at 3(n+1)G (as face_knots), d_β^G at n_beta()·G, and the lifts of every
  // face F from lift_begin_[F]: their knot boxes (min x, min y, max x, max y), motions
  // (rotation column-major, translation) and faces.
  std::vector<Eigen::Vector2d> flat_knots_;
  std::vector<double> flat_det_, lift_box_, lift_motion_;
  std::vector<int> lift_begin_, lift_face_;
  std::array<std::array<std::uint32_t, 8>, 3> prefix_mask_{};  //!< knots t_{c,0..r−1} as bits
  void develop_stars();
  void build_clouds(const DmsOptions& options);
  void build_lifts();
  void build_tables();
  template <class Sink>
  void visit_basis(int face, const Eigen::Vector3d& barycentric, int derivatives, Sink&& sink) const;
};

}  // namespace msp
