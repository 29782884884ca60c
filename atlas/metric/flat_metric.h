#pragma once
//! The flat metrics msp's atlases are built on (Gu et al. 2008 §4; Jin, Kim, Luo, Gu 2008 §5),
//! chosen from the surface's topology:
//!   closed genus 1 — flat, no singular vertex;
//!   closed genus g ≥ 2 — flat except one singular vertex v* of curvature 2πχ (cone angle
//!     2π(2g−1)); v*'s star is refined to valence ≥ 4g first (atlas/mesh/cone_refinement.h);
//!   closed genus 0 — v*'s star is removed and the remaining disk is flattened with its
//!     curvature on the boundary;
//!   open surfaces — interior flat, all curvature on the boundary (BoundaryMode);
//!   or user cones from a file.
//! The metric is computed by vertex scaling with intrinsic Delaunay flips (atlas/metric/vertex_scaling_flow.h).
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/metric/vertex_scaling_flow.h"
#include "msp/atlas/metric/target_curvature.h"
#include "msp/atlas/metric/unified_metric.h"
#include "msp/core/triangle_mesh.h"

#include <optional>
#include <string>
#include <vector>

namespace msp {

enum class BoundaryMode {
  free,      //!< natural boundary: u = 0 on the boundary, K̄ = 0 inside (least area distortion)
  fixed,     //!< 2πχ spread evenly over the boundary vertices (or user cones)
  circle,    //!< uniform flat metric: every boundary loop of constant geodesic curvature
  straight,  //!< zero boundary curvature (needs χ = 0)
};
enum class ConeMode {
  automatic,  //!< none for tori and open surfaces, one singular vertex otherwise
  none,       //!< no cone (impossible on closed surfaces with χ ≠ 0: an error)
  user,       //!< FlatMetricOptions::user_cones
};

enum class CircleSolver {
  newton,       //!< Newton on the circle condition (atlas/metric/uniform_flat_metric.h); the default
  fixed_point,  //!< the paper's iteration: flow, update the boundary targets, repeat (slow)
};

struct FlatMetricOptions {
  //! vertex_scaling (with intrinsic Delaunay flips; the default, see README for the measurement
  //! behind it), thurston or inversive_distance (atlas/metric/circle_packing_flow.h, no flips).
  ConformalScheme scheme = ConformalScheme::vertex_scaling;
  BoundaryMode boundary = BoundaryMode::free;
  ConeMode cones = ConeMode::automatic;
  std::vector<ConeSpec> user_cones;        //!< with ConeMode::user (others get K̄ = 0)
  std::optional<int> singular_vertex;      //!< force v* (closed surfaces, genus ≠ 1)
  int singular_vertex_candidates = 16;     //!< see atlas/metric/singular_vertex_selection.h
  CircleSolver circle_solver = CircleSolver::newton;
  double circle_tolerance = 1e-10;         //!< fixed point: stop when max |ΔK̄| falls below (radians)
  int max_circle_iterations = 200;         //!< fixed point: target updates
  RicciFlowOptions flow;                   //!< tolerance, method, progress, ...
};

struct SingularVertexReport {
  int vertex = -1;                  //!< index in the input mesh
  double target_curvature = 0.0;    //!< radians
  bool star_removed = false;        //!< genus 0: the vertex and its star are not in the result
  int valence_before = 0, valence_after = 0;
};

struct FlatMetricTimings {  //!< seconds
  double validate = 0, select = 0, modify = 0, flow = 0, total = 0;
};

struct FlatMetricResult {
  bool ok = false;      //!< the flow converged and max_curvature_error < flow.tolerance
  std::string message;  //!< why not, when !ok (else the flow's stop message)
  std::string stop_reason;              //!< the flow's stop reason ("converged", "max_iterations", ...)
  int genus = 0, boundary_loops = 0, euler_characteristic = 0;  //!< of the input surface
  TriangleMesh mesh;                    //!< the surface the metric lives on (refined / star removed)
  bool connectivity_changed = false;    //!< mesh differs from the input
  std::vector<int> input_vertex;        //!< per mesh vertex: its input index, −1 if new
  std::vector<double> target_curvature; //!< final K̄ per mesh vertex
  std::vector<char> fixed_vertices;     //!< vertices whose u was held (free boundary)
  std::vector<SingularVertexReport> singular_vertices;
  RicciFlowResult flow;                 //!< the (last) flow: triangulation, u, lengths, history
  int total_iterations = 0;             //!< Newton iterations over all flows
  int circle_iterations = 0;            //!< circle mode: Newton iterations (or fixed-point target updates)
  double max_curvature_error = 0.0;     //!< max |K − K̄| over the vertices not held fixed
  double gauss_bonnet_residual = 0.0;   //!< Σ K − 2πχ of the final metric
  std::vector<double> log_scale_offset; //!< per vertex, ln of the length scale before area normalisation
  double log_scale_min = 0.0, log_scale_max = 0.0;  //!< ln of the length scale, area-normalised
  FlatMetricTimings timings;
};

//! \throw InvalidInput if the mesh is not one connected, manifold, oriented surface without
//!        degenerate faces, if the requested cones/boundary mode do not apply to it (e.g. no
//!        cone on a sphere, straight boundaries with χ ≠ 0), or if targets are not admissible.
//! Never reports ok unless max_curvature_error < flow.tolerance; not ok, with the reason in
//! message, also when the automatic singular vertex cannot be chosen or a circle-packing flow
//! ends without a valid metric.
FlatMetricResult compute_flat_metric(const TriangleMesh& mesh, const FlatMetricOptions& options);

const char* to_string(BoundaryMode mode);

}  // namespace msp
