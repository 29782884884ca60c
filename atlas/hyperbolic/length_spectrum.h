#pragma once
//! Length spectrum of a closed hyperbolic surface from its Fuchsian group: the sorted lengths of
//! the shortest closed geodesics, each with a word, plus the systole — a descriptor of the
//! surface that does not depend on the marking (Teichmüller paper, §3.3: |tr φ_γ| = 2 cosh(l_γ/2)).
//!
//! Input: the SL(2,R) matrices (upper half plane) of canonical generators a1, b1, …, ag, bg with
//! a1 b1 a1⁻¹ b1⁻¹ ⋯ ag bg ag⁻¹ bg⁻¹ = ±I. Words use the letters of atlas/topology/canonical_generators.h:
//! generator k (0-based, in the order a1, b1, …, ag, bg) is letter k+1, its inverse −(k+1); so
//! a_i = 2i−1 and b_i = 2i.
//!
//! Method (certified, not a word-length cut-off). Closed geodesics are the conjugacy classes of
//! primitive hyperbolic elements, up to inversion. Enumerating cyclic words up to a length L does
//! not by itself guarantee that the shortest geodesics were found, so the enumeration is
//! geometric:
//!  1. A base point p (minimiser of Σ_s cosh d(x, s x) over the generators, moved off symmetry
//!     by a small jitter) and the Dirichlet domain D = {x : d(x,p) ≤ d(x,γp) ∀γ} are computed
//!     from group elements found by a breadth-first search, as an intersection of half-planes in
//!     the Klein model (bisectors are straight chords there). The candidate polygon always
//!     contains D; it is accepted as D when it is compact and its area (Gauss–Bonnet,
//!     (n−2)π − Σ angles) equals 4π(g−1), the area of any fundamental domain, to
//!     `domain_area_tolerance` (relative). This is the certificate: D ⊆ polygon and equal areas.
//!  2. Every closed geodesic of length l has a lift (an axis of a conjugate γ) crossing D, and
//!     then γ moves a point of D by l, so d(D, γD) ≤ l. The tiles γD within distance Λ of D are
//!     connected through side pairings (follow the shortest segment from D to γD), so a
//!     breadth-first search over the side pairings of D, keeping tiles whose lower bound on
//!     d(D, γD) is ≤ Λ, reaches every such γ. The bound: for a side line of D, the distance
//!     beyond it of the nearest point of γD — minimised over the edges of γD, not only its
//!     vertices (the region beyond an equidistant curve is not convex), both for γ and γ⁻¹. All geodesics of length ≤ Λ are
//!     thus found; Λ grows in steps until `count` geodesics (with multiplicity) are certified.
//!  3. Elements with the same (unoriented) axis are merged; the one of smallest translation
//!     length is primitive, the others are its powers and dropped. Geodesics whose lengths agree
//!     to `cluster_tolerance` (relative) form one entry of `geodesics`. Distinct words equal in
//!     the group (through the relation) are the same element and are merged in step 1–2 by
//!     their orbit point γp, never counted twice.
//!  4. Multiplicity (number of distinct unoriented closed geodesics of one length): the lifts
//!     crossing D cut each closed geodesic into arcs, whose lengths sum to its length, so
//!     Σ_axes |axis ∩ D| / l is the number of geodesics of length l. It is certified when this
//!     sum is within 1e-6 of an integer (fails only if a geodesic runs along a side of D, which
//!     the jitter of the base point avoids generically).
//! Not guaranteed: the words are representatives, not shortest words. Elements are identified
//! when their orbit points are within match_distance (1e-3): this absorbs rounding and an
//! inexact input relation, and assumes the systole exceeds it. The certificate is to double
//! precision and to domain_area_tolerance; entries grow like e^{d/2} along the search.
#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

#include "msp/atlas/topology/canonical_generators.h"
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"

namespace msp {

//! The length of the closed geodesic of a hyperbolic SL(2,R) element,
//! translation_length_from_trace(tr m) (atlas/hyperbolic/hyperbolic_geometry.h).
//! \throw InvalidInput if the trace is not finite or |tr| ≤ 2 (not hyperbolic).
double geodesic_length(const Eigen::Matrix2d& m);

//! The product of the generator matrices along a word (letter k+1 = generators[k], −(k+1) its
//! inverse). \throw InvalidInput if a letter is 0 or out of range.
Eigen::Matrix2d evaluate_word(const std::vector<Eigen::Matrix2d>& generators, const GroupWord& word);

//! Canonical representative of a cyclic word up to rotation and inversion: the lexicographically
//! smallest rotation of the cyclically reduced word or of its inverse. Conjugate words (in the
//! free group) and inverse words get the same form.
GroupWord canonical_cyclic_word(const GroupWord& word);
//! "a1 b1 a1^-1 b1^-1" notation (letters beyond 2g would read a/b of a higher handle).
std::string word_to_string(const GroupWord& word);

//! What check_surface_group measured.
struct SurfaceGroupCheck {
  int genus = 0;
  double relation_residual = 0.0;  //!< max entry of Π[a_i,b_i] ∓ I (the smaller sign)
  double max_det_error = 0.0;      //!< max_k |det − 1| / max(1, |G_k|_F²)
  double min_abs_trace = 0.0;      //!< smallest |tr| over the generators (> 2 required)
};

//! Validates canonical generators of a closed surface group of genus g ≥ 2.
//! \throw InvalidInput naming the generator: count not even or < 4, a non-finite entry,
//! |det − 1| > det_tolerance · max(1, |G|_F²), |tr| ≤ 2 + parabolic_tolerance (elliptic or
//! parabolic), or relation residual > relation_tolerance. A non-empty relator replaces the
//! canonical product Π [a_i, b_i] in the relation check.
SurfaceGroupCheck check_surface_group(const std::vector<Eigen::Matrix2d>& generators,
                                      double det_tolerance, double relation_tolerance,
                                      double parabolic_tolerance = 1e-9, const GroupWord& relator = {});

struct LengthSpectrumOptions {
  //! Enumerate until at least this many closed geodesics (counted with multiplicity) are
  //! certified; the descriptor `lengths` has this many entries when `ok`.
  int count = 20;
  //! Also enumerate every closed geodesic of length ≤ this (hyperbolic units); 0: only `count`.
  double length_bound = 0.0;
  //! Geodesics whose lengths differ by at most this times the length are one entry (relative).
  double cluster_tolerance = 1e-7;
  //! Two group elements are one when their orbit points are closer than this (hyperbolic
  //! distance): absorbs rounding and an inexact relation; must stay below the systole.
  double match_distance = 1e-3;
  //! Two axes are one when their unit normals (hyperboloid) agree to this, coordinate-wise.
  double axis_tolerance = 1e-7;
  double det_tolerance = 1e-9;       //!< see check_surface_group
  double relation_tolerance = 1e-6;  //!< see check_surface_group (absolute, on matrix entries)
  //! The defining relation of the given generators as a word in them (letters as above), checked
  //! instead of the canonical Π [a_i, b_i] when not empty: any 2g generators of the surface group
  //! with one relator will do (the enumeration itself only uses the group they generate), e.g.
  //! the side pairings of a fundamental polygon with its vertex-cycle relation, which is far
  //! better conditioned than canonical generators built from them.
  GroupWord relator;
  //! The base point is moved this far (hyperbolic distance) off the optimum, so that no side of
  //! the Dirichlet domain lies on a closed geodesic (symmetric surfaces); 0 disables it.
  double base_point_jitter = 0.0137;
  //! The Dirichlet polygon is accepted when |area − 4π(g−1)| ≤ this · 4π(g−1).
  double domain_area_tolerance = 1e-8;
  double length_step = 0.5;          //!< growth of the certified bound Λ per round
  double max_length_bound = 40.0;    //!< stop (ok = false) beyond this Λ
  std::size_t max_elements = 20'000'000;  //!< stop (ok = false) beyond this many tiles
  //! \return false (with a reason) for non-positive count, negative or non-finite tolerances.
  bool is_valid(std::string* why = nullptr) const;
};

//! One length of the spectrum (all closed geodesics of that length, within cluster_tolerance).
struct ClosedGeodesic {
  double length = 0.0;  //!< mean over the cluster (hyperbolic units)
  //! Number of distinct unoriented primitive closed geodesics of this length; when
  //! !multiplicity_certified this is the rounded estimate (at least 1).
  int multiplicity = 0;
  double multiplicity_estimate = 0.0;  //!< Σ |axis ∩ D| / length (an integer up to rounding)
  bool multiplicity_certified = false;
  GroupWord word;       //!< canonical cyclic word of one representative (shortest found)
  double abs_trace = 0.0;  //!< |tr| of that representative, 2 cosh(length/2)
};

struct LengthSpectrum {
  int genus = 0;
  std::vector<ClosedGeodesic> geodesics;  //!< distinct lengths, ascending, all ≤ certified_bound
  //! The descriptor: the first `count` lengths with multiplicity (each length repeated
  //! multiplicity times), ascending; fewer when !ok.
  std::vector<double> lengths;
  double systole = 0.0;
  GroupWord systole_word;
  int systole_multiplicity = 0;
  //! Every closed geodesic of length ≤ this was enumerated (the Λ of the last round).
  double certified_bound = 0.0;
  bool ok = false;                        //!< complete: lengths holds `count` certified entries
  bool multiplicities_certified = false;  //!< every entry's multiplicity is certified
  std::string message;                    //!< why not, when !ok

  // Diagnostics.
  SurfaceGroupCheck input;
  Eigen::Vector2d base_point{0.0, 1.0};  //!< (x, y) in the upper half plane
  double domain_radius = 0.0;            //!< max d(p, vertex of D)
  double domain_inradius = 0.0;          //!< min d(p, side of D)
  int domain_sides = 0;                  //!< sides of D (= side pairings used by the search)
  double domain_area = 0.0;
  double domain_area_error = 0.0;        //!< |area − 4π(g−1)|
  std::size_t domain_elements = 0;       //!< group elements used to cut out D
  double domain_search_radius = 0.0;     //!< displacement bound of that search
  std::size_t rounds = 0;                //!< enumeration rounds (values of Λ tried)
  std::size_t tiles = 0;                 //!< tiles γD visited in the last round
  std::size_t primitive_axes = 0;        //!< distinct primitive axes crossing D, length ≤ Λ
  int max_word_length = 0;               //!< longest representative word (cyclically reduced)
  double max_entry = 0.0;                //!< largest matrix entry met (conditioning)
  double seconds_domain = 0.0;
  double seconds_enumeration = 0.0;
};

//! Computes the length spectrum. \throw InvalidInput for invalid generators or options (see
//! check_surface_group); \throw SolverError if no Dirichlet domain of area 4π(g−1) is found
//! within max_elements (the matrices do not generate a Fuchsian group of a closed surface).
LengthSpectrum length_spectrum(const std::vector<Eigen::Matrix2d>& generators,
                               const LengthSpectrumOptions& options = {});

//! Relative L2 distance between the first `count` sorted lengths (with multiplicity):
//! 2 |a − b|₂ / (|a|₂ + |b|₂) — symmetric, scale-free, 0 for equal spectra; for the distance
//! matrix of `msp teichmuller` (the paper's Table 2 style). \throw InvalidInput if count < 1 or
//! either spectrum has fewer than count lengths.
double length_spectrum_distance(const LengthSpectrum& a, const LengthSpectrum& b, int count = 20);

}  // namespace msp
