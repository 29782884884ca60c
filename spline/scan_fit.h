#pragma once
//! The main job: a scanned mesh in, a fitted manifold spline surface out (Powell–Sabin by
//! default; DMS triangular B-splines and the Loop baseline through the same driver).
//! scan → domain (spline/spline_domain.h: quadric decimation keeping the topology) → flat
//! metric and affine atlas of the domain (atlas/flat/flat_atlas.h) → Powell–Sabin space
//! (spline/powell_sabin.h) → every scan vertex projected onto the domain (spline/
//! scan_parameterization.h) → Ceres fit with fairing and parameter correction
//! (spline/spline_fit.h) → the singular hole closed (spline/hole_fill.h) → tessellation
//! (spline/spline_tessellation.h) → measurements: distances to the scan, C¹ jumps across the
//! domain edges (spline/spline_continuity.h), the seam of the hole, watertightness, and the
//! piecewise-linear baseline with the same number of degrees of freedom.
//! Gu, He, Jin, Luo, Qin, Yau, "Manifold splines with a single extraordinary point" (2008), §5.
#include <memory>
#include <string>
#include <vector>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/triangle_mesh.h"
#include "msp/spline/dms_space.h"
#include "msp/spline/hole_fill.h"
#include "msp/spline/powell_sabin.h"
#include "msp/spline/spline_continuity.h"
#include "msp/spline/spline_domain.h"
#include "msp/spline/spline_fit.h"
#include "msp/spline/spline_tessellation.h"
#include "msp/spline/spline_space.h"

namespace msp {

class Progress;

//! The spline scheme of the fit. Powell–Sabin and DMS live on the flat metric's affine
//! atlas of the domain (the singular star excluded, then filled); Loop is the OpenSubdiv baseline
//! on the domain mesh itself (its control vertices; no atlas, no hole).
enum class SplineScheme { powell_sabin, dms, loop };
std::string scheme_name(SplineScheme s);  //!< "powell-sabin", "dms", "loop"

//! Domain vertices giving about `control_points` control points for a scheme on a closed or open
//! surface of Euler characteristic chi: Powell–Sabin 3 per vertex, DMS (n+1)(n+2)/2 per face
//! (F ≈ 2V − 2χ), Loop 1 per vertex.
int domain_vertices_for(SplineScheme scheme, int degree, int control_points, int euler_characteristic);

struct ScanFitOptions {
  SplineScheme scheme = SplineScheme::powell_sabin;
  int degree = 3;              //!< of the DMS scheme (2..5); Powell–Sabin is 2, Loop 4
  DmsOptions dms;              //!< the DMS space's other options (its degree is `degree`)
  //! SplineFitOptions::control_ridge for the DMS scheme (fit.control_ridge for the others): 1e-8
  //! keeps the controls within a few diagonals next to the hole and hardly changes the rms.
  double dms_control_ridge = 1e-8;
  int domain_vertices = 2000;  //!< target of the decimation
  //! If > 0, the domain is sized for about this many control points (domain_vertices_for with
  //! the scan's Euler characteristic) and domain_vertices is ignored: the schemes' comparison at
  //! equal control-point counts.
  int control_points = 0;
  SplineFitOptions fit;
  //! The singular hole's patches (spline/hole_fill.h). chart_linear measured best on fitted
  //! splines at the default domain size (fewer flipped seam samples than tangent_projection).
  HoleFillOptions hole{HoleDirection::chart_linear, 16};
  //! The alternative fill: the Loop limit surface of a refined control mesh around the hole
  //! fitted to the spline (spline/subdivision_hole_fill.h). Off by default: its seam is only
  //! approximately C⁰/G¹ where the Hermite fill's is exact, though it is smooth inside.
  bool subdivision_hole_fill = false;
  int tessellation = 8;        //!< subdivisions per domain edge of the output surface
  //! Compare with the piecewise-linear mesh of equal degrees of freedom (decimate the scan to
  //! control_points vertices; costs one more decimation).
  bool baseline = true;
  double max_normal_angle_deg = 75.0;  //!< of the projection (spline/scan_parameterization.h)
  Progress* progress = nullptr;
  bool is_valid(std::string* why = nullptr) const;
};

struct ScanFitTimings {  //!< seconds
  double domain = 0, atlas = 0, space = 0, projection = 0, fit = 0, hole = 0, tessellation = 0, measure = 0,
         baseline = 0, total = 0;
};

struct ScanFitResult {
  std::string scheme = "powell-sabin";
  double diagonal = 0;             //!< of the scan's bounding box: the unit of every relative error
  SplineDomain domain;
  FlatAtlasResult atlas;           //!< of domain.mesh
  std::unique_ptr<SplineSpace> spline;          //!< the scheme's space
  const PowellSabinSpace* powell_sabin = nullptr;  //!< spline as Powell–Sabin (null for the other schemes)
  int degree = 2;
  int domain_faces = 0;            //!< faces of the spline domain (the singular star excluded)
  int domain_vertices = 0;         //!< vertices of those faces
  SplineFitResult fit;
  HoleBoundary hole;
  HoleFill hole_fill;              //!< the singular hole's patches (atlas schemes)
  bool hole_filled = false;
  SplineTessellation surface;      //!< the exported surface (spline + hole patches)
  ContinuityReport continuity;

  int singular_vertex_retries = 0;  //!< other singular vertices tried (a degenerate boundary face, a star touching itself)
  //! DMS on an open scan whose free-boundary metric left a boundary vertex at an angle ≥ 2π: the
  //! times every boundary edge of the domain was split (spline/spline_domain.h,
  //! split_boundary_edges), and the boundary mode of the metric then ("fixed"; else "free").
  int domain_boundary_splits = 0;
  std::string boundary_mode = "free";
  int scan_points = 0;
  int points_unplaced = 0;         //!< scan vertices the projection could not place
  int hole_points = 0;             //!< placed in the singular star (fitted by the hole patch, measured)
  //! |scan vertex − surface| / diagonal over the placed scan vertices: spline points by their
  //! (corrected) parameter, hole points by the closest point on the tessellated hole patches.
  double rms_error = 0, max_error = 0;
  double spline_rms_error = 0, spline_max_error = 0;  //!< spline points only
  //! Every scan vertex's distance to the tessellated output surface (closest point), the measure
  //! the linear baseline gets; ≤ the parametric error up to the tessellation's chordal error.
  double surface_rms_error = 0, surface_max_error = 0;
  double hole_rms_error = 0, hole_max_error = 0;      //!< hole points only
  //! The other direction: every vertex of the tessellated output surface's distance to the scan
  //! (closest point), relative to the diagonal. Catches what the scan-to-surface errors cannot:
  //! parts of the surface away from every scan point (overshoots, folds of a hole patch).
  double output_rms_deviation = 0, output_max_deviation = 0;
  //! The same per vertex of surface.mesh (the deviation colours of spline/spline_gltf_scene.h).
  std::vector<double> output_vertex_deviation;
  //! Piecewise-linear baseline with (about) the same degrees of freedom: the scan decimated to
  //! n_control_points vertices (3 coordinates each), distances from the scan vertices to it.
  //! 0 (not computed) when the scan has no more vertices than the spline has control points.
  int baseline_vertices = 0;
  double baseline_rms_error = 0, baseline_max_error = 0;
  //! The tessellated surface is one closed, oriented manifold (closed scans), or has exactly the
  //! scan's boundary loops (open scans).
  bool watertight = false;
  int output_boundary_loops = 0;
  //! The metric converged with a usable layout, the fit converged and every check was measured.
  //! When the metric fails, the result stops after the atlas: spline is null and nothing past
  //! `atlas` is filled.
  bool ok = false;
  std::string message;  //!< the first reason when not ok
  ScanFitTimings timings;
};

//! \return ok = false with the message when the flat metric does not converge or leaves no usable
//!         layout, or when the fit does not converge (spline/spline_fit.h).
//! \throw InvalidInput for a scan the domain or the metric cannot accept (names the defect);
//!        SolverError if a Ceres solve fails outright.
ScanFitResult fit_scan(const TriangleMesh& scan, const ScanFitOptions& options = {});

}  // namespace msp
