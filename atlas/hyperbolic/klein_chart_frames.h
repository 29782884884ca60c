#pragma once
//! The charts of the real projective atlas, each developed in its own frame (Jin, Luo, Gu,
//! "Computing surface hyperbolic structure and real projective structure", SPM 2006, §2).
//!
//! build_chart_atlas with MotionModel::projective gives every chart the coordinates of the
//! fundamental domain's Klein layout, moved by products of side pairings: a chart near the
//! circle at infinity then keeps only ε / (1 − |k|) ≈ ε e^{2r} of its size, and its side
//! pairings, fitted in the domain's frame, carry an angular error growing like e^r (README,
//! "Where double precision ends"). Here every chart other than the central one (the fundamental
//! domain itself) is re-developed from the hyperbolic edge lengths alone, face by face across
//! its interior edges (atlas/hyperbolic/hyperbolic_placement.h, long double), and then moved by the boost
//! that takes its Minkowski centre of mass, Σp / sqrt(−⟨Σp, Σp⟩), to the origin — so the chart
//! lies around the centre of the Klein disk whatever its place in the domain. Its transitions
//! are then aligned face to face: the isometry (Lorentz matrix, a homography of the Klein disk)
//! carrying a corner of the overlap and the overlap corner hyperbolically farthest from it in
//! chart a onto the same two corners in chart b (atlas/hyperbolic/hyperbolic_geometry.h,
//! isometry_from_two_points; Jin, Zeng, Luo, Gu 2009, §4.2.3). Only the transitions with the
//! central chart still see the domain's far-out coordinates.
//!
//! The charts' faces, interior edges, kinds and overlap components are build_chart_atlas's;
//! face_motion T(f) becomes the isometry from the face's copy in the fundamental domain to its
//! place in the chart (aligned on two of its corners), so ChartAtlas's invariants hold.
#include <vector>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/hyperbolic/hyperbolic_layout.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

struct KleinChartFramesStats {
  int redeveloped_charts = 0;
  //! Over the re-developed charts: the largest hyperbolic distance of a chart corner from the
  //! origin after centring (how far out the worst chart still reaches).
  double max_chart_radius = 0;
  //! Over the re-developed charts' interior edges off the development tree: the largest
  //! hyperbolic distance between the two placements of a shared corner (the closure error).
  double max_closure_mismatch = 0;
  double seconds = 0;
};

struct KleinChartFrames {
  ChartAtlas atlas;  //!< the input atlas with chart coordinates, face motions and transitions replaced
  KleinChartFramesStats stats;
};

//! \pre atlas = build_chart_atlas(tri, cut, klein_planar_layout(layout), projective options)
//!      and layout = layout_hyperbolic_disk(tri, edge_lengths, cut.is_cut_edge).
//! \throw InvalidInput if the atlas is not projective or the sizes do not match tri, or as
//!        hyperbolic_corner_angles (a face violating the triangle inequality).
KleinChartFrames develop_klein_charts_in_own_frames(const IntrinsicTriangulation& tri,
                                                    const std::vector<double>& edge_lengths,
                                                    const HyperbolicLayout& layout, const ChartAtlas& atlas);

}  // namespace msp
