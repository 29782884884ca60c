#pragma once
//! Least-squares fitting of a spline (any SplineSpace: Powell–Sabin, DMS, Loop) to scan points
//! with Ceres or the split solver (one driver for every scheme).
//!
//! Unknowns: the control points (for Ceres one parameter block of three numbers each).
//! Energy, dimensionless (diag = the scan's bounding-box diagonal):
//!   E = (1/N) Σ_k ρ_k² / diag²  +  λ Σ_t w_t Σ_{mini μ ⊂ t} ∫_μ (|s_uu|² + 2|s_uv|² + |s_vv|²) du dv,
//! with ρ_k the data residual of sample k and the thin-plate energy integrated by the space's
//! fairing nodes (SplineSpace::fairing_nodes: exact for Powell–Sabin, whose second derivatives
//! are constant on a mini-triangle; a quadrature rule for DMS and Loop). The paper (Gu et al. 2008, Eq. 16) states its fairing as a constraint; msp
//! uses this energy form, which Ceres minimises together with the data term. w_t = A_chart(t) /
//! A_3D(t) converts chart area to the domain mesh's area, so the term measures bending in the
//! scan's own units (∫|D²s|² dA is scale invariant) and λ is scale free: the same λ means the
//! same trade-off on a tiny or a huge model and near or far from the cone, where the flat
//! metric's scale varies by orders of magnitude.
//!
//! Data residual: the point distance s(u_k) − p_k (three components), or the squared-distance
//! form of Wang, Pottmann, Liu, "Fitting B-spline curves to point clouds by curvature-based
//! squared distance minimization", ACM TOG 25 (2006): (Δ·n)² + α |Δ − (Δ·n) n|², n the scan
//! normal. With fixed parameters u_k both are linear in the control points: each round is solved
//! exactly by Ceres's sparse normal Cholesky (one Levenberg–Marquardt step with a huge trust
//! region) or by spline/split_least_squares.h (FitSolver); between rounds
//! spline/parameter_correction.h moves every u_k to its foot point on the current spline and the
//! fit is repeated.
#include <functional>
#include <string>
#include <vector>

#include "msp/spline/parameter_correction.h"
#include "msp/spline/spline_space.h"

namespace msp {

enum class FitDistance {
  point,    //!< |s(u) − p|²
  tangent,  //!< Wang–Pottmann–Liu: (Δ·n)² + α |Δ_tan|²
};

//! How each round's linear least squares is solved.
enum class FitSolver {
  automatic,  //!< split for DMS, Ceres for the others
  ceres,      //!< Ceres, sparse normal Cholesky on 3-vectors (the coupled 3n × 3n system)
  //! spline/split_least_squares.h: the n × n part that acts on x, y, z alike factored once by
  //! CHOLMOD, conjugate gradients for the tangent form's coupling. DMS couples whole vertex stars
  //! (graded fairing), where it is several times faster than Ceres.
  split,
};

struct SplineFitOptions {
  //! λ (dimensionless, see above). Thin-plate energy in conformal chart coordinates also
  //! charges the variation of the conformal factor (large on real shapes), so λ biases a fit
  //! quickly above the default; without it the normal equations can be singular where a vertex
  //! has no data (Ceres then damps; the split solver reports it: ok = false).
  double fairing = 1e-12;
  //! The tangent form converges in fewer rounds than the point distance.
  FitDistance distance = FitDistance::tangent;
  double tangent_weight = 0.1;  //!< α of the tangent form
  int rounds = 5;               //!< fits; a parameter correction between consecutive ones
  FitSolver solver = FitSolver::automatic;
  //! μ of a ridge term μ (1/M) Σ_m |c_m − c⁰_m|² / diag² toward the initial controls (the form of
  //! the paper's own fairing objective, Gu et al. 2008, Eq. 16), M the number of control points.
  //! 0 for Powell–Sabin; the DMS scheme needs it where its basis is not a partition of unity
  //! (next to the hole and open boundaries), where the least squares otherwise grows controls to
  //! 1000 diagonals (README, "Schemes").
  double control_ridge = 0;
  ParameterCorrectionOptions correction;
  //! Ceres's, and the slices of the data blocks' assembly, the error evaluation and the parameter
  //! correction (which takes this, not correction.threads).
  int threads = 2;
  //! Called after each round (round number from 0, rms, max relative errors); may be empty.
  std::function<void(int, double, double)> on_round;
  bool is_valid(std::string* why = nullptr) const;
};

struct FitRound {
  double rms_error = 0, max_error = 0;  //!< |s(u_k) − p_k| / diag over the samples, after the fit
  double data_energy = 0, fairing_energy = 0;  //!< the two terms of E at the solution (data: point distance)
  double energy = 0;  //!< E as minimised (the data term in the chosen distance, with the ridge)
  std::string solver_report;                   //!< Ceres's brief report, or the split solver's line
  ParameterCorrectionReport correction;        //!< the correction that followed (none after the last)
  double fit_seconds = 0, correction_seconds = 0;
};

struct SplineFitResult {
  std::vector<Vec3> control;          //!< the fitted control points
  std::vector<SplineSample> samples;  //!< with their final (corrected) parameters
  std::vector<FitRound> rounds;
  double rms_error = 0, max_error = 0;  //!< of the final spline over the samples, relative to diag
  bool ok = false;                      //!< every solve ended in convergence
  std::string solver;                   //!< the solver that ran: "ceres" or "split"
  std::string message;
};

//! Area of each triangulation face in 3D (the straight triangle on its vertices' points), for w_t.
std::vector<double> face_areas_3d(const IntrinsicTriangulation& tri, const std::vector<Vec3>& points);

//! The data rows are grouped by the set of control points they involve (for Powell–Sabin: one
//! group per face) and each group is compressed by a Householder QR, exact, so a dense scan
//! costs Ceres one residual block per group rather than one per point.
//! \param initial_control one start value per control point (the fit is linear; it matters only
//!        for the reported energies of round 0's start)
//! \param samples scan points with parameters in domain faces (face −1 or outside the domain:
//!        ignored)
//! \param face_area_3d per triangulation face (face_areas_3d); faces of zero area take the
//!        mean chart-to-3D ratio
//! \param diag the length the errors are relative to (the scan's bounding-box diagonal)
//! \throw InvalidInput on size mismatches or bad options. A solve that fails outright (Ceres's
//! FAILURE, a singular split system) leaves the control points of the round before and ok = false.
SplineFitResult fit_spline(const SplineSpace& space, const std::vector<Vec3>& initial_control,
                           std::vector<SplineSample> samples, const std::vector<double>& face_area_3d, double diag,
                           const SplineFitOptions& options = {});

}  // namespace msp
