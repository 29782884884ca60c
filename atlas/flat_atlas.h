#pragma once
//! The whole affine-atlas pipeline of issue 4 on one mesh: flat metric (atlas/flat_metric.h) →
//! cut graph through the singular (or base) vertex (atlas/cut_graph.h) → layout of the cut disk
//! (atlas/planar_layout.h) → deck transformations (atlas/deck_transformations.h) → charts and
//! transition maps (atlas/affine_atlas.h) → verification (atlas/atlas_verification.h). Gu et al.
//! 2008, "Manifold splines with a single extraordinary point", §4 steps 1–5. Used by `msp atlas`
//! and by the spline fitting.
#include <functional>
#include <string>

#include "atlas/affine_atlas.h"
#include "atlas/atlas_verification.h"
#include "atlas/canonical_generators.h"
#include "atlas/cut_graph.h"
#include "atlas/deck_transformations.h"
#include "atlas/flat_metric.h"
#include "atlas/planar_layout.h"
#include "io/triangle_mesh.h"

namespace msp {

struct FlatAtlasOptions {
  FlatMetricOptions metric;
  //! A user cut graph (atlas/user_cut_graph.h): loops as vertex sequences of the metric's mesh,
  //! through the singular vertex when there is one. Empty: tree–cotree (atlas/cut_graph.h).
  std::vector<std::vector<int>> cut_loops;
  std::vector<std::string> cut_kinds;  //!< per user loop "handle" / "boundary" / "" (see cut_graph_from_loops)
  PlanarLayoutOptions layout;
  AtlasVerificationOptions verification;
};

struct FlatAtlasTimings {  //!< seconds
  double metric = 0, cut = 0, layout = 0, deck = 0, charts = 0, verify = 0;
  double atlas_total = 0;  //!< everything after the metric
};

//! Holonomies of the cut loops as loops based at the base vertex (closed surfaces). A side
//! pairing g_k is not the holonomy of loop k (on a torus the pairing of the horizontal sides is
//! the vertical translation: the holonomy of the dual loop). With the cut disk's boundary word
//! x_0 … x_{n−1}, corners p_i (p_i = start of side i) satisfy p_i = n(x_i) p_σ(i), σ(i) =
//! partner(i) + 1 (DeckTransformations' convention), so p_i = δ_i p_0 with δ_0 = I and
//! δ_σ(i) = n(x_i)⁻¹ δ_i around the vertex cycle; the loop along side i lifted from p_0 ends at
//! δ_i⁻¹ δ_{i+1} p_0, so its holonomy is δ_i⁻¹ δ_{i+1}, and loops compose as a homomorphism.
//! The same combinatorics serves any group of homogeneous 3×3 matrices: the rigid motions here,
//! the Lorentz matrices of the Fuchsian group (atlas/fuchsian_group.h).
struct LoopHolonomies {
  std::vector<Eigen::Matrix3d> loop;  //!< per cut loop k: the holonomy of letter +(k+1)
  std::vector<Eigen::Matrix3d> loop_inverse;  //!< per cut loop k: loop[k]⁻¹, by the group's exact inverse
  //! max over letters of the group's identity residual of hol(x at its + position) ·
  //! hol(x⁻¹ at its − position): both occurrences of a letter must give inverse holonomies.
  double consistency_residual = 0;
  bool ok = false;
};

//! A group of 3×3 matrices for loop_holonomies: its exact inverse and how far an element is from
//! the identity (the unit of the residuals).
struct HolonomyGroup {
  std::function<Eigen::Matrix3d(const Eigen::Matrix3d&)> inverse;
  std::function<double(const Eigen::Matrix3d&)> identity_residual;
};

//! \param boundary_word the cut disk's (DeckTransformations::boundary_word convention)
//! \param pairings per cut loop k: the side pairing g_k (left copy → right copy)
//! ok = false if the word does not pair every letter once with each sign or has more than one
//! vertex class.
LoopHolonomies loop_holonomies(const std::vector<int>& boundary_word, const std::vector<Eigen::Matrix3d>& pairings,
                               const HolonomyGroup& group);
//! The Euclidean case: the deck matrices, rigid inverses, residual max |M p − p| / diameter over
//! the layout's bounding-box corners.
LoopHolonomies loop_holonomies(const DeckTransformations& deck, const PlanarLayout& layout);

struct FlatAtlasResult {
  FlatMetricResult metric;  //!< its flow.triangulation is the triangulation of everything below
  int base_vertex = -1;     //!< of the cut graph: the singular vertex if there is one
  CutGraph cut;
  PlanarLayout layout;
  DeckTransformations deck;
  AffineAtlas atlas;
  AtlasVerification verification;
  //! Closed surfaces (genus ≥ 1): canonical generators a_i, b_i as words in the cut loops
  //! (atlas/canonical_generators.h), their deck matrices and the canonical relation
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

//! The holonomy of a word in the cut loops (inverse letters from LoopHolonomies::loop_inverse).
Eigen::Matrix3d evaluate_loop_word(const LoopHolonomies& h, const GroupWord& word);

//! \throw InvalidInput as compute_flat_metric does.
//! Stops after the metric (ok = false, the later parts empty) when the flow did not converge.
FlatAtlasResult compute_flat_atlas(const TriangleMesh& mesh, const FlatAtlasOptions& options = {});

}  // namespace msp
