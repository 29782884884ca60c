#pragma once
//! Verification of an affine atlas, from the chart coordinates themselves:
//!   * transitions — for every overlap component of every chart pair, the map of the atlas's
//!     motion model fitted by least squares to the shared corners (chart a → chart b): the
//!     affine map for the rigid model, the homography (atlas/charts/homography_fit.h: normalised DLT
//!     and Levenberg–Marquardt on the geometric error) for the projective one; its residual
//!     (max misfit over the corners relative to the larger chart's diameter), the residual of
//!     the explicit transition matrix of the atlas, the residual of the best affine fit (equal
//!     to the fit residual for the rigid model; large for a genuinely projective transition),
//!     and, for the rigid model only, how far the fitted linear part is from orthogonal
//!     (max |AᵀA − I|: a flat metric gives rigid motions; reported as 0 for the projective
//!     model, where the linear part of a homography has no such meaning);
//!   * the cocycle condition φ_bc ∘ φ_ab = φ_ac on every face in three charts, with the fitted
//!     maps: max |φ_bc φ_ab p − φ_ac p| over the face's corners p, relative to chart a's diameter;
//!   * chart seams — every edge interior to a chart must get the same coordinates from both of
//!     its faces (the flat metric closes up around every vertex inside the chart);
//!   * the cover — every vertex off the singular star is an interior point of some chart (all
//!     of its star's edges interior to that chart), and every edge off the star is interior to
//!     some chart.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

struct AtlasVerificationOptions {
  double tolerance = 1e-9;  //!< ok requires every residual below this (dimensionless)
};

struct TransitionCheck {
  int transition = -1;
  int shared_points = 0;               //!< corner pairs fitted (3 per face)
  //! The least-squares fit (affine for the rigid model, homography for the projective one).
  //! Projective model with shared corners that do not determine a homography (fewer than 4 in
  //! general position, e.g. a one-face overlap): fit_determined is false and fitted is the
  //! atlas's own matrix, so only matrix_residual tests anything there.
  Eigen::Matrix3d fitted = Eigen::Matrix3d::Identity();
  bool fit_determined = true;
  double fit_residual = 0;             //!< of the least-squares fit
  double matrix_residual = 0;          //!< of ChartAtlas::transitions[t].matrix
  double affine_fit_residual = 0;      //!< of the least-squares affine fit (= fit_residual for rigid)
  double orthogonality_residual = 0;   //!< max |AᵀA − I| of the fitted linear part (rigid model; else 0)
  TransitionKind fitted_kind = TransitionKind::identity;
};

struct AtlasVerification {
  std::vector<TransitionCheck> transitions;  //!< one per ChartAtlas::transitions entry
  MotionModel model = MotionModel::rigid;     //!< the atlas's, which chose the fits
  double max_transition_residual = 0;        //!< max of fit and matrix residuals
  //! Max over transitions of the best affine fit's residual: ≤ the tolerance for the rigid
  //! model; for a projective atlas it measures how far from affine the transitions are.
  double max_affine_fit_residual = 0;
  int underdetermined_fits = 0;              //!< transitions with fit_determined false
  double max_orthogonality_residual = 0;     //!< rigid model only (0 for projective)
  double max_cocycle_residual = 0;
  int triple_overlap_faces = 0;  //!< faces in ≥ 3 charts (where the cocycle was tested)
  double max_chart_seam = 0;     //!< relative to the chart's diameter
  int uncovered_vertices = 0, uncovered_edges = 0;
  //! Where the arithmetic of the chart coordinates ends: every chart coordinate is a layout
  //! position (in the fundamental domain's one global frame) moved by a chart motion, so it
  //! carries an absolute error of about ε·(layout diameter); relative to the smallest chart that is
  //! precision_floor = ε · layout diameter / smallest chart diameter, ε = 2.2e-16 for a double
  //! atlas and 2^-104 for an extended one (ChartAtlas::extended: coordinates, motions and the
  //! fits here in double-double). Residuals near or above the tolerance with a floor above
  //! ~1e-11 are the limit of the arithmetic on this metric's dynamic range; with a floor far
  //! below they are the layout's (the metric's closure error after the polish).
  double precision_floor = 0;
  //! "translation", "rigid", "affine" or "projective": the largest kind among the fitted maps.
  std::string transition_group;
  bool ok = false;
  std::string message;  //!< first failure when !ok
  double seconds = 0;
};

//! Verify the atlas as described in the file comment, with the fits of atlas.model (the name is
//! historical: it verifies the projective model as well).
//! \throw InvalidInput if the atlas does not belong to tri.
AtlasVerification verify_chart_atlas(const IntrinsicTriangulation& tri, const ChartAtlas& atlas,
                                      const AtlasVerificationOptions& options = {});

//! The affine map (homogeneous) minimising Σ |A p_i + b − q_i|²; needs 3 points not on a line
//! (else the minimum-norm solution of the least-squares problem).
Eigen::Matrix3d fit_affine_map(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q);

}  // namespace msp
