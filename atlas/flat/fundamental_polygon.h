#pragma once
//! The fundamental polygon of a flat metric cut along a one-vertex system of loops (the signature
//! of "other topologies", Jin, Kim, Luo, Lee, Gu, §5.2): corners are lifts of the base vertex, one side per letter of the
//! cut disk's boundary word (CutGraphCheck::boundary_word), read counterclockwise. Its side
//! lengths and corner angles are the signature reported for surfaces that are neither tori nor
//! circle domains (Jin, Kim, Luo, Lee, Gu, "Conformal surface parameterization using Euclidean
//! Ricci flow", §5.2, where for a periodic annulus "the aspect ratio of the fundamental polygon is
//! also a conformal invariant"). For a one-cone metric the polygon also depends on the cone point
//! and on the cut graph: it describes the metric, it is not an invariant of the conformal
//! structure alone.
//!
//! Construction. The letter of side h of the cut disk D belongs to loop k = tree path base → u,
//! closing edge u → v, tree path v → base. Its polygon side runs between the lifts of the base at
//! the ends of the two tree paths, developed from h's copy in D: the development walks the tree
//! path vertex by vertex, turning around each vertex through the faces of the triangulation and
//! composing, whenever it crosses a cut edge, the rigid motion that glues the two copies of that
//! edge (exact, from the edge's two endpoints). The part of ∂D between two letters is a tree path,
//! homotopic to the path through the base, so consecutive sides meet in one corner (up to the
//! flow's tolerance: closure_residual) whenever the holonomy around every vertex the walk turns
//! around is trivial (cone angles multiples of 2π: flat vertices, the one cone of genus g ≥ 2).
//! Sides are chords (straight segments between the corners), not the loops themselves.
//!
//! Not guaranteed: that the chord polygon is simple or convex; boundary letters of open surfaces
//! are chords of loops around a boundary (length ≈ 0 when that boundary is a closed circle).
#include <complex>
#include <vector>

#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/charts/planar_layout.h"

namespace msp {

struct PolygonSide {
  int letter = 0;  //!< as in CutGraphCheck::boundary_word: +(k+1) left copy of loop k, −(k+1) right copy
  std::complex<double> start, end;  //!< the base vertex lifts at its ends (layout coordinates)
  double length = 0;                //!< |end − start|
  double angle = 0;                 //!< direction arg(end − start), radians in (−π, π]
};

struct FundamentalPolygon {
  std::vector<PolygonSide> sides;  //!< in boundary-word order (counterclockwise)
  //! Per corner i (at sides[i].start, between sides[i−1] and sides[i]): the interior angle, from
  //! the outgoing side's direction counterclockwise to the reversed incoming one, in [0, 2π).
  std::vector<double> corner_angles;
  double angle_sum = 0;         //!< Σ corner_angles ((n − 2)π for a simple n-gon)
  double closure_residual = 0;  //!< max_i |sides[i].end − sides[i+1].start| / layout diameter
  //! Handle letters: max over loops of | |side(+k)| − |side(−k)| | / max of the two (0 exactly for
  //! congruent paired sides).
  double pair_length_mismatch = 0;
};

//! \pre layout = layout_cut_disk(tri, cut.is_cut_edge) and the cut graph cuts tri into a disk.
//! \throw InvalidInput if the sizes do not match tri or the cut surface is not a disk.
FundamentalPolygon fundamental_polygon(const IntrinsicTriangulation& tri, const CutGraph& cut,
                                       const PlanarLayout& layout);

}  // namespace msp
