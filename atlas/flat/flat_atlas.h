#pragma once
//! The whole affine-atlas pipeline on one mesh: flat metric (atlas/metric/flat_metric.h) →
//! cut graph through the singular (or base) vertex (atlas/topology/cut_graph.h) → layout of the cut disk
//! (atlas/charts/planar_layout.h) → deck transformations (atlas/flat/deck_transformations.h) → charts and
//! transition maps (atlas/charts/chart_atlas.h) → verification (atlas/charts/atlas_verification.h). Gu et al.
//! 2008, "Manifold splines with a single extraordinary point", §4 steps 1–5. Used by `msp atlas`
//! and by the spline fitting.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/charts/atlas_verification.h"
#include "msp/atlas/topology/canonical_generators.h"
#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/topology/word_holonomy.h"
#include "msp/atlas/flat/deck_transformations.h"
#include "msp/atlas/metric/flat_metric.h"
#include "msp/atlas/charts/planar_layout.h"
#include "msp/core/triangle_mesh.h"

namespace msp {

struct FlatAtlasOptions {
  FlatMetricOptions metric;
  //! A user cut graph (atlas/topology/user_cut_graph.h): loops as vertex sequences of the metric's mesh,
  //! through the singular vertex when there is one. Empty: tree–cotree (atlas/topology/cut_graph.h).
  std::vector<std::vector<int>> cut_loops;
  std::vector<std::string> cut_kinds;  //!< per user loop "handle" / "boundary" / "" (see cut_graph_from_loops)
  PlanarLayoutOptions layout;
  AtlasVerificationOptions verification;
  //! The arithmetic of the layout and the chart coordinates (core/precision.h); replaces
  //! layout.precision. Automatic: double unless the layout's dynamic range asks for more.
  PrecisionPolicy precision;
};

struct FlatAtlasTimings {  //!< seconds
  double metric = 0, cut = 0, layout = 0, deck = 0, charts = 0, verify = 0;
  double atlas_total = 0;  //!< everything after the metric
};

//! The Euclidean case: the deck matrices, rigid inverses, residual max |M p − p| / diameter over
//! the layout's bounding-box corners.
LoopHolonomies loop_holonomies(const DeckTransformations& deck, const PlanarLayout& layout);

struct FlatAtlasResult {
  FlatMetricResult metric;  //!< its flow.triangulation is the triangulation of everything below
  int base_vertex = -1;     //!< of the cut graph: the singular vertex if there is one
  CutGraph cut;
  PlanarLayout layout;
  DeckTransformations deck;
  ChartAtlas atlas;
  AtlasVerification verification;
  //! The arithmetic the layout and the charts were computed in, and why (PlanarLayout::precision;
  //! "double" with the metric's message when the flow did not converge).
  PrecisionChoice precision;
  //! Closed surfaces (genus ≥ 1): canonical generators a_i, b_i as words in the cut loops
  //! (atlas/topology/canonical_generators.h), their deck matrices and the canonical relation
  //! [A1, B1] ⋯ [Ag, Bg] = I measured like DeckTransformations::relation_residual.
  CanonicalGenerators canonical;
  LoopHolonomies holonomies;
  std::vector<Eigen::Matrix3d> canonical_a, canonical_b;
  double canonical_relation_residual = 0;
  //! The metric converged and every check passed: cut a disk with a valid schema, layout
  //! without flips and within its edge tolerance, deck relation (when it applies) within 1e-8,
  //! atlas verification ok.
  bool ok = false;
  std::string message;  //!< first failure when !ok
  FlatAtlasTimings timings;
};


//! \throw InvalidInput as compute_flat_metric does.
//! Stops after the metric (ok = false, the later parts empty) when the flow did not converge.
FlatAtlasResult compute_flat_atlas(const TriangleMesh& mesh, const FlatAtlasOptions& options = {});

}  // namespace msp
