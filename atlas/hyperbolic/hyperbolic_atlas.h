#pragma once
//! The whole hyperbolic pipeline of the papers below on one mesh, the counterpart of atlas/flat/flat_atlas.h:
//! hyperbolic Ricci flow to K ≡ 0 (atlas/hyperbolic/hyperbolic_metric.h) → cut graph (atlas/topology/cut_graph.h,
//! shortest paths in the hyperbolic metric) → isometric development of the cut disk in H²
//! (atlas/hyperbolic/hyperbolic_layout.h) → Fuchsian group and canonical generators
//! (atlas/hyperbolic/fuchsian_group.h) → the real projective atlas in the Klein model: the same charts and
//! verification as the affine atlas (atlas/charts/chart_atlas.h, MotionModel::projective) on the Klein
//! coordinates β(z) = 2z/(1 + |z|²) of the development → Teichmüller length coordinates and the
//! length spectrum (atlas/hyperbolic/teichmuller_coordinates.h, atlas/hyperbolic/length_spectrum.h). Jin, Luo, Gu,
//! "Computing surface hyperbolic structure and real projective structure", SPM 2006; Jin, Zeng,
//! Luo, Gu, "Computing Teichmüller shape space", TVCG 2009, Algorithm 1 and §4.
//!
//! Closed surfaces with χ < 0. Surfaces with boundary (χ < 0) get the metric with geodesic
//! boundary, the cut, the layout, the atlas and their free group from the developed loop
//! holonomies (OpenSurfaceGroup); their side pairings, length spectrum and Teichmüller
//! coordinates are not computed (FuchsianGroup::applicable = false).
#include <string>
#include <vector>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/charts/atlas_verification.h"
#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/hyperbolic/fuchsian_group.h"
#include "msp/atlas/hyperbolic/hyperbolic_layout.h"
#include "msp/atlas/hyperbolic/hyperbolic_delaunay_flow.h"
#include "msp/atlas/hyperbolic/hyperbolic_metric.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/hyperbolic/klein_chart_frames.h"
#include "msp/atlas/hyperbolic/loop_holonomy.h"
#include "msp/atlas/hyperbolic/length_spectrum.h"
#include "msp/atlas/charts/planar_layout.h"
#include "msp/atlas/hyperbolic/teichmuller_coordinates.h"
#include "msp/core/triangle_mesh.h"

namespace msp {

//! The triangulation the discrete conformal metric lives on.
enum class HyperbolicStart {
  mesh,                //!< the mesh's own triangles
  //! the intrinsic Delaunay triangulation of the mesh's Euclidean metric (edge flips with
  //! Euclidean diagonals: the same polyhedral surface; Gillespie, Springborn, Crane 2021). Its
  //! triangles are far from degenerate, where a scan's slivers stall vertex scaling at a triangle
  //! inequality.
  intrinsic_delaunay,
  //! mesh; if the flow does not converge there (and no user cut graph is given, whose vertex
  //! loops need the mesh's edges), again on the intrinsic Delaunay triangulation.
  automatic,
};
const char* to_string(HyperbolicStart start);

struct HyperbolicAtlasOptions {
  HyperbolicStart start = HyperbolicStart::automatic;
  //! Vertex scaling is the discrete conformal scheme (Bobenko–Pinkall–Springborn 2015): its
  //! metric is conformal to the mesh's own, which the Teichmüller descriptors are about.
  //! Circle packing is the papers' scheme; its intersection angles are clamped on real meshes.
  HyperbolicScheme scheme = HyperbolicScheme::vertex_scaling;
  //! Vertex scaling: Delaunay (Ptolemy) flips of the λ-lengths sinh(l/2) inside the Newton
  //! iteration (atlas/hyperbolic/hyperbolic_delaunay_flow.h), so that no triangle inequality stops
  //! the flow; the metric then lives on the flipped triangulation. With an explicit start (mesh,
  //! intrinsic_delaunay) the flow flips from there; with the automatic start it is the last
  //! resort, after the fixed mesh and fixed intrinsic Delaunay triangulations stalled (so every
  //! mesh that converged before keeps its triangulation and its checks). Off (and always with a
  //! user cut graph, whose vertex loops need the mesh's edges, or with circle packing, whose
  //! metrics are not flip-compatible): the fixed-triangulation flow only.
  bool delaunay_flips = true;
  //! Flow controls; the default tolerance is tighter than the Euclidean one so that the layout
  //! and group residuals reach 1e-9.
  HyperbolicFlowOptions flow = [] {
    HyperbolicFlowOptions f;
    f.tolerance = 1e-12;
    return f;
  }();
  //! A user cut graph (atlas/topology/user_cut_graph.h) as vertex loops through one base vertex; empty:
  //! tree–cotree with the hyperbolic lengths.
  std::vector<std::vector<int>> cut_loops;
  std::vector<std::string> cut_kinds;
  int base_vertex = -1;  //!< of the computed cut graph; −1: automatic (CutGraphOptions)
  HyperbolicLayoutOptions layout;
  FuchsianGroupOptions group;
  AtlasVerificationOptions verification;
  bool compute_spectrum = true;  //!< compute the marking-independent descriptor (closed surfaces)
  LengthSpectrumOptions spectrum;
};

//! The group of a surface with boundary (geodesic boundary; a free group, so no relation of its
//! own): the cut loops' holonomies developed on their left sides (atlas/hyperbolic/loop_holonomy.h). The
//! cut-disk word, a product of all loops, must still give ±I; each boundary loop's holonomy is
//! conjugate to the translation along that boundary, a closed geodesic, so its translation length
//! must equal the boundary's hyperbolic length (Σ of its edges) — an independent check.
struct OpenSurfaceGroup {
  //! The loop holonomies were developed (their checks against FuchsianGroupOptions::tolerance
  //! are part of HyperbolicAtlasResult::ok, not of this).
  bool ok = false;
  std::string message;  //!< why not, when !ok
  LoopHolonomyDevelopment developed;
  std::vector<int> boundary_loop;                   //!< per boundary: its cut loop
  std::vector<double> boundary_length;              //!< per boundary: Σ ℓ_e along it
  std::vector<double> boundary_translation_length;  //!< per boundary: 2 acosh(|tr H|/2) of its loop
  double max_boundary_length_error = 0;             //!< max relative difference of the two
  double relation_residual = 0;                     //!< |H_W ∓ I| of the cut-disk word
  bool all_hyperbolic = false;                      //!< every loop's holonomy |tr| > 2
  //! a_i, b_i, c_j with Π [a_i, b_i] Π c_j = 1 (the cut loops around boundaries as boundary
  //! letters), the input of the length coordinates (HyperbolicAtlasResult::coordinates).
  CanonicalGenerators canonical;
};

struct HyperbolicAtlasTimings {  //!< seconds
  double metric = 0, cut = 0, layout = 0, group = 0, charts = 0, verify = 0, teichmuller = 0;
  double total = 0;
};

struct HyperbolicAtlasResult {
  int genus = 0, boundary_loops = 0, euler_characteristic = 0;
  int vertices = 0, faces = 0;
  HyperbolicStart start_triangulation = HyperbolicStart::mesh;  //!< mesh or intrinsic_delaunay: what was used
  std::size_t delaunay_flips = 0;
  //! Ptolemy flips of the λ-lengths done inside the flow (HyperbolicAtlasOptions::delaunay_flips),
  //! of the accepted iterates.
  std::size_t flow_flips = 0;
  //! Surfaces with boundary: interior edges flipped first because the boundary vertex opposite
  //! them lay in one face only, where no geodesic boundary can exist (the same surface).
  std::size_t ear_flips = 0;
  std::string mesh_attempt;  //!< automatic start: why the mesh's own triangulation failed (empty if it did not)
  HyperbolicMetric metric;   //!< scheme data of the start metric
  HyperbolicFlowResult flow;  //!< the metric: flow.edge_lengths per edge of `triangulation`
  //! The start triangulation (the mesh's, or its intrinsic Delaunay one) with the hyperbolic
  //! lengths (its Euclidean reading is used only for the cut graph's shortest paths; every later
  //! step takes flow.edge_lengths). Same vertices as the mesh.
  IntrinsicTriangulation triangulation;
  CutGraph cut;
  HyperbolicLayout layout;
  FuchsianGroup group;
  OpenSurfaceGroup open_group;  //!< surfaces with boundary
  //! The development in Klein coordinates as a PlanarLayout (corner_uv, face_order, diameter),
  //! the input of build_chart_atlas with MotionModel::projective.
  PlanarLayout klein;
  //! The charts of build_chart_atlas on `klein`, each re-developed in its own frame
  //! (atlas/hyperbolic/klein_chart_frames.h); the central chart is `klein` itself.
  ChartAtlas atlas;
  KleinChartFramesStats chart_frames;
  AtlasVerification verification;
  //! The length spectrum (marking independent) is computed from the side pairings with their
  //! vertex-cycle relation. The Teichmüller length coordinates come from the cut loops'
  //! holonomies developed along the loops (FuchsianGroup::developed, atlas/hyperbolic/loop_holonomy.h) and
  //! the canonical words (teichmuller_coordinates_from_loops). spectrum_ok / teichmuller_ok is
  //! false (and teichmuller_message says why) when that part fails its checks; neither is part
  //! of ok.
  bool spectrum_ok = false;
  bool teichmuller_ok = false;
  std::string teichmuller_message;
  TeichmullerCoordinates coordinates;
  LengthSpectrum spectrum;
  //! The flow converged, the hyperbolic area equals −2πχ to 1e-8 relative, the cut is a disk,
  //! the layout is within tolerance without flips, the group (closed surfaces) or the open
  //! surface's loop holonomies (relation and boundary lengths to FuchsianGroupOptions::tolerance)
  //! pass their checks, the projective atlas verifies.
  bool ok = false;
  std::string message;  //!< first failure when !ok
  HyperbolicAtlasTimings timings;
};

//! Klein-disk coordinates of a hyperbolic development as a PlanarLayout (corner_uv from the
//! copies' Klein points, copy data, face order, diameter, flips and edge error carried over).
PlanarLayout klein_planar_layout(const HyperbolicLayout& layout);

//! \throw InvalidInput if the mesh is not a connected surface with χ < 0, or as the steps do
//!        (invalid options, a user cut graph that is not valid).
//! Stops after the metric (ok = false, later parts empty) when the flow did not converge.
HyperbolicAtlasResult compute_hyperbolic_atlas(const TriangleMesh& mesh, const HyperbolicAtlasOptions& options = {});
//! The same from an intrinsic triangulation (its lengths are the start metric), e.g. a glued
//! polygon that no mesh in R³ carries.
HyperbolicAtlasResult compute_hyperbolic_atlas(const IntrinsicTriangulation& input,
                                               const HyperbolicAtlasOptions& options = {});

}  // namespace msp
