#pragma once
//! Bivariate simplex splines, the building block of the DMS triangular B-splines
//! (spline/dms_space.h).
//!
//! For a multiset V of m + 1 = n + 3 knots in ℝ² (not all collinear) the simplex spline
//! M(·|V) is the density of the projection of an (m)-simplex onto the plane; it is a piecewise
//! polynomial of degree n, non-negative, supported on conv(V), with breaks only on the lines
//! through pairs of knots, and C^{n−1} where the knots are in general position. msp uses the
//! normalisation of Dahmen, Micchelli, Seidel, "Blossoming begets B-spline bases built better
//! by B-patches", Math. Comp. 59 (1992), §2:
//!   ∫ M(x|V) dx = n!/(n+2)!,
//!   M(x|{a,b,c}) = 1/|det[b−a, c−a]| on the half-open triangle (a,b,c), 0 elsewhere,
//! and the recurrence of Micchelli, "On a numerically efficient method for computing
//! multivariate B-splines" (1979), for any three affinely independent knots W ⊂ V, λ_w(x) the
//! barycentric coordinates of x with respect to W:
//!   M(x|V) = Σ_{w∈W} λ_w(x) M(x|V∖{w})                                   (value)
//!   D_y M(x|V) = n Σ_{w∈W} μ_w M(x|V∖{w}),  y = Σ μ_w w, Σ μ_w = 0        (derivative)
//! i.e. ∇M(x|V) = n Σ_w ∇λ_w M(x|V∖{w}); the Hessian applies the derivative rule to the
//! gradients of the subsets (each with its own W).
//!
//! Half-open triangles: x belongs to the base triangle iff every barycentric coordinate is
//! positive, or is zero and the fixed generic direction half_open_direction() points into the
//! triangle across that side. The side tests are computed from the two knots of the side in a
//! canonical order, so two triangles sharing a side decide a point on it consistently and the
//! degree-0 splines of a triangulation sum to one also on its edges and vertices.
//!
//! Evaluation memoises the values on subsets of the knots (bitmask keys), so the cost is the
//! number of distinct subsets reached, not the 3^n terms of the expanded recurrence; a subset
//! whose bounding box misses x is zero without recursion.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace msp {

//! M(x|V) and its derivatives with respect to x.
struct SimplexSplineValue {
  double value = 0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
};

//! The direction d = (1, 10⁻³π) of the half-open rule (any fixed generic direction would do).
Eigen::Vector2d half_open_direction();

//! M(x|{a, b, c}): 1/|det[b−a, c−a]| on the half-open triangle (a, b, c), else 0 (a point within
//! rounding of a side's line is on it; the rule above then decides). The base case of the
//! recurrence, shared with DmsSpace's evaluator.
double simplex_spline_base(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                           const Eigen::Vector2d& x);

//! M(x|knots) with derivatives up to `derivatives` (0: value, 1: + gradient, 2: + Hessian).
//! The subsets' W are chosen greedily (last knot, the knot farthest from it, the knot of largest
//! |det| with both); w, if given, is the top-level W (indices into knots, affinely independent).
//! \throw InvalidInput if knots.size() is not in [3, 8], derivatives not in [0, 2] or w invalid.
SimplexSplineValue simplex_spline(const std::vector<Eigen::Vector2d>& knots, const Eigen::Vector2d& x,
                                  int derivatives = 0);
SimplexSplineValue simplex_spline(const std::vector<Eigen::Vector2d>& knots, const Eigen::Vector2d& x, int derivatives,
                                  const std::array<int, 3>& w);

//! The memoised evaluator behind simplex_spline(): simplex splines on subsets (bitmasks) of one
//! array of at most 32 knots at one point x. With groups > 0 the knots are read as consecutive
//! groups of that size (the DMS knot clouds, spline/dms_space.h); a subset meeting exactly three
//! groups takes W = the last knot of each group present (Dahmen, Micchelli, Seidel 1992, §4:
//! that choice keeps the subsets of V_β^I of the form V_{β'}^I), any other subset the greedy W.
//! Reuse one object across points: reset() invalidates the memo in O(1), no allocation.
class SimplexSplineMemo {
 public:
  SimplexSplineMemo();
  //! \pre count ≤ 32, knots stays valid until the next reset
  void reset(const Eigen::Vector2d* knots, int count, const Eigen::Vector2d& x, int groups = 0);
  double value(std::uint32_t subset);
  //! Value, gradient (derivatives ≥ 1) and Hessian (derivatives = 2) of M(x|subset).
  SimplexSplineValue evaluate(std::uint32_t subset, int derivatives);
  //! The same with an explicit top-level W (knot indices inside subset).
  SimplexSplineValue evaluate(std::uint32_t subset, int derivatives, const std::array<int, 3>& w);
  //! The W the recursion uses for a subset (false: all its knots are collinear, M ≡ 0 a.e.).
  bool choose_w(std::uint32_t subset, std::array<int, 3>& w) const;
  int subsets_evaluated() const { return evaluated_; }

 private:
  struct Slot {
    std::uint32_t key = 0, stamp = 0;
    double value = 0;
  };
  static constexpr int kBits = 12;
  std::vector<Slot> table_;
  std::uint32_t stamp_ = 0;
  const Eigen::Vector2d* knots_ = nullptr;
  int count_ = 0, groups_ = 0, evaluated_ = 0;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  double base(std::uint32_t subset) const;
  double compute(std::uint32_t subset);
  Eigen::Vector2d gradient(std::uint32_t subset);
};

}  // namespace msp
