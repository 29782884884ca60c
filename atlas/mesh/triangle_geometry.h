#pragma once
//! Angles of one Euclidean triangle given by its Penner coordinates λ = 2 log ℓ.

namespace msp {

//! Corner angles and their cotangents; index k is the corner opposite side k.
struct TriangleAngles {
  double angle[3];  //!< radians, sum π up to rounding
  double cot[3];    //!< cot angle[k]; 0 where the triangle is degenerate
  bool valid;       //!< false if the triangle inequality fails (or holds with equality)
};

//! Angles from the log-lengths λ_k = 2 log ℓ_k of the sides opposite corner k.
//! Scale-free (lengths are normalised by the longest side first), so any finite λ works.
//! Uses Kahan's ordering of the half-angle formula ("Miscalculating area and angles of a
//! needle-like triangle", 2014): sides sorted x ≥ y ≥ z and the factors
//! x+(y+z), z−(x−y), z+(x−y), x+(y−z) = 2s, 2(s−x), 2(s−y), 2(s−z), then
//! tan(α_y / 2) = sqrt((s−x)(s−z) / (s (s−y))) for the two smaller angles, α_x = π − α_y − α_z.
//! If the triangle inequality fails the angles are (π, 0, 0), π at the longest side: the
//! continuous extension of Bobenko, Pinkall, Springborn 2015, §4; cotangents are then 0.
TriangleAngles triangle_angles(double lambda0, double lambda1, double lambda2);

//! cos of the angle opposite side a, in a triangle with sides a, b, c given by λ = 2 log ℓ:
//! (b² + c² − a²) / (2bc). Defined for any positive lengths, valid triangle or not; this is
//! the quantity of the Delaunay test in Penner coordinates (Gillespie, Springborn, Crane 2021).
double cos_opposite(double lambda_a, double lambda_b, double lambda_c);

//! log(e^a + e^b) without overflow.
double log_sum_exp(double a, double b);

}  // namespace msp
