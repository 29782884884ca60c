#pragma once
//! Canonical generators of the surface group from a one-vertex polygonal schema.
//!
//! The tree–cotree cut (atlas/topology/cut_graph.h) gives a fundamental polygon whose boundary word W
//! pairs every letter with its inverse but is, from genus 3 on, usually not the canonical
//! a1 b1 a1⁻¹ b1⁻¹ ⋯ ag bg ag⁻¹ bg⁻¹. The classical normalisation of polygonal schemata (cut
//! and paste; e.g. Gallier & Xu, "A guide to the classification theorem for compact surfaces",
//! 2013, §5) does the same in the free group on the cut loops: for a linked pair s, t with
//! W = s X t Y s⁻¹ Z t⁻¹ T (cyclically), the identity
//!   s X t Y s⁻¹ Z t⁻¹ T = h · [d, c] · (X T Z Y) · h⁻¹,  c = X t Y,  d = Y⁻¹ Z⁻¹ s,  h = Z Y,
//! with [d, c] = d c d⁻¹ c⁻¹, splits off one handle and leaves a word of genus g − 1 (X T Z Y),
//! and g steps give W = u · [a1, b1] ⋯ [ag, bg] · u⁻¹ with every a_i, b_i a word in the cut loops.
//! This is exact word algebra (checked by free reduction), so it gives canonical generators of
//! the group — and, through the deck transformations, matrices satisfying the canonical
//! relation — without canonical *cut curves*: the curves a_i, b_i are products of the cut loops,
//! not simple loops one could cut along (that is the geometric algorithm of Lazarus, Pocchiola,
//! Vegter, Verroust 2001, not done here).
//!
//! Letters: +(k+1) is cut loop k, −(k+1) its inverse (the convention of CutGraphCheck).
#include <string>
#include <vector>

namespace msp {

using GroupWord = std::vector<int>;

//! Free reduction (cancel adjacent x x⁻¹ until none is left).
GroupWord reduce_word(const GroupWord& w);
//! Free and cyclic reduction: also cancels x … x⁻¹ around the two ends (a conjugate of the input).
GroupWord cyclically_reduce_word(const GroupWord& w);
GroupWord inverse_word(const GroupWord& w);
GroupWord concatenate(const GroupWord& a, const GroupWord& b);

struct CanonicalGenerators {
  std::vector<GroupWord> a, b;  //!< a_i, b_i as reduced words in the cut loops
  //! With boundary letters: c_j, one per boundary letter in the order they are left over, each
  //! a conjugate S_j x_j S_j⁻¹ of its letter (or of its inverse); W = u · Π [a_i, b_i] · Π c_j · u⁻¹.
  std::vector<GroupWord> c;
  GroupWord conjugator;         //!< u: W = u · Π [a_i, b_i] · (Π c_j) · u⁻¹ in the free group
  bool ok = false;              //!< the identity was verified by free reduction
  std::string message;          //!< why not, when !ok
};

//! \param boundary_word an orientable one-vertex schema: every letter once with each sign,
//!        except the boundary letters.
//! \param boundary_letters letters (positive ids) that occur once, with either sign: the cut
//!        loops around boundary components of a surface with boundary. Handles are split off as
//!        above (the identity holds whatever X, Y, Z, T contain); what is left when no linked
//!        pair remains must be the boundary letters with properly nested pairs between them,
//!        which is Π S_j x_j S_j⁻¹ exactly (S_j the pairs open before x_j).
//! ok = false (with a message) for a word that is not one (a letter unpaired, or no linked pair
//! left while paired letters remain crossing — a schema with more than one vertex class).
CanonicalGenerators canonical_generators(const GroupWord& boundary_word, const std::vector<int>& boundary_letters = {});

}  // namespace msp
