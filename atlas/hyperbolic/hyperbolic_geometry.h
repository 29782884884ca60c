#pragma once
//! Exact primitives of the hyperbolic plane H² (curvature −1) in three models and its
//! orientation-preserving isometry group in three matrix forms.
//!
//! Models. The master representation is the hyperboloid H = {(x, y, t) : x² + y² − t² = −1, t > 0}
//! (Eigen::Vector3d): unlike the disks it does not saturate near the circle at infinity, and a
//! point stored in it carries an error of ε e^r at distance r from the origin, the same as the
//! Poincaré disk but without running out of digits in 1 − |z| (which underflows at r ≈ 37).
//!  - Poincaré disk: z = (x + i y)/(1 + t);  back: (2z, 1 + |z|²)/(1 − |z|²).
//!  - Klein disk:    k = (x, y)/t;           back: (k, 1)/sqrt(1 − |k|²).
//! The Klein point is the central projection of the hyperboloid point, so (x, y, t) are its
//! homogeneous coordinates and a Lorentz matrix acts on the Klein disk as a homography
//! (Jin, Luo, Gu, "Computing surface hyperbolic structure and real projective structure",
//! SPM 2006, §2: β(z) = 2z/(1 + |z|²) from Poincaré to Klein).
//!
//! Isometries (orientation preserving).
//!  - SU(1,1): M = [[a, b], [b̄, ā]], |a|² − |b|² = 1, acting z ↦ (a z + b)/(b̄ z + ā) on the
//!    Poincaré disk; M and −M are the same map.
//!  - SO⁺(2,1) ("Lorentz matrices"): 3×3 Λ with Λᵀ η Λ = η, η = diag(1, 1, −1), Λ_tt > 0,
//!    det Λ = 1, acting linearly on the hyperboloid. One-to-one with the isometries (no ±), they
//!    compose like the homogeneous 3×3 rigid motions of the flat atlas, so msp uses them as the
//!    group elements. Λ(M) is M H M* read in the Hermitian form H = [[t, x+iy], [x−iy, t]] of a
//!    hyperboloid point (det H = 1): tr Λ = 4 (Re a)² − 1 = (tr M)² − 1.
//!  - SL(2,R) on the upper half plane by the Cayley map w ↦ z = (w − i)/(w + i): A = C⁻¹ M C,
//!    C = [[1, −i], [1, i]]; tr A = tr M = 2 Re a (Jin, Zeng, Luo, Gu, "Computing Teichmüller
//!    shape space", TVCG 2009, §4.2.3 and their formula (1)).
#include <Eigen/Core>
#include <complex>
#include <vector>

namespace msp {

using Vector3ld = Eigen::Matrix<long double, 3, 1>;

//! ⟨p, q⟩ = p_x q_x + p_y q_y − p_t q_t (Minkowski product; −1 for a hyperboloid point with itself).
double minkowski_dot(const Eigen::Vector3d& p, const Eigen::Vector3d& q);

//! The hyperboloid point with the given (x, y): t = sqrt(1 + x² + y²). Puts any (x, y, ·) back on H.
Eigen::Vector3d hyperboloid_point(double x, double y);
Vector3ld hyperboloid_point(long double x, long double y);

//! Poincaré disk point (x + i y)/(1 + t) as (Re z, Im z). \pre p on H.
Eigen::Vector2d hyperboloid_to_poincare(const Eigen::Vector3d& p);
//! Inverse of hyperboloid_to_poincare; 1 − |z|² is formed as (1 − |z|)(1 + |z|).
//! \pre |z| < 1 (not checked: a point on or outside the circle gives non-finite values).
Eigen::Vector3d poincare_to_hyperboloid(const Eigen::Vector2d& z);
//! Klein disk point (x, y)/t. \pre p on H.
Eigen::Vector2d hyperboloid_to_klein(const Eigen::Vector3d& p);
//! Inverse of hyperboloid_to_klein. \pre |k| < 1 (not checked).
Eigen::Vector3d klein_to_hyperboloid(const Eigen::Vector2d& k);
//! 1 − |z|² of the Poincaré point of p, exactly 2/(1 + t) (no cancellation near the circle).
double poincare_one_minus_r2(const Eigen::Vector3d& p);

//! Hyperbolic distance of two hyperboloid points: d = 2 asinh(|p − q|_M / 2) with
//! |v|²_M = ⟨v, v⟩ = v_x² + v_y² − v_t², and |p − q|²_M = 4 sinh²(d/2) ≥ 0 (a chord is spacelike). The chord's Minkowski
//! norm is evaluated without cancellation from w = q_xy − p_xy, s = q_xy + p_xy and the
//! hyperboloid equation: |p − q|²_M (2 + 2(p_t q_t + p_xy·q_xy)) = 4|w|² + (w × s)²; for far
//! apart points on opposite sides (p_xy·q_xy ≤ 0 and cosh d ≥ 2) d = acosh(p_t q_t − p_xy·q_xy),
//! whose terms then add. So the result has the relative accuracy of w, i.e. of the stored points
//! (ε e^r, r the distance from the origin), where acosh(−⟨p, q⟩) would lose ε e^{2r}/d².
//! \pre p, q on H (t = sqrt(1 + x² + y²) to rounding: the formula uses the equation).
double hyperbolic_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q);
//! The same in long double (used where placements are chained).
long double hyperbolic_distance_ld(const Vector3ld& p, const Vector3ld& q);

//! An element [[a, b], [conj b, conj a]] of SU(1,1) (|a|² − |b|² = 1, not enforced).
struct Su11 {
  std::complex<double> a{1.0, 0.0}, b{0.0, 0.0};
};
//! z ↦ (a z + b)/(b̄ z + ā).
std::complex<double> apply(const Su11& m, std::complex<double> z);
Su11 compose(const Su11& m, const Su11& n);  //!< m ∘ n, i.e. the matrix product m n
Su11 inverse(const Su11& m);                 //!< [[ā, −b], [−b̄, a]]
//! The Lorentz matrix acting on the hyperboloid like m on the disk:
//!   [ Re(a²+b²)  −Im(a²−b²)  2 Re(ab) ]
//!   [ Im(a²+b²)   Re(a²−b²)  2 Im(ab) ]
//!   [ 2 Re(a b̄)  −2 Im(a b̄)  |a|²+|b|² ]
Eigen::Matrix3d lorentz_matrix(const Su11& m);
//! The SU(1,1) element of a Lorentz matrix, up to the sign ±: the one with Re a ≥ 0 (|a| from
//! Λ_tt = 2|a|² − 1, arg a from a² = (Λ_xx + Λ_yy + i(Λ_yx − Λ_xy))/2, b = (Λ_xt + iΛ_yt)/(2a)).
//! \pre L in SO⁺(2,1) (not checked).
Su11 su11_from_lorentz(const Eigen::Matrix3d& L);
//! Cayley conjugate C⁻¹ M C: [[Re a + Re b, Im a − Im b], [−Im a − Im b, Re a − Re b]].
Eigen::Matrix2d sl2r_from_su11(const Su11& m);
Su11 su11_from_sl2r(const Eigen::Matrix2d& A);  //!< inverse of sl2r_from_su11
//! w ↦ (A00 w + A01)/(A10 w + A11) on the upper half plane.
std::complex<double> apply(const Eigen::Matrix2d& A, std::complex<double> w);

//! [[d, −b], [−c, a]]: the inverse of a 2×2 matrix of determinant 1 (SL(2,R); exact).
template <class T>
Eigen::Matrix<T, 2, 2> inverse_sl2(const Eigen::Matrix<T, 2, 2>& m) {
  Eigen::Matrix<T, 2, 2> r;
  r << m(1, 1), -m(0, 1), -m(1, 0), m(0, 0);
  return r;
}

//! Λ⁻¹ = η Λᵀ η (exact for a Lorentz matrix).
Eigen::Matrix3d lorentz_inverse(const Eigen::Matrix3d& L);
//! max |(Lᵀ η L − η)_ij|: how far L is from O(2,1).
double lorentz_defect(const Eigen::Matrix3d& L);

//! The two-point alignment of §4.2.3 of Jin et al. 2009, as a Lorentz matrix: the
//! orientation-preserving isometry Λ with Λ a = a2 that turns the
//! direction of b at a into the direction of b2 at a2. With τ_p(z) = (z − p)/(1 − p̄ z) (p to the
//! origin) and θ = arg τ_a(b), θ2 = arg τ_a2(b2): Λ = τ_a2⁻¹ ∘ e^{i(θ2 − θ)} ∘ τ_a, evaluated in
//! the Poincaré disk with 1 − |p|² taken exactly from the hyperboloid (poincare_one_minus_r2),
//! so that the directions carry only the ε e^r of the points. Exact on a and b (Λ b = b2) when
//! d(a, b) = d(a2, b2); otherwise Λ b lies on the geodesic ray from a2 through b2.
//! \pre a ≠ b and a2 ≠ b2 (else the direction is arbitrary: θ = 0 is used).
Eigen::Matrix3d isometry_from_two_points(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& a2, const Eigen::Vector3d& b2);
//! The same as an SU(1,1) element (the one isometry_from_two_points converts).
Su11 su11_from_two_points(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& a2,
                          const Eigen::Vector3d& b2);

//! Translation length of a hyperbolic element (the length of its closed geodesic) from the
//! trace of its SU(1,1)/SL(2,R) matrix, l = 2 acosh(|tr|/2) (Jin, Zeng, Luo, Gu 2009, §3.3:
//! |tr φ_γ| = 2 cosh(l_γ/2)), evaluated as 2 log1p(δ + sqrt(δ(2 + δ))), δ = |tr|/2 − 1, which
//! keeps full relative precision near |tr| = 2. 0 for |tr| ≤ 2 (elliptic or parabolic) or NaN.
double translation_length_from_trace(double trace);

//! The chain fitter of a Klein-disk layout (ChartAtlasOptions::chain_motion_fitter with MotionModel::projective): the hyperbolic
//! isometry (a Lorentz matrix, atlas/hyperbolic/hyperbolic_geometry.h, acting on the Klein disk as a
//! homography) through two point pairs, isometry_from_two_points(a, b, a2, b2) with a =
//! from.front() and b the point of `from` hyperbolically farthest from it (the chain's other
//! end for an open chain; well defined also for a chain that closes up), a2, b2 their images.
//! It carries a → a2 exactly and b onto the geodesic ray a2 → b2; the other pairs are not used.
//! \throw InvalidInput if the lists differ in size or are empty, a point is not inside the unit
//! disk, or all points of from coincide.
Eigen::Matrix3d fit_klein_isometry(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to);

}  // namespace msp
