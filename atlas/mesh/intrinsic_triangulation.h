#pragma once
//! An intrinsic triangulation: halfedge connectivity of an oriented 2-manifold Δ-complex plus
//! an edge-length metric in Penner coordinates. After intrinsic edge flips an edge may be a
//! loop and two vertices may share several edges, so connectivity is by halfedges only.
//!
//! Metric: each edge e stores a base log-length λ⁰_e = 2 log ℓ⁰_e; each vertex stores a
//! conformal factor u_i (default 0). The current metric is the vertex scaling
//!   λ_e = λ⁰_e + u_i + u_j,  ℓ_e = ℓ⁰_e exp((u_i + u_j)/2)
//! (Luo 2004; Springborn, Schröder, Pinkall 2008, Eq. (2)). Ptolemy flips update λ⁰ so that this
//! relation keeps holding on the flipped triangulation (Gillespie, Springborn, Crane 2021, §2.4).
#include "msp/core/errors.h"
#include "msp/core/tolerances.h"
#include "msp/core/triangle_mesh.h"

#include <cstddef>
#include <array>
#include <string>
#include <vector>

namespace msp {

//! How an intrinsic flip chooses the length of the new diagonal.
enum class FlipKind {
  ptolemy,    //!< ℓ_kl = (ℓ_ik ℓ_jl + ℓ_il ℓ_jk)/ℓ_ij: keeps the discrete conformal class
              //!< (the decorated hyperbolic metric), changes the Euclidean cone metric unless the
              //!< diamond is cyclic. Always possible on an interior edge of two distinct faces.
  euclidean,  //!< length in the unfolded diamond: keeps the Euclidean cone metric (all angle
              //!< sums); only possible where the diamond is strictly convex.
};

struct FlipToDelaunayStats {
  std::size_t flips = 0;  //!< number of edge flips done
};

//! flip_to_delaunay reached its flip cap: the flip sequence did not end (a bug, non-finite
//! lengths, or a metric whose dynamic range defeats the Delaunay test in double precision). The
//! triangulation is left valid (every flip done is complete), but not Delaunay.
class FlipLimitReached : public SolverError {
 public:
  using SolverError::SolverError;
};

class IntrinsicTriangulation {
 public:
  //! Take connectivity and lengths from a triangle mesh (lengths = Euclidean distances).
  //! \throw InvalidInput naming the element if a face repeats a vertex or has zero-length
  //!        sides, an edge has more than two faces or inconsistent orientation, a vertex is
  //!        non-manifold (several fans) or unreferenced.
  static IntrinsicTriangulation from_mesh(const TriangleMesh& mesh);

  //! Simplicial connectivity (edges identified by vertex pairs) with given lengths:
  //! side_lengths[3f + c] is the length of the side from triangles[f][c] to triangles[f][c+1].
  //! The two faces of an interior edge must give it the same length (relative 1e-12).
  //! \throw InvalidInput as from_mesh, or for non-positive or inconsistent lengths.
  static IntrinsicTriangulation from_lengths(int n_vertices, const std::vector<Triangle>& triangles,
                                             const std::vector<double>& side_lengths);

  //! General Δ-complex: face_edges[f][c] is the edge id of the side from face_vertices[f][c]
  //! to face_vertices[f][(c+1)%3]; each edge id in [0, edge_lengths.size()) is used by one
  //! side (boundary) or two sides (glued with opposite orientation). Loops and multi-edges
  //! are allowed.
  //! \throw InvalidInput naming the face/edge/vertex if the gluing is not an oriented
  //!        2-manifold or a length is not positive and finite.
  static IntrinsicTriangulation from_gluing(int n_vertices, const std::vector<Triangle>& face_vertices,
                                            const std::vector<Triangle>& face_edges,
                                            const std::vector<double>& edge_lengths);

  // ---- sizes ----
  int n_vertices() const { return static_cast<int>(vertex_half_.size()); }
  int n_edges() const { return static_cast<int>(edge_half_.size()); }
  int n_faces() const { return static_cast<int>(face_half_.size()); }
  int n_halfedges() const { return static_cast<int>(next_.size()); }
  int euler_characteristic() const { return n_vertices() - n_edges() + n_faces(); }
  bool has_boundary() const { return n_boundary_edges_ > 0; }

  // ---- halfedge navigation (h in [0, n_halfedges())) ----
  int next(int h) const { return next_[h]; }
  int prev(int h) const { return next_[next_[h]]; }
  int twin(int h) const { return twin_[h]; }  //!< -1 on the boundary
  int tail(int h) const { return tail_[h]; }
  int head(int h) const { return tail_[next_[h]]; }
  int face(int h) const { return face_[h]; }
  int edge(int h) const { return edge_[h]; }
  int edge_halfedge(int e) const { return edge_half_[e]; }    //!< an interior side if there is one
  int face_halfedge(int f) const { return face_half_[f]; }
  //! The three halfedges of face f, from face_halfedge(f) on.
  std::array<int, 3> face_halfedges(int f) const {
    const int h = face_half_[f];
    return {h, next_[h], next_[next_[h]]};
  }
  //! The slot of h in its face: its index (0, 1 or 2) in face_halfedges(face(h)).
  int face_slot(int h) const {
    const int first = face_half_[face_[h]];
    return h == first ? 0 : h == next_[first] ? 1 : 2;
  }
  int vertex_halfedge(int v) const { return vertex_half_[v]; }  //!< outgoing
  bool is_boundary_edge(int e) const { return twin_[edge_half_[e]] < 0; }
  bool is_boundary_vertex(int v) const { return boundary_vertex_[v] != 0; }
  //! Number of outgoing halfedges (a loop counts twice); O(n_halfedges).
  int degree(int v) const;

  // ---- metric ----
  double base_log_length(int e) const { return base_lambda_[e]; }
  //! Current λ_e = λ⁰_e + u_i + u_j.
  double log_length(int e) const {
    const int h = edge_half_[e];
    return base_lambda_[e] + u_[tail_[h]] + u_[tail_[next_[h]]];
  }
  //! Current ℓ_e = ℓ⁰_e exp((u_i + u_j)/2); exactly ℓ⁰_e (the input length) while u = 0.
  double length(int e) const;
  const std::vector<double>& conformal_factors() const { return u_; }
  //! \pre u.size() == n_vertices()
  void set_conformal_factors(const std::vector<double>& u);
  //! Make the current metric the base metric (λ⁰ ← λ, u ← 0).
  void absorb_conformal_factors();

  // ---- geometry of the current metric ----
  //! Angle opposite halfedge h in face(h), i.e. at vertex tail(prev(h)); radians.
  double opposite_angle(int h) const;
  //! Σ of corner angles at each vertex (cone angles).
  std::vector<double> angle_sums() const;
  //! K_i = 2π − Σθ (interior), π − Σθ (boundary): discrete Gaussian / geodesic curvature.
  std::vector<double> curvatures() const;
  //! Area of face f in the current metric (Heron's formula in Kahan's stable form; 0 for a
  //! face that violates the triangle inequality).
  double face_area(int f) const;
  //! Σ face_area: the total area of the current metric.
  double total_area() const;
  //! Number of faces whose current lengths violate the triangle inequality.
  int n_degenerate_faces() const;

  // ---- flips ----
  //! cos α + cos β for the angles α, β opposite edge e (Penner-coordinate form, defined for
  //! any positive lengths); the edge is Delaunay iff this is ≥ 0 ⇔ α + β ≤ π. +inf on the
  //! boundary. Gillespie, Springborn, Crane 2021, §2.5 (and Bobenko-Springborn 2007, Eq. (5)).
  double delaunay_margin(int e) const;
  //! Delaunay up to tol: delaunay_margin(e) ≥ −tol.
  bool is_delaunay(int e, double tol = tolerance::delaunay_flip) const { return delaunay_margin(e) >= -tol; }
  bool is_delaunay_triangulation(double tol = tolerance::delaunay_flip) const;
  //! Flip interior edge e (the diamond ijk | jil becomes lki | klj). Returns false (and changes
  //! nothing) for a boundary edge, an edge with the same face on both sides, or, for
  //! FlipKind::euclidean, a diamond that is not strictly convex.
  bool flip(int e, FlipKind kind);
  //! Flip non-Delaunay edges (margin < −tol) until every edge is Delaunay; a stack of
  //! candidate edges, each flip pushing its diamond's four sides. Ptolemy flips terminate
  //! (GSC 2021, §2.5); a cap of 100·n_edges + 1000 flips guards against a bug.
  //! \throw FlipLimitReached if the cap is reached.
  FlipToDelaunayStats flip_to_delaunay(FlipKind kind, double tol = tolerance::delaunay_flip);

  //! Checks every connectivity invariant (twins, next cycles of length 3, face/edge/vertex
  //! back-pointers); returns an empty string if they hold, else a description. For tests.
  std::string check_invariants() const;

  //! Current edge lengths, one per edge.
  std::vector<double> edge_lengths() const;

 private:
  static IntrinsicTriangulation build(int n_vertices, const std::vector<Triangle>& face_vertices,
                                      const std::vector<Triangle>& face_edges,
                                      const std::vector<double>& edge_lengths);
  //! build's steps: twin_ and edge_half_ from edge_ (throws on orientation and manifold errors);
  //! vertex_half_, boundary flags and the fan check per vertex.
  void pair_sides();
  void index_vertices();

  std::vector<int> next_, twin_, tail_, face_, edge_;
  std::vector<int> edge_half_, face_half_, vertex_half_;
  std::vector<char> boundary_vertex_;
  std::vector<double> base_lambda_, base_length_;
  std::vector<double> u_;
  int n_boundary_edges_ = 0;
  std::vector<int> flip_stack_;       // reused by flip_to_delaunay
  std::vector<char> in_flip_stack_;
};

}  // namespace msp
