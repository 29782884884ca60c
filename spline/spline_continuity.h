#pragma once
//! Measured continuity of a spline (Powell–Sabin, DMS, Loop) across the edges of its domain (the
//! report's `c1_max_jump`): at sample points along every edge with a domain face on each side — cut
//! edges included — the spline is evaluated from both faces in one chart holding both (the home
//! chart of an end point, where the edge is glued), and the jumps of the position, of the
//! Jacobian ∂s/∂(u, v) and of the unit normal are recorded. A C¹ spline has all three at
//! rounding level; C⁰ alone would show a Jacobian jump of order one.
#include <vector>

#include "msp/spline/powell_sabin.h"

namespace msp {

struct ContinuityOptions {
  int samples_per_edge = 7;  //!< interior points per edge, evenly spaced, plus one on each side of R
};

struct ContinuityReport {
  int edges = 0;      //!< edges measured
  int cut_edges = 0;  //!< of which cut-graph edges (glued by a transition map)
  //! max ‖s_f − s_g‖ relative to the bounding-box diagonal of the control points
  double max_position_jump = 0;
  //! max ‖J_f − J_g‖_F / max(‖J_f‖_F, ‖J_g‖_F): the C¹ measure (`c1_max_jump`)
  double max_jacobian_jump = 0;
  double max_normal_jump_deg = 0;  //!< max angle between the unit normals of the two sides
  int worst_edge = -1;             //!< edge of max_jacobian_jump
};

//! \param is_cut_edge per triangulation edge (the cut graph's), for the cut_edges count; may be empty
ContinuityReport measure_continuity(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                    const std::vector<char>& is_cut_edge = {}, const ContinuityOptions& options = {});

//! Any scheme (spline/spline_space.h): the two sides are evaluated in their faces' own frames
//! (uv_corners) and g's Jacobian is carried into f's frame by the rotation that matches the
//! shared edge. The Powell–Sabin overload above uses the vertex star frames instead, which keep
//! full relative precision on tiny faces.
ContinuityReport measure_continuity(const SplineSpace& space, const std::vector<Vec3>& control,
                                    const std::vector<char>& is_cut_edge = {}, const ContinuityOptions& options = {});

}  // namespace msp
