#pragma once
//! The glTF scene of a fitted spline surface (msp fit -o): the tessellated surface with its exact
//! normals, the central chart's coordinates as TEXCOORD_0 (scaled so that one checkerboard
//! square is about one domain edge; vertices split where the chart's coordinates jump, at cut
//! edges), COLOR_0 mapping each vertex's distance to the scan, an optional checkerboard, and the
//! control net (each domain vertex's control triangle) as a LINES mesh.
//!
//! Colour scale (documented in the README): d = distance to the scan / colour_max, clamped to
//! [0, 1], piecewise linear through blue (0) → green (1/3) → yellow (2/3) → red (1 and above).
#include <vector>

#include "msp/io/gltf_writer.h"
#include "msp/spline/scan_fit.h"

namespace msp::cli {

struct FitExportOptions {
  bool checkerboard = false;
  bool control_net = true;
  double colour_max = 0.005;  //!< distance (relative to the scan's diagonal) shown as red
};

//! Linear RGB of the documented colour scale at x ∈ [0, 1] (clamped).
Eigen::Vector3d deviation_colour(double x);

//! \param scan the fitted scan (for the deviation colours)
GltfScene fit_gltf_scene(const ScanFitResult& fit, const TriangleMesh& scan, const FitExportOptions& options,
                         double* uv_scale = nullptr);

}  // namespace msp::cli
