#pragma once
//! An alternative fill of the singular hole (`msp fit --hole-fill subdivision`): the
//! Loop subdivision limit surface of a small control mesh around the singular vertex, fitted to
//! the spline by linear least squares. Where the Hermite fill of spline/hole_fill.h is G¹ with
//! the spline exactly but meets its own patches only C⁰ (creases between patches where the hole
//! loop has sharp corners), this fill is one smooth surface: its patches are the limit surface on the
//! faces of v*'s star, so adjacent patches share their edge exactly and are C¹ across it (Loop,
//! "Smooth subdivision surfaces based on triangles", MSc thesis, Utah 1987; evaluated through
//! OpenSubdiv's patch table, exact box splines away from the extraordinary vertices, Stam,
//! "Evaluation of Loop subdivision surfaces", SIGGRAPH 1998 — see spline/loop_space.h). Its
//! contact with the spline along the seam is only approximate: positions and the G¹ condition
//! are least-squares targets, not constraints (HoleFill::hole_gap, hole_normal_jump_deg say
//! how close it came).
//!
//! Construction.
//!  1. The Hermite fill build_hole_fill(space, control, hole, {chart_linear, samples}) gives the
//!     patches' data (edges, chart uvs, D, the apex normal N); only HoleFill::surface is
//!     replaced, and measure_hole_fill then measures the new surface exactly as the Hermite one.
//!  2. The local control mesh: vertex 0 is the apex P*; then the hole-loop vertices and the
//!     vertices of `rings` rings of domain faces around the loop (ring 1: the domain faces with
//!     a corner on the loop; ring j+1: the domain faces with a corner on ring j's faces). Its
//!     faces are those domain faces, corner order kept, and the star faces (P*, a_i, b_i): hole
//!     edge a → b has the hole on its left, so the star face holds the halfedge a → b opposite
//!     to the domain halfedge b → a and the mesh is consistently oriented. The mesh must be a
//!     simple oriented manifold with the triangulation's own adjacency: the intrinsic
//!     triangulation may hold faces with a repeated vertex, double edges (two edges joining the
//!     same two vertices, which the vertex-indexed mesh would glue) or a loop through a vertex
//!     twice; each is refused with InvalidInput (the caller reports the fill unavailable).
//!     The mesh's initial vertex positions are `points` (the domain's 3D vertices) and P*; they
//!     fix the LoopSpace's uv frames only. The mesh is then split 1-to-4 `refinement` times
//!     (new vertices at edge midpoints, topology only): the control mesh of the fit, whose
//!     vertices are all free (the surface is the Loop limit of the refined mesh, not of a
//!     subdivided coarse one), so that a domain face holds 4^refinement control faces.
//!  3. The control positions X of that mesh minimise, all coordinates together (the G¹ rows
//!     couple them), a sum of squared dimensionless residuals:
//!       (a) faces:  |S(f, β) − s(f, β)| / diag at the degree-`face_lattice` lattice points β of
//!                   every local domain face f, S evaluated in f's child that holds β (weight 1;
//!                   `outer_ring_weight` on the outermost ring, whose corners include the local
//!                   mesh's boundary, where the limit follows Loop's boundary rules);
//!       (b) seam:   `seam_weight` · |S − c(t)| / diag and `normal_weight` · (n · ∂S/∂r) / |P* − c(t)|
//!                   at `seam_samples` + 1 points of every hole edge, ∂S/∂r the limit surface's
//!                   derivative toward the apex on the star face and n the spline normal (the
//!                   second is the sine of the angle by which ∂S/∂r leaves the spline's tangent
//!                   plane: zero for G¹);
//!                   If the solution folds at the seam (the limit normal opposes the spline's at a
//!                   seam sample), it is solved again with the extra target
//!                   `direction_weight` · |∂S/∂r − d(t)| / |P* − c(t)|, d(t) the cross vector of the
//!                   tangent_projection Hermite fill (tangent to the spline, into the hole), which
//!                   fixes the side ∂S/∂r points to (needed on a sphere whose tangent-plane spline
//!                   nearly creases along the seam: its normal turns by ~30° within 1/16 of a face);
//!       (c) apex:   `apex_weight` · |S(P*) − P*| / diag, S(P*) the limit position of vertex 0;
//!       (d) fairing: `smoothing` · the Loop thin-plate energy (LoopSpace::fairing_nodes) of
//!                   every local face (s_uu in 1/length, node weights areas: dimensionless), so
//!                   that the system is well posed whatever the sampling;
//!     diag the bounding-box diagonal of the spline's control points. The normal equations are
//!     solved by a sparse Cholesky factorisation (Eigen::SimplicialLDLT).
//!  4. Patch i of the surface is the star face (P*, a_i, b_i): (t, r) ↦ the point
//!     (1−r)((1−t) a + t b) + r P* of that face, i.e. barycentric (r, (1−r)(1−t), (1−r)t), where the
//!     limit surface is evaluated (in the child face of the refined mesh that holds it, see
//!     SubdivisionHoleSurface::locate); ∂S/∂t, ∂S/∂r follow by the chain rule from LoopSpace's
//!     derivatives in that child's uv_corners frame. Orientation: ∂S/∂t × ∂S/∂r is a positive
//!     multiple of the limit normal of the (P*, a, b) face, which agrees with the spline's.
//!
//! Not guaranteed: the seam contact (it is a fit: hole_gap and hole_normal_jump_deg are small,
//! not zero, and grow where a Loop surface on this control mesh cannot follow the spline), that
//! S(t, 1) = P* (a soft target) and that the apex tangent plane is N⊥. Exact by construction (up
//! to rounding): C⁰ and C¹ between adjacent patches away from P* (OpenSubdiv's Gregory end caps
//! approximate the limit in the 2^-isolation_level neighbourhoods of the extraordinary vertices;
//! they share their boundary curves but are only approximately tangent-continuous there).
//! tests/subdivision_hole_fill_test.cpp compares the seam and the internal normal jumps with the
//! Hermite fill's.
#include <memory>
#include <string>
#include <vector>

#include "msp/spline/hole_fill.h"
#include "msp/spline/loop_space.h"
#include "msp/spline/spline_space.h"

namespace msp {

struct SubdivisionHoleFillOptions {
  int rings = 3;  //!< rings of domain faces around the hole loop (≥ 1)
  //! 1-to-4 splits of the local mesh before the fit (see 2.): 4^refinement control faces per
  //! domain face. 0 leaves one control point per vertex, too few to follow the spline (3 per
  //! vertex, quadratic pieces); each level shrinks hole_gap and multiplies the time.
  int refinement = 2;
  int face_lattice = 8;      //!< samples per face: the (d+1)(d+2)/2 points of the degree-d lattice (≥ 1)
  int seam_samples = 16;     //!< seam samples per hole edge: t = k / seam_samples, k = 0..seam_samples (≥ 1)
  double seam_weight = 10;   //!< (b) positions
  double normal_weight = 1;  //!< (b) the G¹ condition n · ∂S/∂r = 0 (w_g)
  //! (b) ∂S/∂r ≈ d(t), the tangent_projection Hermite fill's cross vector (into the hole), only in a
  //! second solve when the first (without it) folds: a seam sample's limit normal opposes the
  //! spline's (w_d; 0: never).
  double direction_weight = 0.03;
  double apex_weight = 1;          //!< (c)
  double outer_ring_weight = 0.1;  //!< (a) on the outermost ring's faces
  double smoothing = 1e-6;         //!< (d)
  int isolation_level = 6;         //!< LoopOptions::isolation_level of the local LoopSpace
  int samples = 16;                //!< HoleFillOptions::samples of the Hermite fill and the measurement
  bool is_valid(std::string* why = nullptr) const;
};

//! What the fit reached (relative to the bounding-box diagonal of the spline's control points).
struct SubdivisionFitReport {
  int n_vertices = 0, n_faces = 0, n_star_faces = 0;  //!< the local control mesh
  int n_rows = 0, n_unknowns = 0;                     //!< of the least-squares system
  double face_rms = 0, face_max = 0;                  //!< (a) |S − s| / diag over the face samples
  double inner_face_max = 0;                          //!< (a) the same without the outermost ring
  double seam_rms = 0, seam_max = 0;                  //!< (b) |S − c| / diag over the seam samples
  double seam_normal_max_deg = 0;  //!< (b) max angle of the limit normal from the spline normal at the seam samples
  double apex_gap = 0;             //!< (c) |S(P*) − P*| / diag
  double residual_rms = 0;         //!< rms of all weighted residuals (a)–(d) at the solution
  double direction_weight = 0;     //!< the w_d of the solution: 0, or options' after a fold
  double seconds = 0;
};

//! The fitted limit surface, as HoleFill::surface. Thread-safe (const queries only).
class SubdivisionHoleSurface final : public HoleSurface {
 public:
  SubdivisionHoleSurface(std::shared_ptr<const LoopSpace> loop, std::vector<Vec3> control, std::vector<int> star_face,
                         int refinement, std::vector<int> local_vertex, SubdivisionFitReport report);
  //! \throw InvalidInput if patch is out of range.
  Vec3 evaluate(int patch, double t, double r, Vec3* dt, Vec3* dr) const override;

  const LoopSpace& loop_space() const { return *loop_; }
  const std::vector<Vec3>& control() const { return control_; }  //!< fitted, local vertex order
  //! Triangulation vertex of each local vertex; −1 for vertex 0 (the apex) and the vertices the
  //! refinement added.
  const std::vector<int>& local_vertex() const { return local_vertex_; }
  //! Coarse local face of patch i: (apex, a_i, b_i); its children after the refinement are
  //! the faces 4^refinement · star_face[i] + …, found by locate().
  const std::vector<int>& star_face() const { return star_face_; }
  int refinement() const { return refinement_; }
  const SubdivisionFitReport& report() const { return report_; }

  //! A point of a coarse face (barycentric b) in the face of the `levels`-times split mesh that
  //! holds it: child s of face f is 4f + s (S0 = (c0, m01, m20), S1 = (m01, c1, m12),
  //! S2 = (m20, m12, c2), S3 = (m12, m20, m01)); its barycentric coordinates there are affine
  //! in b with derivative `scale` = Π(±2) (−2 for S3, whose orientation of the parameter is
  //! reversed): d(child barycentric) = scale · d(b).
  struct Located {
    int face = -1;
    Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
    double scale = 1;
  };
  static Located locate(int face, Eigen::Vector3d barycentric, int levels);

 private:
  std::shared_ptr<const LoopSpace> loop_;
  std::vector<Vec3> control_;
  std::vector<int> star_face_;
  int refinement_ = 0;
  std::vector<int> local_vertex_;
  SubdivisionFitReport report_;
};

//! The subdivision fill (see the top of this file). `points`: the 3D position of every vertex of
//! space.triangulation(). Returns the Hermite fill's data with `surface` set to a
//! SubdivisionHoleSurface and the measurements of measure_hole_fill(fill, space, control,
//! options.samples); seconds is the whole build. An empty hole gives an empty HoleFill.
//! \throw InvalidInput if the options are invalid, control or points have the wrong size,
//!        build_hole_fill refuses the hole, the local control mesh is not a simple oriented
//!        manifold (see 2.), or the LoopSpace on it cannot be built.
HoleFill build_subdivision_hole_fill(const SplineSpace& space, const std::vector<Vec3>& control,
                                     const HoleBoundary& hole, const std::vector<Vec3>& points,
                                     const SubdivisionHoleFillOptions& options = {});

//! The SubdivisionHoleSurface of a fill, or null when the fill is not one.
const SubdivisionHoleSurface* subdivision_surface(const HoleFill& fill);

}  // namespace msp
