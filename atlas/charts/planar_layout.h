#pragma once
//! Planar layout of a flat metric cut open along a cut graph: the fundamental domain of the cut
//! surface. The surface is sliced along the cut edges (boundary edges are always cut), which gives
//! vertex copies (one per side of the cut), and the resulting piece is developed into the plane
//! face by face: each face is glued to an already placed neighbour across a non-cut edge, its
//! third vertex placed from the shared edge's endpoints with the face's corner angles (Gu, He,
//! Jin, Luo, Qin, Yau, "Manifold splines with a single extraordinary point", 2008, §4 step 4;
//! Jin, Kim, Luo, Gu, "Discrete surface Ricci flow", 2008, §4.2 "embedding"). The gluing order
//! is a Dijkstra front from a central face (the one farthest from the cut in the dual graph),
//! keyed by an accumulated amplification estimate, so chains of placements stay short and avoid
//! crossing thin triangles. An optional global polish (2D as-rigid-as-possible local/global
//! iterations, Sorkine & Alexa 2007, on per-copy positions with per-face rotations) spreads the
//! closure error of a metric that is flat only up to the flow's tolerance.
//!
//! Not guaranteed: the layout is an immersion, not an embedding (around a cone vertex of angle
//! 6π the domain overlaps itself); no attempt is made to make the cut's two sides line up with
//! each other (that is the deck transformations, atlas/flat/deck_transformations.h).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/core/precision.h"

namespace msp {

struct PlanarLayoutOptions {
  //! Face to start from; −1 chooses the face farthest (in dual-graph steps) from the cut.
  int root_face = -1;
  //! Run the least-squares polish after the gluing. It is kept only if it lowers the max
  //! relative edge error and flips no triangle (PlanarLayout::polish_accepted says which).
  //! Skipped when the gluing closed no cycle (non-cut dual graph a tree: nothing to spread).
  bool polish = true;
  //! Most local/global rounds (each: a rotation fit and one linear solve; one factorisation
  //! serves all). They stop early at the first round that does not lower the max relative edge
  //! error, which is then dropped (the best iterate is the polish). A development in extended
  //! precision (below) may run 4× as many.
  int polish_iterations = 4;
  //! PlanarLayout::ok requires max_relative_edge_error ≤ this (dimensionless).
  double edge_tolerance = 1e-9;
  //! The arithmetic of the development (core/precision.h). Automatic: developed in double (long
  //! double placements), then, if layout diameter / smallest edge asks for more than double's
  //! 53 bits to reach edge_tolerance / 2, developed again in double-double or MPFR (lengths
  //! then placed by Kahan's Heron formula instead of the double corner angles).
  PrecisionPolicy precision;
  bool is_valid(std::string* why = nullptr) const;
};

struct PlanarLayoutTimings {  //!< seconds, wall clock
  double slice = 0, order = 0, glue = 0, polish = 0, measure = 0, total = 0;
};

//! A developed fundamental domain. Corner data: entry h belongs to halfedge h and describes the
//! corner at tail(h) inside face(h).
struct PlanarLayout {
  //! Per halfedge: the position of tail(h) in face(h)'s copy. Corners of one vertex copy hold
  //! bit-identical values.
  std::vector<Eigen::Vector2d> corner_uv;
  //! Per halfedge: the vertex copy (vertex of the sliced surface) its corner belongs to.
  std::vector<int> corner_copy;
  std::vector<int> copy_vertex;          //!< per copy: the vertex of the triangulation it copies
  std::vector<Eigen::Vector2d> copy_uv;  //!< per copy: its position (rounded to double)
  //! Extended precision only (else empty): per copy, the rest of its position, copy_uv + copy_uv_lo
  //! being the position to 106 bits (a double-double as an unevaluated sum); per halfedge likewise.
  std::vector<Eigen::Vector2d> copy_uv_lo, corner_uv_lo;
  PrecisionChoice precision;  //!< the arithmetic it was developed in, and why
  double dynamic_range = 0;   //!< diameter / smallest edge length (the estimate behind precision)
  std::vector<int> face_order;           //!< faces in the order they were glued (root first)
  std::vector<int> parent_halfedge;  //!< per face: the halfedge (of that face) it was glued across; −1 for the root
  int root_face = -1;
  //! Topology of the sliced surface: connected by construction (else InvalidInput);
  //! euler_characteristic = copies − (non-cut + 2·cut interior + boundary edges) + faces;
  //! it is a disk iff this is 1.
  int euler_characteristic = 0;
  bool is_disk = false;
  //! Over all halfedges: | |uv(head) − uv(tail)| / length(e) − 1 |, of the returned layout.
  double max_relative_edge_error = 0;
  double glue_max_relative_edge_error = 0;  //!< the same, of the gluing before the polish
  //! Gluing: largest distance between where a face would put a vertex copy that was already
  //! placed and where it is (the closure error of the development), relative to the layout's
  //! bounding-box diagonal. 0 when the non-cut dual graph is a tree.
  double max_corner_mismatch = 0;
  int flipped_triangles = 0;                         //!< faces whose layout has signed area ≤ 0
  double diameter = 0;                               //!< bounding-box diagonal of copy_uv
  bool polish_run = false, polish_accepted = false;  //!< run (and solved), kept
  //! Rounds behind the polish: ≤ the option, fewer when a round did not improve.
  int polish_iterations = 0;
  bool ok = false;      //!< no flipped triangle and max_relative_edge_error ≤ options.edge_tolerance
  std::string message;  //!< what went wrong when !ok
  PlanarLayoutTimings timings;
};

//! Develop the surface cut along is_cut_edge into the plane with the triangulation's current
//! metric (meant for a flat metric, e.g. FlatMetricResult::flow.triangulation; the metric must
//! be flat at every vertex copy that is interior to the sliced surface, else the closure error
//! shows in max_corner_mismatch and the edge error).
//! \param is_cut_edge one entry per edge, nonzero = cut; boundary edges count as cut whatever
//!        their entry.
//! \throw InvalidInput if is_cut_edge has the wrong size, the options are invalid, root_face is
//!        out of range, or the faces do not form one piece across the non-cut edges (naming a
//!        face that cannot be reached).
PlanarLayout layout_cut_disk(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge,
                             const PlanarLayoutOptions& options = {});

}  // namespace msp
