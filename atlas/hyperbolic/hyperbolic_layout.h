#pragma once
//! Isometric development of a hyperbolic metric, cut open along a cut graph, into the hyperbolic
//! plane: the fundamental domain in the Poincaré disk of Jin, Zeng, Luo, Gu, "Computing
//! Teichmüller shape space", TVCG 2009, §4.2.2. The first face is put at the
//! origin (its first edge along the positive real axis), then every face glued to a placed
//! neighbour across a non-cut edge gets its third vertex at the intersection of the hyperbolic
//! circles (a, ℓ_ac) and (b, ℓ_bc) on the left of a → b — computed not by intersecting the
//! circles' Euclidean images (the paper's formula, which loses digits near the unit circle) but
//! from the corner angles of the hyperbolic cosine law (atlas/hyperbolic/hyperbolic_triangle.h), like the
//! Euclidean layout: with τ_a(z) = (z − a)/(1 − ā z) moving a to the origin,
//!   c = τ_a⁻¹( tanh(ℓ_ac/2) · e^{iθ_a} · τ_a(b)/|τ_a(b)| ),
//! the mean of this placement and the mirror one from b (−θ_b). Slicing, root face and gluing
//! order are the Euclidean layout's (atlas/topology/cut_disk_development.h), keyed by the hyperbolic
//! lengths.
//!
//! Precision. A point at distance r from the origin is stored on the hyperboloid (the master
//! representation; atlas/hyperbolic/hyperbolic_geometry.h) with an error of ε e^r. The placement is done in
//! long double, in the disk, with 1 − |z|² carried exactly (2/(1 + t) and the identity
//! 1 − |τ⁻¹(ζ)|² = (1 − |ζ|²)(1 − |a|²)/|1 + ā ζ|²), so each placement adds ε_ld e^r
//! (ε_ld ≈ 1.1e-19), where the linear algebra of the frame at a on the hyperboloid would add
//! ε_ld e^{2r}. The returned double coordinates carry ε e^r: max_distance_from_origin and
//! min_one_minus_radius say where that ends (e^r ε ≈ 1 near r ≈ 36, where 1 − |z| underflows).
//!
//! Not guaranteed: the domain is an immersion (no overlap test); no polish (unlike the planar
//! layout): the closure error of a metric that is hyperbolic only up to the flow's tolerance
//! stays where the gluing puts it, and shows in max_closure_mismatch.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

struct HyperbolicLayoutOptions {
  //! Face to start from; −1 chooses the face farthest (in dual-graph steps) from the cut.
  int root_face = -1;
  //! HyperbolicLayout::ok requires max_relative_edge_error ≤ this (dimensionless).
  double edge_tolerance = 1e-9;
  bool is_valid(std::string* why = nullptr) const;
};

struct HyperbolicLayoutTimings {  //!< seconds, wall clock
  double slice = 0, order = 0, glue = 0, measure = 0, total = 0;
};

//! A developed fundamental domain in H². Corner data: entry h describes the corner at tail(h)
//! inside face(h).
struct HyperbolicLayout {
  std::vector<int> corner_copy;  //!< per halfedge: the vertex copy of its corner
  std::vector<int> copy_vertex;  //!< per copy: the vertex of the triangulation it copies
  //! Per copy: the point on the hyperboloid x² + y² − t² = −1 (master coordinates) and its
  //! Poincaré-disk and Klein-disk coordinates (derived from it).
  std::vector<Eigen::Vector3d> copy_point;
  std::vector<Eigen::Vector2d> copy_poincare, copy_klein;
  std::vector<int> face_order;       //!< faces in the order they were glued (root first)
  std::vector<int> parent_halfedge;  //!< per face: the halfedge it was glued across; −1 for the root
  int root_face = -1;
  int euler_characteristic = 0;  //!< of the sliced surface (1 for a disk)
  bool is_disk = false;
  //! Over all halfedges: | d(head copy, tail copy) / ℓ_e − 1 |, d the hyperbolic distance.
  double max_relative_edge_error = 0;
  //! Faces whose copies are not counterclockwise in the disk (orientation measured at the first
  //! corner after moving it to the origin, in long double: exact in sign up to r ≈ 40).
  int flipped_triangles = 0;
  //! Gluing: largest hyperbolic distance between where a face would put a copy that was already
  //! placed and where it is (the closure error of the development; 0 if the non-cut dual graph
  //! is a tree).
  double max_closure_mismatch = 0;
  double max_distance_from_origin = 0;  //!< max over copies of d(0, p) = acosh t
  //! min over copies of 1 − |z| in the Poincaré disk, 2 e^{−r}/(1 + e^{−r}) computed exactly
  //! from t: how close the domain comes to the circle at infinity (double keeps ~16 digits of z).
  double min_one_minus_radius = 1;
  bool ok = false;      //!< no flipped triangle and max_relative_edge_error ≤ options.edge_tolerance
  std::string message;  //!< what went wrong when !ok
  HyperbolicLayoutTimings timings;
};

//! Develop the surface cut along is_cut_edge into H² with the hyperbolic metric edge_lengths
//! (per edge, e.g. HyperbolicFlowResult::edge_lengths; tri supplies only the connectivity).
//! \param is_cut_edge one entry per edge, nonzero = cut; boundary edges count as cut.
//! \throw InvalidInput if a size does not match tri, the options are invalid, root_face is out
//!        of range, a length is not positive and finite or a face violates the triangle
//!        inequality (naming it), or the faces do not form one piece across the non-cut edges.
HyperbolicLayout layout_hyperbolic_disk(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                        const std::vector<char>& is_cut_edge,
                                        const HyperbolicLayoutOptions& options = {});

}  // namespace msp
