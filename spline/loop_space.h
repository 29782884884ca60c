#pragma once
//! The Loop subdivision limit surface on the domain mesh: msp's baseline against its
//! atlas splines — "a Loop subdivision limit surface on the same domain mesh, its control
//! vertices fitted to the scan by least squares through OpenSubdiv's limit stencils".
//!
//! Scheme. Loop subdivision (Loop, "Smooth subdivision surfaces based on triangles", MSc
//! thesis, Utah 1987) as OpenSubdiv 3.5 implements it (Sdc::SCHEME_LOOP), no creases, with
//! boundary interpolation VTX_BOUNDARY_EDGE_ONLY: boundary edges are infinitely sharp, so the
//! limit surface ends on the cubic B-spline curve of the boundary polygon; boundary vertices,
//! corners included, keep the smooth boundary rule (no corner is pinned). The control vertices
//! are the domain mesh's vertices: control index = vertex index.
//!
//! Evaluation (OpenSubdiv's "Far" patch API, see its documentation "Far Overview / Patch Table"
//! and far/tutorials/far_tutorial_5, 6): the topology refiner is refined adaptively once, up to
//! LoopOptions::isolation_level, around every extraordinary vertex (valence ≠ 6 inside, ≠ 4 on
//! the boundary); the patch table then holds quartic box-spline patches (Stam, "Evaluation of
//! Loop subdivision surfaces", SIGGRAPH 1998 course notes: exact on regular patches) at every
//! level and Gregory triangle end caps (Loop, Schaefer, Ni, Castaño 2009 style; OpenSubdiv's
//! recommended default) in the 2^-level neighbourhoods of the extraordinary vertices that are
//! left. So the surface is the exact Loop limit away from those tiny neighbourhoods and
//! OpenSubdiv's Gregory approximation inside them; it interpolates the exact limit position at
//! every vertex (the end caps use the limit masks there). Every patch's points (refined
//! vertices and end-cap local points) are expanded once, in the constructor, into weights of
//! the base control vertices (StencilTableFactoryReal<double> with intermediate levels plus
//! AppendLocalPointStencilTable, factorised): a basis row is the patch's basis weights
//! (PatchTable::EvaluateBasis) times that dense matrix. The constructor does all the work;
//! every query is const and thread-safe.
//!
//! Parameters. OpenSubdiv's ptex face of Loop triangle f is f itself, with (s, t) the
//! coordinates in which corner 0 = (0,0), corner 1 = (1,0), corner 2 = (0,1): s = β₁, t = β₂ for
//! barycentric β of triangles[f] (checked in tests/loop_space_test.cpp against the vertex limit
//! positions). Derivatives are converted by the chain rule to the frame of uv_corners(f): the
//! face's own triangle from its 3D edge lengths, corner 0 at the origin, corner 1 on +x, corner
//! 2 above. triangulation() is IntrinsicTriangulation::from_mesh(domain), whose face f is
//! triangles[f] with face_halfedges(f)[c] starting at triangles[f][c] (from_mesh keeps the
//! corner order), so face and corner numbers agree everywhere.
#include <memory>
#include <string>
#include <vector>

#include "msp/spline/spline_space.h"

namespace msp {

struct LoopOptions {
  //! Adaptive isolation level of the extraordinary vertices (OpenSubdiv allows 1..10). At level
  //! L the Gregory end caps cover triangles of parameter size 2^-L at each extraordinary
  //! vertex; each level adds about 3·valence box-spline patches per extraordinary vertex.
  //! (PatchTableFactory's own default is 10.) 4 keeps the approximated part to 1/16 of an edge
  //! at a moderate cost (the patch count grows with each level; the time per point hardly
  //! changes).
  int isolation_level = 4;
  //! Thin-plate quadrature of fairing_nodes(): each face is split into n² congruent
  //! subtriangles (edges in n parts) and each subtriangle contributes its centroid with its
  //! area as weight (the centroid rule, exact for piecewise linear integrands).
  int fairing_subdivisions = 3;
  bool is_valid(std::string* why = nullptr) const;
};

class LoopSpace final : public SplineSpace {
 public:
  //! \throw InvalidInput naming the element if the options are invalid or the mesh is not an
  //!        oriented manifold triangle mesh (a face repeating a vertex, an edge of more than two
  //!        faces or inconsistent orientation, a non-manifold or unreferenced vertex, a
  //!        zero-length edge: see IntrinsicTriangulation::from_mesh), or if OpenSubdiv refuses
  //!        the topology.
  explicit LoopSpace(const TriangleMesh& domain, const LoopOptions& options = {});
  ~LoopSpace() override;
  LoopSpace(const LoopSpace&) = delete;
  LoopSpace& operator=(const LoopSpace&) = delete;
  LoopSpace(LoopSpace&&) noexcept;
  LoopSpace& operator=(LoopSpace&&) noexcept;

  std::string scheme() const override { return "loop"; }
  int degree() const override { return 4; }  //!< quartic box spline on regular patches
  const IntrinsicTriangulation& triangulation() const override;
  bool in_domain(int) const override { return true; }
  int n_control_points() const override;  //!< = number of domain vertices
  //! Corner 0 at the origin, corner 1 on +x, corner 2 above, from the face's 3D edge lengths.
  std::array<Eigen::Vector2d, 3> uv_corners(int face) const override;
  //! Limit-surface weights of the control vertices at a point (up to the 12 of a regular patch;
  //! more near extraordinary vertices), derivatives in the uv_corners frame.
  void basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const override;
  //! fairing_subdivisions² centroid nodes, weights = subtriangle areas (uv units): a quadrature
  //! rule for the thin-plate energy, not exact (the pieces are quartic).
  std::vector<FairingNode> fairing_nodes(int face) const override;
  //! The points themselves (control vertex v = points[v]): the limit surface of the domain
  //! mesh, a smoothed copy of it that lies close to it. \pre one point per vertex.
  std::vector<Vec3> initial_controls(const std::vector<Vec3>& points) const override;
  SplinePoint evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const override;

  //! Basis with second derivatives (uv_corners frame): uu, uv, vv parallel to row.control.
  void basis_second(int face, const Eigen::Vector3d& barycentric, BasisRow& row, std::vector<double>& uu,
                    std::vector<double>& uv, std::vector<double>& vv) const;

  //! Exact limit positions of the control vertices (OpenSubdiv's Far::PrimvarRefiner::Limit on
  //! the unrefined mesh: the Loop limit masks, independent of the patch table).
  //! \pre control.size() == n_control_points()
  std::vector<Vec3> limit_points(const std::vector<Vec3>& control) const;

  //! Number of patches in the patch table (regular box splines plus end caps), for reports.
  int n_patches() const;
  const LoopOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace msp
