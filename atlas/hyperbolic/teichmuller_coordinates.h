#pragma once
//! Teichmüller length coordinates of a marked closed hyperbolic surface from its canonical
//! Fuchsian generators (Teichmüller paper §3.4 and §4.3: Luo's coordinates, the lengths of the
//! geodesics in a fixed set of homotopy classes built from the building blocks of Fig. 5,
//! computed from traces |tr φ_γ| = 2 cosh(l_γ/2), §3.3).
//!
//! Count. The paper uses 6g − 5 + 3r lengths (7 for genus 2 — its Table 1 — and 13 for genus
//! 3, §5), one more than dim T = 6g − 6 + 3r, because no 6g − 6 length functions embed T
//! (Wolpert) while 6g − 5 suitable ones do (Schmutz 1993). The OCR'd paper has no figures, so
//! the exact loops of its Fig. 5f cannot be read off; this is the set used here, for the
//! decomposition of Fig. 5d (one-holed tori T_i joined by pairs of pants), closed surfaces
//! (r = 0; surfaces with boundary: the second overload below):
//!  - for every handle i = 1..g: a_i, b_i, a_i b_i (3g words). They determine the one-holed torus
//!    T_i, including its boundary c_i = [a_i, b_i] (tr c_i = x² + y² + z² − xyz − 2);
//!  - for g ≥ 4, the separating curves d_k = [a1,b1]⋯[a_k,b_k], k = 2..g−2 (the interior cuffs
//!    of the pants P_k bounded by d_{k−1}, c_k, d_k; d_1 = c_1 and d_{g−1} = c_g⁻¹ are redundant);
//!  - twist words across the cuffs between consecutive handles: a_{k−1} a_k and b_{k−1} b_k for
//!    k = 2..g, except that genus 2 uses only a1 a2 (one cuff c1 = c2⁻¹, whose length both tori
//!    determine: that redundant length is the paper's extra coordinate).
//! Total 3g + max(0, g−3) + 2(g−1) = 6g − 5 for g ≥ 3, and 6 + 1 = 7 for g = 2.
//! These depend on the marking: another choice of canonical generators gives other values (the
//! marking-independent descriptor is the length spectrum, atlas/hyperbolic/length_spectrum.h). Injectivity
//! of this particular set on T is not proven here.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "msp/atlas/topology/canonical_generators.h"
#include "msp/atlas/hyperbolic/loop_holonomy.h"

namespace msp {

//! One coordinate: a named word in a1..bg (letters as in atlas/hyperbolic/length_spectrum.h).
struct LengthCoordinateWord {
  std::string name;  //!< e.g. "a1 b1", "[a1,b1][a2,b2]"
  std::string role;  //!< "torus" (block I), "cuff" (separating curve), "twist"
  GroupWord word;
};

//! The coordinate words for genus g ≥ 2, in the order documented above.
//! \throw InvalidInput if genus < 2.
std::vector<LengthCoordinateWord> teichmuller_coordinate_words(int genus);

//! Surfaces with r ≥ 1 boundary curves (geodesic boundary of free length; dim T = 6g − 6 + 3r),
//! for canonical generators with Π [a_i, b_i] · c_1 ⋯ c_r = 1 (letters a_i = 2i − 1, b_i = 2i,
//! c_j = 2g + j). The holes x_1 … x_n, n = g + r, are the handles' commutators [a_i, b_i] and then
//! the c_j; the chain of pants bounded by d_k = x_1 ⋯ x_k (k = 2 … n − 2) cuts the surface:
//!  - per handle a_i, b_i, a_i b_i (the one-holed torus with boundary x_i), 3g words;
//!  - per boundary c_j, r words ("boundary");
//!  - the interior cuffs d_k, n − 3 words, and per cuff a twist word x_k x_{k+1} crossing it;
//!  - per handle a twist word a_i x_{i+1} crossing its boundary x_i (for n ≥ 3).
//! Total 3g + r + 2(n − 3) + g = 6g − 6 + 3r for n ≥ 3; for n ≤ 2 (the one-holed torus) the
//! 3 torus words and the boundary, 4 (one more than dim T, like the closed count).
//! These are msp's choice for the paper's building-block decomposition (its figures are not
//! in the OCR'd text); injectivity on T is not proven here.
//! \throw InvalidInput if boundaries < 1 or 2 − 2g − r ≥ 0.
std::vector<LengthCoordinateWord> teichmuller_coordinate_words(int genus, int boundaries);

struct TeichmullerCoordinateOptions {
  double det_tolerance = 1e-9;       //!< see check_surface_group (atlas/hyperbolic/length_spectrum.h)
  double relation_tolerance = 1e-6;  //!< see check_surface_group
  //! teichmuller_coordinates_from_loops: bound on |H_W ∓ I| of the cut-disk word in the
  //! developed loop holonomies (both sides).
  double loop_relation_tolerance = 1e-8;
};

struct LengthCoordinate {
  LengthCoordinateWord word;
  double abs_trace = 0.0;  //!< |tr| of the product matrix
  double length = 0.0;     //!< 2 acosh(|tr|/2)
  //! teichmuller_coordinates_from_loops only: the word in the cut loops, freely and cyclically
  //! reduced (the trace is a class function), and |length − the same from the loops developed
  //! on their right sides| — an independent computation, so an estimate of the error.
  GroupWord loop_word;
  double error_estimate = 0.0;
};

struct TeichmullerCoordinates {
  int genus = 0;
  int boundaries = 0;
  std::vector<LengthCoordinate> coordinates;  //!< 6g − 5 entries (7 for g = 2)
  double relation_residual = 0.0;             //!< of the input (check_surface_group; from loops: |H_W ∓ I|)
  double max_error_estimate = 0.0;            //!< from loops: max over the coordinates
};

//! \throw InvalidInput as check_surface_group, or if a coordinate word is not hyperbolic (the
//! matrices are then no Fuchsian surface group).
TeichmullerCoordinates teichmuller_coordinates(const std::vector<Eigen::Matrix2d>& generators,
                                               const TeichmullerCoordinateOptions& options = {});

//! The same coordinates from the developed holonomies of the cut loops (atlas/hyperbolic/loop_holonomy.h)
//! and the canonical generators as words in them (atlas/topology/canonical_generators.h). Products of
//! side pairings or of long canonical words lose e^(word length) to rounding (README); here each
//! coordinate word is written in the loops, reduced freely and cyclically, and multiplied out in
//! long double from holonomies accurate to ~1e-14. The relation needs no ill-conditioned
//! product: Π [a_i, b_i] = u⁻¹ W u holds exactly in the free group (canonical.ok, verified by
//! free reduction) and H_W = ±I is checked on both developments.
//! \param left, right the developments of the same loops on their two sides (LoopSide).
//! 	hrow InvalidInput if canonical is not ok or does not match the loops, the developments
//!        differ in size, |H_W ∓ I| exceeds options.loop_relation_tolerance, or a coordinate
//!        word is not hyperbolic.
TeichmullerCoordinates teichmuller_coordinates_from_loops(const LoopHolonomyDevelopment& left,
                                                          const LoopHolonomyDevelopment& right,
                                                          const CanonicalGenerators& canonical,
                                                          const TeichmullerCoordinateOptions& options = {});

//! Surfaces with boundary (canonical.c not empty; teichmuller_coordinate_words(g, r)): from the
//! loops developed on their left sides only — a boundary loop has no right side — so
//! error_estimate is NaN (not measured); the relation check is the same (H_W = ±I).
//! \throw InvalidInput as above, or if canonical has no boundary words.
TeichmullerCoordinates bordered_teichmuller_coordinates_from_loops(const LoopHolonomyDevelopment& left,
                                                                   const CanonicalGenerators& canonical,
                                                                   const TeichmullerCoordinateOptions& options = {});

//! Euclidean distance between the length coordinates of two surfaces of the same genus (the
//! paper's approximation of the Teichmüller distance, §5, Table 2). Marking-dependent.
//! \throw InvalidInput if the genera differ.
double coordinate_distance(const TeichmullerCoordinates& a, const TeichmullerCoordinates& b);

}  // namespace msp
