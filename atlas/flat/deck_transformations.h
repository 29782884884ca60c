#pragma once
//! Deck transformations of a developed fundamental domain: for each cut loop,
//! the rigid motion of the plane that carries one side of the cut onto the other, fitted by
//! least squares (2D Procrustes / Kabsch, Umeyama 1991 without scale) over the corner positions
//! of the loop's edges, with the fit residual showing whether it is one motion along the whole
//! loop; and the relation that the generators satisfy around the base vertex.
//!
//! Convention. Loop k runs along its sides; for an interior side h on the loop, face(h) is left
//! of the loop ("left copy") and face(twin(h)) is right of it ("right copy"). g_k carries the
//! left copy onto the right copy:
//!   g_k(corner_uv[h]) = corner_uv[next(twin h)]   (tail(h) on both sides)
//!   g_k(corner_uv[next h]) = corner_uv[twin h]    (head(h) on both sides).
//! So g_k(D) is the tile next to the domain D across the right copy of loop k, and g_k⁻¹(D) the
//! one across its left copy.
//!
//! Which edges are fitted. Near the base vertex the tree paths of several loops coincide, and the
//! two sides of such a shared edge differ by a product of generators, not by g_k. The fit uses the
//! cut-graph chain of the loop's closing edge: the maximal run of consecutive sides of loop k
//! through the closing side whose inner vertices have cut degree 2 (no other cut edge meets them).
//! All of it is glued by one motion. loop_count_one_residual reports, as a diagnostic, the residual
//! of g_k over every edge of loop k with loop_count_of_edge == 1 that the loop runs once.
//!
//! Relation (closed surfaces, handle loops only, cut a disk). With the boundary word
//! x_1 … x_n of the cut disk (CutGraphCheck::boundary_word: +k+1 for the left copy of loop k's
//! closing edge, −(k+1) for the right copy, read counterclockwise) the neighbour tile of hD across
//! side i is h·n(x_i)·D with n(+k) = g_k⁻¹, n(−k) = g_k. Going round the base vertex from corner
//! i (between sides i−1 and i) one crosses side i and arrives at corner σ(i) = partner(i) + 1 of
//! the next tile (orientable gluing: the start of side i is glued to the end of its partner).
//! The product n(x_i) n(x_σ(i)) … over the cycle (n factors for a one-vertex schema) is the
//! holonomy around the base vertex: a rotation by its cone angle about its image, i.e. the
//! identity when the cone angle is a multiple of 2π (flat torus: 2π; one cone on genus g:
//! 2π(2g − 1)). This needs no canonical word; for the canonical word a1 b1 a1⁻¹ b1⁻¹ … it is the
//! product of commutators. relation_residual = max over the layout's bounding-box corners p of
//! |M p − p| / diameter. The rotation angles of the generators alone say nothing here (each
//! letter occurs once with each sign, so they cancel); the cone angle enters through the corner
//! count of the cycle and is reported as base_cone_angle.
//!
//! Boundary loops of open surfaces: their closing side is a boundary edge with no second copy;
//! the motion fitted is the one across the loop's own cut path (from where it leaves the other
//! loops' tree paths to its boundary component), left copy of its outgoing run → right copy: the
//! holonomy around that boundary (a rotation by its total geodesic curvature). The relation is
//! checked on closed surfaces only (with boundaries it involves these holonomies: not done).
//! Deck transformations of tree edges shared by several loops (products of generators) are not
//! fitted here; the atlas's transitions cover them (atlas/charts/chart_atlas.h).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/charts/planar_layout.h"

namespace msp {

struct DeckTransformationOptions {
  //! DeckTransformation::is_translation when |angle| ≤ this (radians).
  double identity_angle_tolerance = 1e-9;
};

struct DeckTransformation {
  int loop = -1;
  bool applicable = false;  //!< a handle loop, or a boundary loop with a cut path of its own
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();   //!< homogeneous [R b; 0 0 1]
  double angle = 0;                                       //!< of R, in (−π, π]
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  //!< b
  bool is_translation = false;                            //!< |angle| ≤ identity_angle_tolerance
  int fitted_edges = 0;   //!< edges of the chain that were fitted (≥ 1 when applicable)
  int fitted_points = 0;  //!< point pairs (2 per edge)
  //! max |g_k(p) − q| / diameter over the fitted pairs (p left copy, q right copy).
  double residual = 0;
  //! The same over every edge of the loop with loop_count_of_edge == 1 run once (diagnostic).
  double loop_count_one_residual = 0;
  int loop_count_one_edges = 0;
};

struct DeckTransformations {
  std::vector<DeckTransformation> loops;  //!< one per cut loop, in the cut's order
  double diameter = 0;                    //!< the layout's bounding-box diagonal (residual unit)
  double max_residual = 0;                //!< over applicable loops
  bool all_translations = false;          //!< every applicable loop is a translation (torus)
  // ---- relation around the base vertex ----
  bool relation_checked = false;
  std::string relation_message;    //!< why it was not checked, empty when it was
  std::vector<int> boundary_word;  //!< of the cut disk (see header comment)
  //! The product's factors in order, as letters: +(k+1) for g_k, −(k+1) for g_k⁻¹.
  std::vector<int> relation_word;
  Eigen::Matrix3d relation_product = Eigen::Matrix3d::Identity();
  double relation_angle = 0;     //!< rotation angle of the product, in (−π, π]
  double relation_residual = 0;  //!< max |M p − p| / diameter over the bbox corners
  double base_cone_angle = 0;    //!< Σ corner angles at the base vertex (tri's metric)
};

//! \pre layout = layout_cut_disk(tri, cut.is_cut_edge), cut = compute_cut_graph(tri).
//! \throw InvalidInput if the per-halfedge / per-edge sizes do not match tri.
DeckTransformations compute_deck_transformations(const IntrinsicTriangulation& tri, const CutGraph& cut,
                                                 const PlanarLayout& layout,
                                                 const DeckTransformationOptions& options = {});


}  // namespace msp
