#pragma once
//! One triangle of the hyperbolic plane H² (curvature −1) given by its three side lengths:
//! corner angles by the hyperbolic law of cosines in a stable half-angle form, their
//! derivatives with respect to the lengths, and the area π − Σ angles (Gauss–Bonnet).
//! Used by the hyperbolic Ricci flows (atlas/hyperbolic/hyperbolic_metric.h).

namespace msp {

//! Corner angles of a hyperbolic triangle; index k is the corner opposite side k.
struct HyperbolicTriangleAngles {
  double angle[3];  //!< radians; sum < π for a valid triangle
  bool valid;       //!< false if a triangle inequality fails or holds with equality
};

//! Angles from the side lengths l_k (opposite corner k; hyperbolic units, curvature −1).
//! Half-angle form of the hyperbolic cosine law cos θ_a = (cosh b cosh c − cosh a)/(sinh b sinh c):
//!   tan²(θ_a/2) = sinh(s−b) sinh(s−c) / (sinh s sinh(s−a)),  s = (a+b+c)/2
//! (e.g. Ratcliffe, "Foundations of hyperbolic manifolds", §3.5), evaluated overflow-free as
//!   e^{a−b−c} E(s−b) E(s−c) / (E(s) E(s−a)),  E(x) = 1 − e^{−2x} = −expm1(−2x)
//! with s−a, s−b, s−c formed in Kahan's ordering (sides sorted x ≥ y ≥ z: z−(x−y), z+(x−y),
//! x+(y−z)), so needle-like and tiny triangles keep full relative accuracy, and any finite
//! lengths work. If the triangle inequality fails the angles are (π, 0, 0) with π opposite the
//! longest side (the continuous extension used for the Euclidean case, Bobenko, Pinkall,
//! Springborn 2015, §4) and valid = false.
//! Lengths must be positive and finite (not checked).
HyperbolicTriangleAngles hyperbolic_triangle_angles(double l0, double l1, double l2);

//! True iff l_i < l_j + l_k strictly for every corner (the hyperbolic triangle inequality is
//! the Euclidean one for the lengths); false for non-positive or non-finite lengths.
bool hyperbolic_triangle_inequality(double l0, double l1, double l2);

//! Area π − (θ_0 + θ_1 + θ_2) (Gauss–Bonnet for curvature −1); 0 for an invalid triangle.
double hyperbolic_triangle_area(const HyperbolicTriangleAngles& angles);

//! Area from the side lengths alone by L'Huilier's formula in H²,
//!   tan(A/4) = sqrt(tanh(s/2) tanh((s−a)/2) tanh((s−b)/2) tanh((s−c)/2)),
//! with s − a etc. in Kahan's ordering; 0 if the triangle inequality fails. Independent of the
//! angles, so it cross-checks Gauss–Bonnet (π − Σθ) and the flows' curvatures.
double hyperbolic_triangle_area_from_lengths(double l0, double l1, double l2);

//! d[k][m] = ∂θ_k/∂l_m for a valid triangle (all 0 if invalid). Differentiating the cosine law
//! (the hyperbolic case of the lemma in Chow, Luo, "Combinatorial Ricci flows on surfaces", 2003, §2;
//! checked against finite differences in tests/hyperbolic_triangle_test.cpp):
//!   ∂θ_i/∂l_i = sinh l_i / A,   ∂θ_i/∂l_j = −cos θ_k · sinh l_i / A   ({i, j, k} = {0, 1, 2})
//! with A = sinh l_j sinh l_k sin θ_i, which is the same for every i by the sine law
//! sin θ_i / sinh l_i = const. A is evaluated once as the mean of its three expressions.
struct HyperbolicAngleDerivatives {
  double d[3][3];
};
HyperbolicAngleDerivatives hyperbolic_angle_derivatives(double l0, double l1, double l2,
                                                        const HyperbolicTriangleAngles& angles);

//! The angle of the equilateral hyperbolic triangle with side l, from the closed form
//! cos θ = cosh l / (1 + cosh l) of the cosine law, in the stable form tan²(θ/2) = 1/(1 + 2 cosh l),
//! i.e. θ = 2 atan(1/sqrt(1 + 2 cosh l)). An independent reference for tests.
double equilateral_hyperbolic_angle(double l);

}  // namespace msp
