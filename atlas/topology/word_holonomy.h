#pragma once
//! Holonomies of words in the cut loops for any group of homogeneous 3×3 matrices: the rigid
//! motions of the flat atlas (atlas/flat/flat_atlas.h) and the Lorentz matrices of the Fuchsian
//! group (atlas/hyperbolic/fuchsian_group.h) share this combinatorics of the cut disk's boundary word.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "msp/atlas/topology/canonical_generators.h"

namespace msp {

//! Holonomies of the cut loops as loops based at the base vertex (closed surfaces). A side
//! pairing g_k is not the holonomy of loop k (on a torus the pairing of the horizontal sides is
//! the vertical translation: the holonomy of the dual loop). With the cut disk's boundary word
//! x_0 … x_{n−1}, corners p_i (p_i = start of side i) satisfy p_i = n(x_i) p_σ(i), σ(i) =
//! partner(i) + 1 (DeckTransformations' convention), so p_i = δ_i p_0 with δ_0 = I and
//! δ_σ(i) = n(x_i)⁻¹ δ_i around the vertex cycle; the loop along side i lifted from p_0 ends at
//! δ_i⁻¹ δ_{i+1} p_0, so its holonomy is δ_i⁻¹ δ_{i+1}, and loops compose as a homomorphism.
//! The same combinatorics serves any group of homogeneous 3×3 matrices: the rigid motions here,
//! the Lorentz matrices of the Fuchsian group (atlas/hyperbolic/fuchsian_group.h).
struct LoopHolonomies {
  std::vector<Eigen::Matrix3d> loop;  //!< per cut loop k: the holonomy of letter +(k+1)
  std::vector<Eigen::Matrix3d> loop_inverse;  //!< per cut loop k: loop[k]⁻¹, by the group's exact inverse
  //! max over letters of the group's identity residual of hol(x at its + position) ·
  //! hol(x⁻¹ at its − position): both occurrences of a letter must give inverse holonomies.
  double consistency_residual = 0;
  bool ok = false;      //!< the word pairs every letter once with each sign and has one vertex class
  std::string message;  //!< why not, when !ok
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
//! The holonomy of a word in the cut loops (inverse letters from LoopHolonomies::loop_inverse).
Eigen::Matrix3d evaluate_loop_word(const LoopHolonomies& h, const GroupWord& word);


}  // namespace msp
