#pragma once
//! Internal: the development of a hyperbolic metric chart to chart in double-double SL(2,R)
//! (atlas/hyperbolic/dd_sl2.h). Every face has its own frame: halfedge face_halfedge(f) from the
//! origin along the positive real axis, the face counterclockwise. The frame of a halfedge h
//! (tail(h) at the origin, h along the axis) in its face's frame is edge_in_face; crossing h from
//! face(h) into face(twin h) maps the new face's frame into the old one's by
//!   E_h T(ℓ_h) R(π) E_{twin h}⁻¹,
//! built from the two faces' own lengths and corner angles (entries ~cosh ℓ). Products of these
//! along a strip (loop holonomies) or a spanning tree (face placements of a fundamental domain)
//! never place a point in a global disk.
#include <string>
#include <vector>

#include "msp/atlas/hyperbolic/dd_sl2.h"
#include "msp/atlas/hyperbolic/hyperbolic_placement.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp::dd {

inline std::size_t idx(int i) { return static_cast<std::size_t>(i); }

//! Per halfedge h: the corner angle at tail(h) in its face, in double-double from the (double)
//! lengths, by the half-angle formula of hyperbolic trigonometry,
//! tan²(θ_k/2) = sinh(s−l_j) sinh(s−l_i) / (sinh s sinh(s−l_k)) (l_k the side opposite, s the
//! half perimeter; hyperbolic_triangle_angles is the double version).
inline std::vector<dd_real> corner_angles(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                      const std::string& who) {
  (void)hyperbolic_corner_angles(tri, edge_lengths, who);  // throws, naming the face, if one is invalid
  std::vector<dd_real> angle(idx(tri.n_halfedges()));
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto h = tri.face_halfedges(f);
    dd_real l[3], sm[3], sh[3];  // corner tail(h_k) is opposite side h_{k+1}
    for (int k = 0; k < 3; ++k) l[k] = edge_lengths[idx(tri.edge(h[(k + 1) % 3]))];
    const dd_real s = (l[0] + l[1] + l[2]) / 2.0, shs = sinh(s);
    for (int k = 0; k < 3; ++k) {
      sm[k] = s - l[k];
      sh[k] = sinh(sm[k]);
    }
    for (int k = 0; k < 3; ++k)
      angle[idx(h[k])] = 2.0 * atan(sqrt(sh[(k + 1) % 3] * sh[(k + 2) % 3] / (shs * sh[k])));
  }
  return angle;
}

//! Every halfedge's frame in its face (edge_in_face) and every edge's T(ℓ) R(π), computed once:
//! the transcendental functions of double-double are slow, the products are not.
class Frames {
 public:
  Frames(const IntrinsicTriangulation& tri, const std::vector<double>& lengths, const std::string& who)
      : tri_(&tri), frame_(idx(tri.n_halfedges())), flip_(idx(tri.n_edges())) {
    (void)hyperbolic_corner_angles(tri, lengths, who);  // throws, naming the face, if one is invalid
    for (int f = 0; f < tri.n_faces(); ++f) {
      const auto h = tri.face_halfedges(f);
      // τ_k = tan(θ_k/2) at corner tail(h_k), opposite side h_{k+1} (half-angle formula above);
      // R(π − θ) = [[sin θ/2, cos θ/2], [−cos θ/2, sin θ/2]] from τ without an angle.
      dd_real l[3], sh[3];
      for (int k = 0; k < 3; ++k) l[k] = lengths[idx(tri.edge(h[(k + 1) % 3]))];
      const dd_real s = (l[0] + l[1] + l[2]) / 2.0, shs = sinh(s);
      for (int k = 0; k < 3; ++k) sh[k] = sinh(s - l[k]);
      Sl2 turn[3];
      for (int k = 0; k < 3; ++k) {
        const dd_real tau = sqrt(sh[(k + 1) % 3] * sh[(k + 2) % 3] / (shs * sh[k]));
        const dd_real c = 1.0 / sqrt(1.0 + tau * tau);  // cos θ/2
        turn[k] = {tau * c, c, -c, tau * c};
      }
      Sl2 m;
      for (int k = 0; k < 3; ++k) {
        frame_[idx(h[k])] = m;
        m = m * translation(dd_real(lengths[idx(tri.edge(h[k]))])) * turn[(k + 1) % 3];
      }
    }
    const Sl2 half_turn{0.0, 1.0, -1.0, 0.0};  // R(π) exactly
    for (int e = 0; e < tri.n_edges(); ++e) flip_[idx(e)] = translation(dd_real(lengths[idx(e)])) * half_turn;
  }
  //! The frame of halfedge h (tail at the origin, h along the axis) in its face's frame.
  const Sl2& edge_in_face(int h) const { return frame_[idx(h)]; }
  //! The transition across interior halfedge h: face(twin h)'s frame in face(h)'s frame.
  Sl2 across(int h) const { return frame_[idx(h)] * flip_[idx(tri_->edge(h))] * inverse(frame_[idx(tri_->twin(h))]); }

 private:
  const IntrinsicTriangulation* tri_;
  std::vector<Sl2> frame_, flip_;
};

//! d(A·o, B·o) for the disk's origin o (i in the upper half plane): with C = B⁻¹A,
//! 2 cosh d = tr(CᵀC), so sinh(d/2) = ½ √((a − d)² + (b + c)²), which keeps small distances.
inline dd_real distance(const Sl2& A, const Sl2& B) {
  const Sl2 C = inverse(B) * A;
  const dd_real p = C.a - C.d, q = C.b + C.c;
  return 2.0 * asinh(sqrt(p * p + q * q) / 2.0);
}

}  // namespace msp::dd
