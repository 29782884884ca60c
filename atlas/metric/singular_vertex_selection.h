#pragma once
//! Automatic choice of the singular vertex v* that carries all the curvature 2πχ.
//!
//! Heuristic (msp's own; the papers let the user pick v*): the conformal factor of the single
//! cone metric is predicted for each candidate by one step of the linearised flow at u = 0,
//!   L u_c = 2πχ e_c − K⁰  (L = ∂K/∂u, the cotan Laplacian of the intrinsic Delaunay
//!   triangulation of the input metric, K⁰ the input curvature),
//! which shares one Cholesky factorisation between all candidates (u_c = 2πχ L⁺e_c − L⁺K⁰).
//! The candidate whose predicted u spans the smallest range (least area distortion) wins.
//! Candidates: `candidates` vertices spread over the surface by farthest-point sampling in the
//! edge-length metric, starting from the vertex farthest from vertex 0. Boundary vertices are
//! never candidates. The prediction is first order only; it is not guaranteed to find the
//! vertex with the least distortion of the exact metric.
#include "msp/atlas/mesh/intrinsic_triangulation.h"

#include <string>
#include <vector>

namespace msp {

struct SingularVertexCandidate {
  int vertex = -1;
  double predicted_log_area_range = 0.0;  //!< max u − min u of the linearised prediction
};

struct SingularVertexChoice {
  bool ok = false;      //!< the Laplacian was factorised and vertex holds the choice
  std::string message;  //!< why not, when !ok
  int vertex = -1;
  std::vector<SingularVertexCandidate> candidates;  //!< all evaluated, in sampling order
};

//! \pre tri is connected and has at least one interior vertex.
//! \throw InvalidInput if no interior vertex can be a candidate.
//! ok = false (no candidates) if the Laplacian cannot be factorised.
SingularVertexChoice choose_singular_vertex(const IntrinsicTriangulation& tri, int candidates = 16);

}  // namespace msp
