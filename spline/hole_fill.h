#pragma once
//! Closing the singular hole of a manifold spline: the spline domain excludes the
//! singular vertex v*'s star (Gu, He, Jin, Luo, Qin, Yau, "Manifold splines with a single
//! extraordinary point", 2008, §5: the surface is the spline over M \ star(v*) plus a patch
//! that fills the hole). msp fills it with one patch per hole edge, cubic Hermite toward the apex, G¹
//! with the spline along the seam and meeting the other patches C⁰ along shared rays.
//!
//! The hole. For genus ≥ 2 the atlas excludes v*'s star (ChartAtlas::excluded_face; those
//! faces stay in the triangulation); for genus 0 the flat metric removed v* and its star
//! (SingularVertexReport::star_removed), so the hole is the triangulation's one boundary loop.
//! Hole edge i runs from a_i to b_i = a_{i+1} with the hole on its LEFT: it is the reverse of
//! the domain halfedge h_i (a_i = head(h_i), b_i = tail(h_i)), so the loop goes around the hole
//! counter-clockwise seen from outside and the patch orientation ∂S/∂t × ∂S/∂r agrees with the
//! spline normal.
//!
//! Patch i (t along the edge from a to b, r ∈ [0, 1] toward the apex):
//!   S(t, r) = h00(r) c(t) + h10(r) d(t) + h01(r) P* + h11(r) m(t)
//! with the cubic Hermite basis h00 = 2r³−3r²+1, h10 = r³−2r²+r, h01 = −2r³+3r², h11 = r³−r²;
//!   c(t) = s((1−t) a + t b)   the seam, from the face of h_i (two quadratic Bézier pieces,
//!                              split at the Powell–Sabin point R of the edge);
//!   d(t)                      ∂S/∂r on the seam: a tangent vector of the spline at c(t) that
//!                              equals J_a D_a at t = 0 and J_b D_b at t = 1 (HoleDirection);
//!   m(t) = (I − N Nᵀ)(P* − c(t)), N the apex normal (normalised mean of the spline normals
//!                              along the seam), so every patch reaches P* tangent to N⊥.
//! D_a (per hole-loop position, shared by the two patches at a) is the bisector of the hole's
//! sector at a in a's home chart: the outgoing hole edge's direction rotated counter-clockwise
//! by π − θ/2, θ the domain's corner-angle sum at a (the same as the unit bisector of the two
//! edges' perpendiculars into the hole when θ < 2π, and defined for any θ), scaled so that
//! |J_a D_a| = |P* − c(a)|. Since d(t) and c'(t) = J(t)(b − a) both lie in the spline's tangent
//! plane, ∂S/∂r(t, 0) = d(t) makes the patch G¹ with the spline; patches sharing a are C⁰
//! (same ray curve) but in general not G¹ with each other.
//!
//! d(t) between the ends. The obvious d(t) = J(t) D(t), D linear in the face's chart
//! (HoleDirection::chart_linear), has d'(t) ∋ J'(t) D: the spline's second derivative times
//! |D|. Near the cone of a genus ≥ 2 metric (angle 2π(2g−1)) the chart's conformal factor
//! changes fast and |D| is several chart edge lengths, so that term dominates ∂S/∂t and folds
//! the patch: a third of the interior samples can have normals against N, the normal flipping
//! at the PS point R of each seam edge (tests/hole_fill_test.cpp). The default
//! HoleDirection::tangent_projection projects the straight 3D blend of the two end vectors onto
//! the spline's tangent plane, chart-free: no such flips, though the patches still meet at
//! creases where the hole loop has sharp corners.
//!
//! J along the seam is affine on each of the two sub-segments (each lies in one mini-triangle of
//! the 6-split, where s is quadratic), so J(t) is interpolated exactly from J at a, R and b, and
//! ∂S/∂t uses its piecewise-constant derivative (∂S/∂t jumps at t_R, as s is only C¹). Not
//! guaranteed: that patches do not intersect each other or the spline, nor that the patch
//! orientation agrees with the spline's where the spline itself folds along the seam (then
//! tangent_projection, which follows ℝ³, reports those samples as flipped, and chart_linear,
//! which follows the chart, does not); samples_against_apex_normal hints at folds inside.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/spline/powell_sabin.h"

namespace msp {

//! One seam edge: the domain halfedge h (slot `corner` of `face`, from corner c to c+1) whose
//! other side is the hole.
struct HoleEdge {
  int face = -1;
  int corner = -1;
  int halfedge = -1;
  int vertex_a = -1, vertex_b = -1;  //!< the hole edge a → b: head(h) → tail(h)
};

struct HoleBoundary {
  std::vector<HoleEdge> edges;  //!< loop order: edges[i].vertex_b == edges[i+1].vertex_a
  Vec3 apex = Vec3::Zero();     //!< P*, the 3D position of v*
  int singular_vertex = -1;     //!< v*: triangulation index (genus ≥ 2) or input index (genus 0)
  bool star_removed = false;    //!< genus 0
  bool empty() const { return edges.empty(); }
};

//! The hole of a flat atlas: genus ≥ 2 — the domain halfedges whose twins are excluded faces;
//! genus 0 (star removed) — the triangulation's boundary loop, each vertex of which must be an
//! input-mesh neighbour of v* (checked through FlatMetricResult::input_vertex). Empty when
//! there is no singular vertex (tori, open surfaces).
//! \param domain_mesh the mesh compute_flat_atlas was given (P* for genus 0 is its v*)
//! \throw InvalidInput if the hole boundary is not one closed loop, or (genus 0) domain_mesh
//!        does not hold v* or a loop vertex is not a neighbour of v* in it.
HoleBoundary find_hole_boundary(const FlatAtlasResult& atlas, const TriangleMesh& domain_mesh);

//! P* of find_hole_boundary: FlatMetricResult::mesh's v* (genus ≥ 2), domain_mesh's v*
//! (genus 0, where v* is not in the metric's mesh). \throw InvalidInput if there is no v*.
Vec3 default_hole_apex(const FlatAtlasResult& atlas, const TriangleMesh& domain_mesh);

//! How d(t), the patch's ∂S/∂r on the seam, runs between the shared end values J_a D_a, J_b D_b.
enum class HoleDirection {
  //! d(t) = J(t) D(t), D(t) = (1−t) D_a + t D_b in the face's chart. d'(t) contains J'(t) D: the
  //! spline's second derivative times |D|, which near a cone of large angle (chart edges much
  //! shorter than |D|, the conformal factor varying fast) folds the patch.
  chart_linear,
  //! d(t) = (I − n nᵀ) w(t), w(t) = (1−t) J_a D_a + t J_b D_b in ℝ³, n(t) the spline normal: the
  //! same end values and tangent plane, and the chart's conformal factor does not enter d'(t).
  tangent_projection,
  //! d(t) = (I − n nᵀ)(P* − c(t)): the chord to the apex projected onto the spline's tangent
  //! plane. Chart-free and always aimed into the hole; equal for the two patches at a shared
  //! vertex (it depends on c, n and P* only), so rays stay C⁰.
  toward_apex,
};

struct HoleFillOptions {
  HoleDirection direction = HoleDirection::tangent_projection;
  //! Measurement samples per patch: t at `samples` + 1 points of [0, 1] (the seam and the
  //! rays), r at `samples` points of [0, 1) (the apex, where ∂S/∂t = 0, is left out).
  int samples = 16;
  bool is_valid(std::string* why = nullptr) const;
};

//! The data of one patch, in the assembly chart of its face (Powell–Sabin) or in the face's
//! SplineSpace::uv_corners frame (the other schemes).
struct HolePatch {
  HoleEdge edge;
  int chart = -1;                                         //!< the face's assembly chart; −1: the face's uv frame
  int loop_a = -1, loop_b = -1;                           //!< hole-loop positions of a and b (indices of D)
  double split_t = 0.5;                                   //!< t of the edge's PS point R
  std::array<Vec3, 5> seam{};                             //!< Bézier ordinates a, mid(a,R), R, mid(R,b), b (PS)
  std::array<Eigen::Matrix<double, 3, 2>, 3> jacobian{};  //!< J at a, R, b (at a, −, b for the other schemes)
  Eigen::Vector2d uv_a = Eigen::Vector2d::Zero(), uv_b = Eigen::Vector2d::Zero();                //!< chart coordinates
  Eigen::Vector2d direction_a = Eigen::Vector2d::Zero(), direction_b = Eigen::Vector2d::Zero();  //!< D_a, D_b
  Vec3 tangent_a = Vec3::Zero(), tangent_b = Vec3::Zero();  //!< d at a and b: J_a D_a, J_b D_b
};

//! A hole surface other than the Hermite patches (spline/subdivision_hole_fill.h): S(patch, t, r)
//! in the same (t, r) parameterisation of patch i's triangle (a_i, b_i, P*), with ∂S/∂t, ∂S/∂r.
class HoleSurface {
 public:
  virtual ~HoleSurface() = default;
  virtual Vec3 evaluate(int patch, double t, double r, Vec3* dt, Vec3* dr) const = 0;
};

struct HoleFill {
  std::vector<HolePatch> patches;   //!< one per hole edge, loop order
  //! When set, evaluate() and normal() use this surface instead of the Hermite patches (the
  //! patches' data still give the chart uvs and D).
  std::shared_ptr<const HoleSurface> surface;
  Vec3 apex = Vec3::Zero();         //!< P*
  Vec3 apex_normal = Vec3::Zero();  //!< N
  HoleDirection direction = HoleDirection::tangent_projection;
  //! Per hole-loop position i (vertex a_i): D in its home chart, the home chart, θ (radians).
  std::vector<Eigen::Vector2d> home_direction;
  std::vector<int> home_chart;
  std::vector<double> domain_angle;
  //! Set for a fill built on a scheme other than Powell–Sabin: c(t) and J(t) are then evaluated
  //! on that spline (exact), J'(t) by central differences (step 1e-5 in t); the space must
  //! outlive the fill. Null for Powell–Sabin, whose seam pieces are stored exactly.
  const SplineSpace* seam_space = nullptr;
  std::vector<Vec3> seam_control;

  // ---- measurements (HoleFillOptions::samples) ----
  double hole_gap = 0;                  //!< max |S(t,0) − s| / bounding-box diagonal of the control points
  double hole_normal_jump_deg = 0;      //!< max angle(∂S/∂t × ∂S/∂r at r = 0, spline normal)
  int flipped = 0;                      //!< seam samples where the patch normal opposes (or lacks) the spline's
  //! seam samples where the spline's Jacobian has rank < 2 (|du × dv| ≤ 1e-10 |du||dv|): no
  //! tangent plane to compare with, left out of hole_normal_jump_deg and flipped
  int degenerate_seam_samples = 0;
  double internal_gap = 0;              //!< max |S_i(1, r) − S_{i+1}(0, r)| / diagonal along shared rays
  double internal_normal_jump_deg = 0;  //!< max angle between the normals of adjacent patches there
  //! Samples with r ∈ (0, 1) whose patch normal has a non-positive component along N: not an
  //! error in itself (a saddle-shaped hole), a hint of folds.
  int samples_against_apex_normal = 0;
  double seconds = 0;

  int n_patches() const { return static_cast<int>(patches.size()); }
  //! S(t, r) of a patch, with ∂S/∂t and ∂S/∂r when asked for. At t = split_t, ∂S/∂t is the
  //! one-sided derivative from t > split_t. \throw InvalidInput if patch is out of range.
  Vec3 evaluate(int patch, double t, double r, Vec3* dt = nullptr, Vec3* dr = nullptr) const;
  //! ∂S/∂t × ∂S/∂r normalised; N at r = 1; zero where the cross product vanishes.
  Vec3 normal(int patch, double t, double r) const;
  //! Chart coordinates (the patch's chart) continuing the spline's: uv(seam point) + r·D(t), with
  //! D(t) = J(t)⁺ d(t) for tangent_projection.
  Eigen::Vector2d chart_uv(int patch, double t, double r) const;
};

//! Builds and measures the patches; P* is hole.apex (find_hole_boundary sets it to
//! default_hole_apex; set another point to move the apex). An empty hole gives an empty HoleFill.
//! \throw InvalidInput if control has the wrong size, options are invalid, an edge names no
//!        domain face or its corner does not match its halfedge, the loop does not close, the
//!        domain fan at a loop vertex does not join its two hole edges, a spline Jacobian
//!        vanishes along the hole direction, P* is not finite or lies on the seam (within 1e-12 of
//!        the control points' bounding-box diagonal at a loop vertex), or the seam
//!        normals cancel (no apex normal).
HoleFill build_hole_fill(const PowellSabinSpace& space, const std::vector<Vec3>& control, const HoleBoundary& hole,
                         const HoleFillOptions& options = {});

//! Fills HoleFill's measurement fields by sampling the fill against the spline
//! (HoleFillOptions::samples per patch); build_hole_fill calls it, and so does a fill whose
//! surface was replaced.
void measure_hole_fill(HoleFill& fill, const SplineSpace& space, const std::vector<Vec3>& control, int samples);

//! The same fill for any scheme on the flat metric's triangulation (DMS): D_a is built in the
//! frame of the outgoing hole edge's face and carried into the other patch's face by the
//! rotations that match the shared edges of the domain fan around a (no atlas chart is needed);
//! the seam is evaluated on the spline (see HoleFill::seam_space). G¹ with the spline as above,
//! up to the rounding of the evaluation.
HoleFill build_hole_fill(const SplineSpace& space, const std::vector<Vec3>& control, const HoleBoundary& hole,
                         const HoleFillOptions& options = {});

}  // namespace msp
