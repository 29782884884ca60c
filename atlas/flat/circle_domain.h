#pragma once
//! Circle domains: a genus-0 surface with b ≥ 2 boundary loops is conformal to
//! the unit disk minus b − 1 disjoint disks, unique up to the Möbius automorphisms of the disk
//! (Koebe). Under the uniform flat metric every boundary loop is a circle, and "the centers and the
//! radii of these circles are conformal invariants" (Jin, Kim, Luo, Lee, Gu, "Conformal surface
//! parameterization using Euclidean Ricci flow", §5.2) once that freedom is taken out. This file
//! holds the two planar steps: fitting a circle to a laid-out boundary loop, and the normalisation
//!   1. the similarity z ↦ (z − c₀)/r₀ that makes the outer circle the unit circle;
//!   2. (b ≥ 2) a disk automorphism z ↦ e^{iθ}(z − a)/(1 − ā z) making the first inner circle
//!      concentric: rotate its centre onto the positive real axis, then choose a real so that the
//!      images of the circle's two real-axis points are symmetric about 0 (a quadratic in a);
//!   3. (b ≥ 3) the rotation that puts the second inner centre on the positive real axis.
//! Points of the plane are complex numbers x + iy throughout.
#include <complex>
#include <string>
#include <vector>

namespace msp {

struct Circle {
  std::complex<double> center;
  double radius = 0;
};

struct CircleFit {
  Circle circle;
  double max_residual = 0;  //!< max_i | |p_i − c| − r |, in the points' units
  double rms_residual = 0;  //!< sqrt(mean of the squared residuals above)
  int iterations = 0;       //!< Gauss–Newton iterations done after the algebraic start
  bool ok = false;          //!< the Gauss–Newton step fell below 1e-15 of the radius
  std::string message;      //!< why not, when !ok (the circle is still the last iterate)
};

//! Least-squares circle through points: the algebraic fit of Kåsa (1976), which minimises
//! Σ (|p_i|² + D x_i + E y_i + F)² (a linear problem, on centred and scaled coordinates), refined
//! by Gauss–Newton on the geometric residuals |p_i − c| − r until the step is below 1e-15 of the
//! radius or max_iterations is reached. Not guaranteed: the global geometric optimum (the Kåsa
//! start is close to it for points spread around a whole circle, which is the use here).
//! \throw InvalidInput if there are fewer than 3 points or they are (numerically) collinear.
CircleFit fit_circle(const std::vector<std::complex<double>>& points, int max_iterations = 20);

//! z ↦ e^{iθ} (z − a) / (1 − ā z), an automorphism of the unit disk when |a| < 1.
struct DiskAutomorphism {
  std::complex<double> a = 0;
  double theta = 0;  //!< radians
  std::complex<double> operator()(std::complex<double> z) const;
};

//! The image of a circle under a disk automorphism, exactly (not by refitting): the line through
//! the centre and the pole 1/ā is orthogonal to the circle and is mapped to a line through the
//! image's centre, so the images of its two crossings with the circle are antipodal on the image.
//! \pre the circle does not pass through the pole (true for circles inside the unit disk).
Circle map_circle(const DiskAutomorphism& f, const Circle& circle);

struct NormalizedCircleDomain {
  std::vector<Circle> circles;        //!< the input order: outer first (now the unit circle), then inner
  std::complex<double> outer_center;  //!< step 1: z ↦ (z − outer_center) / outer_radius
  double outer_radius = 1;
  DiskAutomorphism automorphism;  //!< steps 2 and 3 (identity when b = 1)
};

//! Normalise a circle domain as in the header comment. The first inner circle (circles[1]) is made
//! concentric, the second (circles[2]) gets its centre on the positive real axis; the order of the
//! inner circles is the caller's and changes the result.
//! \param circles outer circle first, then the inner ones, each strictly inside the outer circle.
//! \throw InvalidInput if circles is empty, a radius is not positive and finite, or an inner
//!        circle is not strictly inside the outer one.
NormalizedCircleDomain normalize_circle_domain(const std::vector<Circle>& circles);

}  // namespace msp
