#pragma once
//! The affine atlas of a flat metric, after Gu, He, Jin, Luo, Qin, Yau,
//! "Manifold splines with a single extraordinary point" (2008), §4 step 4: an open cover of the
//! surface minus the singular vertex's star by
//!   * the central chart — the interior of the fundamental domain: every face with its layout
//!     coordinates (atlas/charts/planar_layout.h), adjacent only across non-cut edges;
//!   * one chart per cut-graph chain — a maximal path of cut edges whose inner vertices meet no
//!     other cut edge: the union of the stars of its inner vertices ("the one-rings of the
//!     interior vertices of the loop", the paper's construction; per chain rather than per loop
//!     because the tree paths of several loops coincide near the base vertex, and the union
//!     over a whole loop would be an annulus with no planar chart);
//!   * one chart per cut-graph node — a vertex with cut degree ≠ 2 (branch points, the base
//!     vertex of a torus, ends of cuts on a boundary): its star.
//! The singular vertex's star (the faces at the singular vertex) belongs to no chart.
//!
//! Chart coordinates. Every chart face f carries a rigid motion T(f) and its coordinates are
//! T(f) applied to the face's layout corners. Charts are grown across their interior edges (for
//! a star chart: the edges at one of its centre vertices); crossing a cut edge e from face f₁ to
//! f₂ composes T(f₂) = T(f₁)·M_e⁻¹, where M_e is the rigid motion carrying f₁'s copy of e onto
//! f₂'s copy (fitted to the two end points; it is a deck transformation — atlas/
//! deck_transformations.h). If a chain's star union is not simply connected (a short chain
//! closing around a handle), growing it meets a face whose two neighbours disagree by a whole
//! deck transformation; the chain is then split in two and each half becomes a chart.
//!
//! Transitions. Two charts overlap on their common faces; a connected component of the overlap
//! (faces joined across edges interior to both charts) has one transition map
//! φ = T_b(f)·T_a(f)⁻¹ (chart a → chart b), the same for every face f of the component: a
//! product of deck transformations, so a rigid motion of the plane (a translation on a torus).
//! atlas/charts/atlas_verification.h checks all of this against the coordinates themselves.
//!
//! Motion models. The construction only needs M_e, a group to compose in and inverses, so the
//! same code builds the real projective atlas of a hyperbolic metric (atlas/hyperbolic/hyperbolic_atlas.h): with the
//! layout in the Klein disk, the isometries are Lorentz matrices acting on (x, y, 1) ~ (X, Y, T),
//! i.e. homographies, M_e is the isometry carrying one copy of a chain onto the other, and every
//! T(f) and φ is a 3×3 homography (TransitionKind::projective). MotionModel::rigid is the flat
//! atlas (M_e by rigid Kabsch fit, exact rigid inverses); MotionModel::projective takes M_e from
//! a caller-supplied fitter (atlas/hyperbolic/hyperbolic_geometry.h's isometry through the chain's end
//! points for a Klein layout) and inverts by the general 3×3 inverse. Points are mapped
//! homogeneously (apply_motion).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/charts/planar_layout.h"
#include "msp/atlas/charts/rigid_motion.h"

namespace msp {

//! The group the chart motions and transitions live in.
enum class MotionModel {
  rigid,       //!< rigid motions [R b; 0 0 1] of a flat layout
  projective,  //!< homographies, e.g. hyperbolic isometries of a Klein-disk layout
};

//! Fits the chain motion M: from[i] ↦ to[i] (homogeneous 3×3, any non-zero scale). For a chain
//! of n cut edges it receives 2n pairs, the (tail, head) end points of each edge in the chain's
//! walk order: from is face(h)'s copy, to is face(twin h)'s copy, inner vertices appear twice,
//! from.front() / from.back() are the copies of the chain's first / last vertex (a chain may
//! be a single edge: 2 pairs, 2 distinct points). May throw; the exception propagates.
using ChainMotionFitter =
    std::function<Eigen::Matrix3d(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to)>;

struct ChartAtlasOptions {
  //! The vertex whose star no chart covers (the cone of a one-singularity metric); −1: none.
  int singular_vertex = -1;
  //! Growing a chart, a face reached again with coordinates differing by more than this
  //! (relative to the layout diameter) marks a non-simply-connected chart, which is split.
  //! Far above the layout error (~1e-12), far below any deck translation.
  double split_tolerance = 1e-6;
  //! rigid: flat layouts (the default; results identical to the rigid-only atlas). projective:
  //! the layout coordinates are affine coordinates of a projective plane (Klein disk) and
  //! chain_motion_fitter is required.
  MotionModel model = MotionModel::rigid;
  //! Empty with the rigid model: fit_rigid_motion (deck_transformations.h) over the chain's
  //! edges in edge-index order, exactly as before the fitter existed. Set: called once per
  //! chain (see ChainMotionFitter); with the rigid model its result must be a rigid motion.
  ChainMotionFitter chain_motion_fitter;
  bool is_valid(std::string* why = nullptr) const;
};

enum class ChartKind {
  central,  //!< the fundamental domain
  chain,    //!< stars of the inner vertices of a cut-graph chain (or part of one)
  node,     //!< star of one cut-graph vertex of cut degree ≠ 2
};

enum class TransitionKind {
  identity,     //!< the two charts agree there (e.g. the central chart on its own side of a cut)
  translation,  //!< linear part the identity (to 1e-9)
  rigid,        //!< linear part a rotation (to 1e-9)
  affine,       //!< last row (0, 0, 1) (to tol), any other linear part (never for a flat metric)
  projective,   //!< a homography that is not affine (the Klein-model atlas of a hyperbolic metric)
};

struct AtlasChart {
  ChartKind kind = ChartKind::central;
  std::vector<int> centre_vertices;  //!< chain / node charts: the vertices whose stars it is
  int loop = -1;                     //!< chain charts: CutGraph::loop_of_edge of its edges
  std::vector<int> faces;            //!< in the order they were reached (first: the anchor face)
  std::vector<Eigen::Matrix3d> face_motion;  //!< per chart face: T(f), layout → chart (homogeneous)
  //! Per chart face: corner coordinates, corner c at tail of the c-th halfedge of the face
  //! starting from IntrinsicTriangulation::face_halfedge(f).
  std::vector<std::array<Eigen::Vector2d, 3>> corner_uv;
  //! ChartAtlas::extended only (else empty): per chart face, the low parts of its corner
  //! coordinates (corner_uv + corner_uv_lo to 106 bits) and of T(f)'s translation.
  std::vector<std::array<Eigen::Vector2d, 3>> corner_uv_lo;
  std::vector<Eigen::Vector2d> face_motion_lo;
  //! Per chart face, per corner halfedge slot: whether the edge of that halfedge is interior to
  //! the chart (both faces in it, coordinates glued across it).
  std::vector<std::array<char, 3>> interior_edge;
  double diameter = 0;  //!< bounding-box diagonal of corner_uv
};

struct AtlasTransition {
  int chart_a = -1, chart_b = -1;  //!< chart_a < chart_b; matrix maps chart_a → chart_b coordinates
  std::vector<int> faces;          //!< the overlap component
  //! Homogeneous: [A b; 0 0 1] for the rigid model; a homography scaled to determinant 1 for
  //! the projective one (the chart motions are composed, then φ is normalised once).
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  Eigen::Vector2d translation_lo = Eigen::Vector2d::Zero();  //!< low part of the translation (extended atlas)
  TransitionKind kind = TransitionKind::identity;
};

struct ChartAtlasStats {
  int chains = 0, split_chains = 0, nodes = 0, excluded_faces = 0;
  double seconds = 0;
};

struct ChartAtlas {
  std::vector<AtlasChart> charts;  //!< [0] is the central chart
  std::vector<AtlasTransition> transitions;
  MotionModel model = MotionModel::rigid;  //!< ChartAtlasOptions::model it was built with
  int singular_vertex = -1;
  std::vector<char> excluded_face;  //!< per face: in the singular vertex's star
  double layout_diameter = 0;
  //! Built from a layout in extended precision (PlanarLayout::corner_uv_lo, rigid model): the
  //! chain motions fitted, the chart motions composed and the corners mapped in double-double
  //! (translations to 106 bits), so a small chart far from the origin keeps its digits.
  bool extended = false;
  ChartAtlasStats stats;

  // ---- lookup ----
  //! Charts containing face f, ascending (empty for an excluded face).
  std::vector<int> charts_of_face(int face) const;
  //! Local index of face in chart, −1 if not in it.
  int local_face(int chart, int face) const;
  //! Coordinates in chart of the point with barycentric coordinates (b0, b1, b2) in face (corner
  //! order as in AtlasChart::corner_uv). \throw InvalidInput if the face is not in the chart.
  Eigen::Vector2d coordinates(int chart, int face, const Eigen::Vector3d& barycentric) const;
  //! Index into transitions of the overlap component of charts a, b (either order) containing
  //! face; −1 if the face is not in both. Same chart: −1.
  int transition_index(int chart_a, int chart_b, int face) const;
  //! The map from chart_from's coordinates to chart_to's near face (identity if equal; the
  //! inverse of the stored matrix when chart_from > chart_to: rigid_inverse for the rigid
  //! model, projective_inverse for the projective one).
  //! \throw InvalidInput if the face is not in both charts.
  Eigen::Matrix3d transition(int chart_from, int chart_to, int face) const;

  //! Per face: (chart, local index) pairs, ascending chart.
  std::vector<std::vector<std::array<int, 2>>> face_charts;
  //! Per face: indices into transitions of the overlap components containing it.
  std::vector<std::vector<int>> face_transitions;
};

//! Bounding-box diagonal of a chart's corner coordinates (AtlasChart::diameter); 0 if empty.
double chart_bounding_box_diagonal(const AtlasChart& chart);

//! \pre cut is a cut graph of tri (compute_cut_graph) and layout its development: the flat
//! layout_cut_disk(tri, cut.is_cut_edge) for the rigid model; for the projective model any
//! development whose two copies of every chain differ by a homography (the Klein-disk layout
//! of a hyperbolic metric), with options.chain_motion_fitter to fit it.
//! \throw InvalidInput on size mismatches or invalid options (projective without a fitter).
ChartAtlas build_chart_atlas(const IntrinsicTriangulation& tri, const CutGraph& cut, const PlanarLayout& layout,
                               const ChartAtlasOptions& options = {});


//! identity / translation / rigid / affine / projective. m is first scaled to m(2,2) = 1 (a
//! no-op for an affine matrix); it is projective when m(2,2) = 0 or the perspective row
//! |(m(2,0), m(2,1))|·scale exceeds tol (the relative change of the homogeneous weight over a
//! chart of diameter scale); otherwise it is classified by its linear part, with tolerance tol
//! (absolute, on matrix entries) and the translation relative to scale.
TransitionKind classify_transition(const Eigen::Matrix3d& m, double scale, double tol = 1e-9);

const char* to_string(ChartKind kind);
const char* to_string(TransitionKind kind);
const char* to_string(MotionModel model);

}  // namespace msp
