#pragma once
//! What the fitting driver (spline/spline_fit.h), the parameter correction, the tessellation and
//! the measurements need of a spline scheme, so that Powell–Sabin splines (spline/
//! powell_sabin.h), manifold triangular B-splines (spline/dms_space.h) and Loop limit surfaces
//! (spline/loop_space.h) share one pipeline: a new scheme implements this interface, the pipeline stays one.
//!
//! A space is a linear map from control points c_m ∈ ℝ³ to a surface over the faces of a domain
//! triangulation: s(f, β) = Σ_m N_m(f, β) c_m, β barycentric coordinates of face f. Derivatives
//! are taken with respect to the plane coordinates of uv_corners(f), an isometric copy of the
//! face's metric triangle (the flat metric for the atlas schemes, the mesh's own lengths for
//! Loop), so a step of the parameter correction has the same meaning in every scheme.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/core/triangle_mesh.h"

namespace msp {

//! Values and first derivatives of s at one point, derivatives with respect to the coordinates
//! of the frame the evaluation used (SplineSpace: uv_corners(face)).
struct SplinePoint {
  Vec3 position = Vec3::Zero();
  Vec3 du = Vec3::Zero(), dv = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  //!< du × dv normalised (zero if du × dv vanishes)
};

//! The basis functions that do not vanish at one point: N = value[m] for control point
//! control[m], with derivatives du[m], dv[m] (uv_corners frame). A control index may repeat
//! (its entries add up).
struct BasisRow {
  std::vector<int> control;
  std::vector<double> value, du, dv;
  void clear() {
    control.clear();
    value.clear();
    du.clear();
    dv.clear();
  }
  void add(int c, double n, double n_u, double n_v) {
    control.push_back(c);
    value.push_back(n);
    du.push_back(n_u);
    dv.push_back(n_v);
  }
  std::size_t size() const { return control.size(); }
};

//! One node of a face's thin-plate energy ∫_f (|s_uu|² + 2|s_uv|² + |s_vv|²) du dv ≈ Σ_nodes
//! weight · (…): s_uu = Σ_m uu[m] c_{control[m]}, likewise s_uv, s_vv; weight is an area in
//! uv_corners units (exact rule for piecewise quadratics, a quadrature rule otherwise: the
//! scheme says which).
struct FairingNode {
  std::vector<int> control;
  std::vector<double> uu, uv, vv;
  double weight = 0;
};

class SplineSpace {
 public:
  virtual ~SplineSpace() = default;
  virtual std::string scheme() const = 0;  //!< "powell-sabin", "dms", "loop"
  virtual int degree() const = 0;          //!< polynomial degree of the pieces (Loop: 4 on regular patches)
  //! The domain triangulation: faces, adjacency and (for the atlas schemes) the flat metric.
  virtual const IntrinsicTriangulation& triangulation() const = 0;
  int n_faces() const { return triangulation().n_faces(); }
  virtual bool in_domain(int face) const = 0;
  virtual int n_control_points() const = 0;
  //! Corners of a domain face in the frame the derivatives refer to.
  virtual std::array<Eigen::Vector2d, 3> uv_corners(int face) const = 0;
  //! The basis functions that do not vanish at a point of a domain face. \pre in_domain(face),
  //! barycentric ≥ 0 summing to 1.
  virtual void basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const = 0;
  //! The face's thin-plate nodes (empty for a face outside the domain).
  virtual std::vector<FairingNode> fairing_nodes(int face) const = 0;
  //! A start for the fit from the domain's 3D points (one per triangulation vertex): a surface
  //! near the domain mesh.
  virtual std::vector<Vec3> initial_controls(const std::vector<Vec3>& points) const = 0;
  //! s and its derivatives at a point (the default sums basis()).
  virtual SplinePoint evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const;
};

//! Gradients of the barycentric coordinates of a triangle w.r.t. the plane coordinates (rows ∇λ_a).
Eigen::Matrix<double, 3, 2> barycentric_gradients(const std::array<Eigen::Vector2d, 3>& corners);

//! Barycentric coordinates of p with respect to the triangle (a, b, c).
Eigen::Vector3d barycentric_in(const std::array<Eigen::Vector2d, 3>& triangle, const Eigen::Vector2d& p);

//! s at a point from a basis row (the normal from du × dv).
SplinePoint combine(const BasisRow& row, const std::vector<Vec3>& control);

}  // namespace msp
