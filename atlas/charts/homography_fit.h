#pragma once
//! Least-squares fit of a plane homography (projective map) to point correspondences p_i → q_i:
//! the normalised direct linear transform (Hartley, "In defense of the eight-point algorithm",
//! 1997; Hartley & Zisserman, "Multiple View Geometry", 2nd ed., Alg. 4.2: translate each point
//! set to its centroid and scale it to mean distance √2, solve A h = 0 by SVD, undo the
//! normalisation), followed by Levenberg–Marquardt iterations on the geometric (transfer) error
//! Σ |H(p_i) − q_i|² (Hartley & Zisserman §4.2.2, Alg. 4.3 with the one-image error). Used to
//! verify the projective (Klein-model) atlas from its chart coordinates alone.
//!
//! Not guaranteed: the global minimum of the geometric error for very noisy data (the DLT start
//! is an algebraic, not geometric, estimate); points that H maps to or across the line at
//! infinity are not detected.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace msp {

struct HomographyFitOptions {
  //! Most Levenberg–Marquardt iterations after the DLT (0: the normalised DLT only).
  int max_iterations = 20;
  //! Stop when an accepted step lowers the squared geometric error by less than this fraction.
  double relative_tolerance = 1e-14;
  //! The input is degenerate (no unique homography: fewer than 4 points in general position,
  //! e.g. all collinear) when the second smallest singular value of the normalised DLT system
  //! is below this times its largest (dimensionless).
  double degeneracy_tolerance = 1e-9;
  bool is_valid(std::string* why = nullptr) const;
};

struct HomographyFit {
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  //!< p → q, scaled to determinant 1
  double dlt_rms_error = 0;  //!< rms |H(p_i) − q_i| of the DLT estimate (units of q)
  double rms_error = 0;      //!< rms |H(p_i) − q_i| of the returned matrix (units of q)
  double max_error = 0;      //!< max |H(p_i) − q_i| of the returned matrix (units of q)
  //! σ₁ / σ₈ of the normalised DLT system: how well the points determine H (≥ 1; large = poor).
  double condition = 0;
  int iterations = 0;   //!< Levenberg–Marquardt iterations run (accepted or not)
  bool ok = false;      //!< stopped by relative_tolerance (or an exact fit), not by max_iterations
  std::string message;  //!< why it stopped, in words
};

//! The homography minimising Σ |H(p_i) − q_i|² (see the file comment).
//! \throw InvalidInput if the lists differ in size, hold fewer than 4 points or a non-finite
//! coordinate, the points are degenerate (see HomographyFitOptions::degeneracy_tolerance), or
//! the options are invalid.
HomographyFit fit_homography(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q,
                             const HomographyFitOptions& options = {});

}  // namespace msp
