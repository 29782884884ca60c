#pragma once
//! Holonomies of the cut loops of a hyperbolic metric by developing each loop's strip of faces
//! (Jin, Zeng, Luo, Gu, "Computing Teichmüller shape space", TVCG 2009, §4.2.3): the
//! representation of π₁(S, x₀) in PSL(2,R) read off the developing map itself, without products
//! of side pairings.
//!
//! The basepoint x₀ lies in a reference face F₀ at the cut's base vertex, which is placed in
//! the Poincaré disk with its base corner at the origin and its next corner on the positive real
//! axis. A loop (sides h₁ … h_m from the base vertex back to it) is developed face by face
//! across edges, chart to chart (atlas/hyperbolic/dd_development.h: each crossing composes the SL(2,R)
//! transition between the two faces' own frames, in double-double): from F₀ around the base vertex to
//! face(h₁), then at every vertex v_j = head(h_j) around v_j from face(h_j) to face(h_{j+1})
//! through the faces on the loop's left, finally around the base vertex back to F₀. F₀ arrives
//! at a new placement, image of the first by one isometry H_γ: the holonomy. Developing is
//! equivariant, so H_{γδ} = H_γ H_δ (γ run first): a homomorphism, and the cut-disk boundary
//! word W (a product of the loops, trivial in π₁) must give H_W = I — the check. Every arc
//! inside the star of the base vertex is homotopic to any other with the same ends (K = 0
//! there), so the sectors passed at the base vertex do not change the classes.
//!
//! The same loop pushed to its right (around v_j the other way, from face(twin h_j) to
//! face(twin h_{j+1})) is homotopic to it with the same arcs at the base vertex, so it must give
//! the same holonomy from a disjoint set of faces: LoopSide::right, an independent check.
//!
//! Precision. The product of transitions along a strip reaching distance r from F₀ has entries
//! ~e^{r/2}; in double-double (~1e-32) its rounding stays far below the double metric's own
//! closure (K ≈ 1e-15 per vertex, weighted by e^r), which is then the floor of the relation —
//! where placing the strip's points in long double added ε_ld e^r per face, and a product of side
//! pairings fitted in a fundamental domain of radius R carries ε e^{2R} per factor.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "msp/atlas/topology/canonical_generators.h"
#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

using Matrix2ld = Eigen::Matrix<long double, 2, 2>;

enum class LoopSide { left, right };

struct LoopHolonomyDevelopment {
  int reference_face = -1;  //!< F₀: the face of the first side of loop 0
  //! Per cut loop: the holonomy in SL(2,R) (upper half plane, Cayley map of the SU(1,1) element;
  //! atlas/hyperbolic/hyperbolic_geometry.h), one of its two lifts.
  std::vector<Matrix2ld> loop;
  std::vector<int> strip_faces;  //!< per loop: faces developed
  //! max |(H_W ∓ I)_jk| (the smaller sign) of the cut-disk boundary word W in these holonomies;
  //! infinity when no boundary word was given.
  long double boundary_word_residual = 0;
};

//! \param boundary_word the cut disk's word in the loops (CutGraphCheck::boundary_word); empty:
//!        the residual is not computed.
//! \pre cut a cut graph of tri (loops through cut.base_vertex), edge_lengths a hyperbolic metric
//!      (K ≡ 0; geodesic boundary).
//! Surfaces with boundary: a loop's sides may include boundary halfedges run backwards (~h, face
//! on the right; atlas/topology/cut_graph.h) and boundary halfedges (face on the left only), so
//! each side is developed through the face on the chosen side where there is one and through the
//! face on its other side where the boundary leaves no choice; around a vertex the rotation goes
//! the way that stays inside the surface. Every such arc runs inside the star of a vertex (a disk
//! or a half disk), so the class of the loop is unchanged. On a surface with boundary the two
//! sides therefore share faces and are not independent.
//! \throw InvalidInput if the sizes do not match, a loop is not a closed path of sides through the
//!        base vertex, or a face violates the triangle inequality.
LoopHolonomyDevelopment develop_loop_holonomies(const IntrinsicTriangulation& tri,
                                                const std::vector<double>& edge_lengths, const CutGraph& cut,
                                                const GroupWord& boundary_word, LoopSide side = LoopSide::left);

//! The product of a word in the loops (letter ±(k+1): loop k or its inverse), in long double.
Matrix2ld evaluate_holonomy_word(const std::vector<Matrix2ld>& loop, const GroupWord& word);

//! max |(m ∓ I)_jk|, the smaller sign.
long double distance_from_plus_minus_identity(const Matrix2ld& m);

}  // namespace msp
