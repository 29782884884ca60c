#pragma once
//! The Fuchsian group of a developed hyperbolic fundamental domain (Jin, Zeng, Luo, Gu,
//! "Computing Teichmüller shape space", TVCG 2009, §4.2.3): for each cut loop the
//! isometry of H² carrying one side of the cut onto the other, in three forms (Lorentz matrix of
//! SO⁺(2,1), SU(1,1) on the Poincaré disk, SL(2,R) on the upper half plane by the Cayley map;
//! atlas/hyperbolic/hyperbolic_geometry.h), and the canonical generators α_i, β_i with their relation.
//!
//! Convention and sides: those of the Euclidean deck transformations
//! (atlas/flat/deck_transformations.h), so that the combinatorics is shared: loop k's generator g_k
//! carries the left copy (face(h)) of its sides onto the right copy (face(twin h)), and the side
//! it is fitted on is the cut-graph chain of the loop's closing edge (the maximal run of the
//! loop's sides through the closing side whose inner vertices have cut degree 2). g_k is composed
//! chart to chart in double-double (atlas/hyperbolic/dd_development.h): the placements of the
//! closing side's two faces along the layout's gluing tree, each a product of face-to-face
//! transitions built from local lengths and angles, and the transition across the side, so
//! g_k = P_right · across(h)⁻¹ · P_left⁻¹ — never fitted on the domain's double points, which
//! carry ε e^r far into the disk. side_residual measures it on *every* vertex copy of the chain
//! (in the same arithmetic): the closure of the developed metric across the cut; the vertex-cycle
//! relation is multiplied in double-double too. Rounded to double for the three forms below.
//!
//! Canonical generators: the cut loops' holonomies around the base vertex
//! (loop_holonomies of atlas/flat/flat_atlas.h with Lorentz inverses) evaluated on the words a_i, b_i
//! of canonical_generators (atlas/topology/canonical_generators.h), and the relation
//! α1 β1 α1⁻¹ β1⁻¹ ⋯ αg βg αg⁻¹ βg⁻¹ = I in SO⁺(2,1). In SL(2,R) the lifts are defined up to
//! sign each, but a commutator is not, and the product of commutators of a closed surface group's
//! lift is +I (the Euler class 2 − 2g of the unit tangent bundle is even), so the SL(2,R) product
//! is compared with both ±I and its sign reported.
//!
//! Closed surfaces with χ < 0 only. Surfaces with boundary (geodesic boundary: the group is then
//! free, with the boundary holonomies as hyperbolic elements): not done, applicable = false.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "msp/atlas/topology/canonical_generators.h"
#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/topology/word_holonomy.h"
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/hyperbolic_layout.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/hyperbolic/loop_holonomy.h"

namespace msp {

struct FuchsianGroupOptions {
  //! FuchsianGroup::ok requires side and relation residuals ≤ this.
  double tolerance = 1e-8;
  bool is_valid(std::string* why = nullptr) const;
};

//! A hyperbolic isometry in its three forms, with its trace and translation length.
struct FuchsianElement {
  Eigen::Matrix3d lorentz = Eigen::Matrix3d::Identity();  //!< SO⁺(2,1) on the hyperboloid
  Su11 su11;                                              //!< on the Poincaré disk (sign: Re a ≥ 0)
  Eigen::Matrix2d sl2r = Eigen::Matrix2d::Identity();     //!< on the upper half plane (Cayley)
  double trace = 2;              //!< |tr A| = |tr M| = sqrt(tr Λ + 1)
  bool hyperbolic = false;       //!< |tr| > 2
  double translation_length = 0;  //!< 2 acosh(|tr|/2): the length of the closed geodesic
};
FuchsianElement fuchsian_element(const Eigen::Matrix3d& lorentz);

struct FuchsianGenerator {
  int loop = -1;
  FuchsianElement element;
  int side_edges = 0;  //!< edges of the chain (≥ 1)
  //! max over every vertex copy p of the chain (left copy) of d(g p, p') (p' its right copy),
  //! hyperbolic distance.
  double side_residual = 0;
  //! |d(p0, q0) − d(p1, q1)| of the chain's end points on the two sides (diagnostic).
  double end_point_distance_mismatch = 0;
};

struct FuchsianGroupTimings {  //!< seconds
  double generators = 0, canonical = 0, total = 0;
};

struct FuchsianGroup {
  bool applicable = false;  //!< closed surface, every loop a handle loop with a fitted side
  std::string message;      //!< why not applicable, or the first failed check when !ok
  std::vector<FuchsianGenerator> generators;  //!< one per cut loop, in the cut's order
  double max_side_residual = 0;
  bool all_hyperbolic = false;
  double min_trace = 0;  //!< smallest |tr| over the generators
  std::vector<int> boundary_word;  //!< of the cut disk (DeckTransformations' convention)
  CanonicalGenerators canonical;   //!< words a_i, b_i in the cut loops
  //! The boost moving to the origin the copy of the base vertex at corner 0 of the boundary word. holonomies,
  //! alpha, beta and the relation are expressed in this frame (conjugated by it: X ↦ T X T⁻¹),
  //! where a loop's holonomy has entries ~cosh(loop length) rather than ~cosh(length + 2r); the
  //! generators above are in the layout's frame.
  Eigen::Matrix3d base_frame = Eigen::Matrix3d::Identity();
  LoopHolonomies holonomies;       //!< Lorentz holonomies of the cut loops around the base vertex
  //! The cut loops' holonomies developed along each loop on its left and on its right side
  //! (atlas/hyperbolic/loop_holonomy.h, long double), in the frame of the reference face at the base vertex;
  //! the larger of their two cut-disk relation residuals |H_W ∓ I|.
  LoopHolonomyDevelopment developed, developed_right;
  double developed_relation_residual = 0;
  //! The canonical generators α_i, β_i: the words a_i, b_i evaluated on `developed` (long double,
  //! then rounded), in its frame. alpha_words / beta_words: the same words rewritten in the side
  //! pairings (letter ±(k+1) = g_k^{±1}), for reference.
  std::vector<GroupWord> alpha_words, beta_words;
  std::vector<FuchsianElement> alpha, beta;
  //! The surface relation read off the cut disk: the product of the side pairings around its
  //! one vertex cycle (as DeckTransformations::relation_word: n(+k) = g_k⁻¹, n(−k) = g_k), in the
  //! layout's frame: in SL(2,R), max |(Π ∓ I)_jk| (the smaller sign), the relation residual;
  //! in SO⁺(2,1), max |(Π − I)_jk| (entries are squares of the SL(2,R) ones, so it loses twice
  //! the digits). Equivalent to the canonical relation (the canonical words are
  //! verified by free reduction) and far better conditioned: 4g factors with entries
  //! ~cosh(domain diameter / 2). Its floor is the pairings' angular error (side residual / side
  //! length) times e^(domain diameter).
  std::vector<int> relation_word;
  Eigen::Matrix2d relation_product = Eigen::Matrix2d::Identity();
  double relation_residual = 0;
  Eigen::Matrix3d lorentz_relation_product = Eigen::Matrix3d::Identity();
  double lorentz_relation_residual = 0;
  //! Π [α_i, β_i] in SO⁺(2,1) from the rounded α_i, β_i, max |(Π − I)_jk|. The canonical words
  //! are products of up to dozens of loops whose axes lie far from the base point (large
  //! entries), and a commutator of such matrices loses their fourth power to rounding:
  //! reported, not required (the relation holds exactly in the free group, and H_W = ±I is
  //! checked on the loop holonomies: developed_relation_residual).
  Eigen::Matrix3d canonical_relation_product = Eigen::Matrix3d::Identity();
  double canonical_relation_residual = 0;
  //! The same product in SL(2,R), long double; max |(Π ∓ I)_jk| and the sign that fits.
  Eigen::Matrix2d sl2r_relation_product = Eigen::Matrix2d::Identity();
  double sl2r_relation_residual = 0;
  int sl2r_relation_sign = 0;
  bool ok = false;  //!< applicable, all hyperbolic, side and (vertex-cycle) relation residuals ≤ tolerance
  FuchsianGroupTimings timings;
};

//! \pre layout = layout_hyperbolic_disk(tri, edge_lengths, cut.is_cut_edge), cut =
//!      compute_cut_graph(tri) (or a user cut graph), edge_lengths a hyperbolic metric (K ≡ 0;
//!      tri supplies the connectivity only).
//! \throw InvalidInput if the options are invalid, sizes do not match tri, or tri is closed with
//!        χ ≥ 0 (no hyperbolic structure).
FuchsianGroup compute_fuchsian_group(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                     const CutGraph& cut, const HyperbolicLayout& layout,
                                     const FuchsianGroupOptions& options = {});

}  // namespace msp
