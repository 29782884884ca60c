#pragma once
//! The glTF scene of a fitted spline surface (msp fit -o; io/gltf_writer.h writes it): the
//! tessellated surface with its exact normals, the central chart's coordinates as TEXCOORD_0
//! (scaled so that one checkerboard square is about one domain edge; vertices split where the
//! chart's coordinates jump, at cut edges), COLOR_0 mapping each vertex's distance to the scan, an
//! optional checkerboard, and the control net (each domain vertex's control triangle for
//! Powell–Sabin, the domain's edges for Loop, each face's triangular grid for DMS) as a LINES mesh.
//!
//! Colour scale (the msp fit section of the CLI docs): d = distance to the scan / colour_max, clamped to [0, 1], piecewise
//! linear in sRGB through blue (0) → green (1/3) → yellow (2/3) → red (1 and above); COLOR_0 holds
//! those colours converted to linear light (glTF 2.0 §3.7.2.1: COLOR_0 is linear), so viewers
//! show the ramp as designed. The distances themselves are the custom attribute `_DEVIATION`
//! (float, relative to the scan's bounding-box diagonal), and the surface mesh's `extras`
//! carry the scale: {"deviation_colour_scale": {"attribute", "min", "max", "units", "colour_space",
//! "ramp": [{"at", "srgb"}...]}}.
#include "msp/io/gltf_writer.h"
#include "msp/spline/scan_fit.h"

namespace msp {

struct SplineGltfOptions {
  bool checkerboard = false;
  bool control_net = true;
  double colour_max = 0.005;  //!< distance (relative to the scan's diagonal) shown as red
};

//! sRGB (display values) of the documented colour scale at x ∈ [0, 1] (clamped).
Eigen::Vector3d deviation_colour_srgb(double x);
//! Linear RGB of the same colour (srgb_to_linear of deviation_colour_srgb): what COLOR_0 holds.
Eigen::Vector3d deviation_colour(double x);
//! The ramp's stops: (x, sRGB colour).
std::vector<std::pair<double, Eigen::Vector3d>> deviation_colour_stops();

//! \pre fit.ok or at least fit.spline set (a fit that got past the atlas), with
//!      fit.output_vertex_deviation one per vertex of fit.surface.mesh.
//! \param uv_scale if given, receives the factor from chart coordinates to TEXCOORD_0.
//! \throw InvalidInput if the fit has no spline or its deviations do not match its surface.
GltfScene spline_gltf_scene(const ScanFitResult& fit, const SplineGltfOptions& options = {}, double* uv_scale = nullptr);

}  // namespace msp
