#pragma once
//! Target curvatures K̄ for the flat metrics of msp (Gu et al. 2008 §4 step 1; Jin, Kim, Luo,
//! Gu 2008, "Discrete surface Ricci flow", §5.1 for the uniform flat metric). Every vector
//! returned satisfies Gauss–Bonnet, Σ K̄ = 2πχ, as assembled (up to rounding).
#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"

#include <string>
#include <vector>

namespace msp {

struct ConeSpec {
  int vertex = 0;
  double curvature = 0.0;  //!< K̄ at the vertex, radians (cone angle 2π − K̄ inside)
};

//! All curvature 2πχ at vertex v, 0 elsewhere (one singular vertex; zero for a torus).
std::vector<double> single_cone_targets(const IntrinsicTriangulation& tri, int v);

//! Interior 0; the given cones; every other vertex 0. Gauss–Bonnet is *not* enforced here
//! (see check_targets).
std::vector<double> cone_targets(const IntrinsicTriangulation& tri, const std::vector<ConeSpec>& cones);

//! Interior 0; 2πχ spread evenly over the boundary vertices ("fixed" boundary mode).
std::vector<double> uniform_boundary_targets(const IntrinsicTriangulation& tri);

//! The per-loop total curvature 2π m_k of the uniform flat metric's default: m = −1 on every
//! loop but the longest, which takes χ + (b − 1), so that Σ m_k = χ. For a genus-0 surface
//! this is a circle domain (the longest loop the outer circle).
std::vector<int> default_circle_multiplicities(const IntrinsicTriangulation& tri, const std::vector<BoundaryLoopSides>& loops);

//! Interior 0; on loop k, K̄(v_i) = m_k π (ℓ_{i−1,i} + ℓ_{i,i+1}) / L_k with the current
//! lengths: total 2π m_k per loop, proportional to each vertex's share of the loop length
//! (Jin, Kim, Luo, Gu 2008, §5.1, step 5). At the fixed point every boundary loop has constant
//! geodesic curvature: a circle in the flat metric.
std::vector<double> circle_boundary_targets(const IntrinsicTriangulation& tri, const std::vector<BoundaryLoopSides>& loops,
                                            const std::vector<int>& multiplicities);

//! Checks a target against Gauss–Bonnet (|Σ K̄ − 2πχ| ≤ tolerance::gauss_bonnet) and the
//! admissibility of vertex scaling with intrinsic Delaunay flips (Gillespie, Springborn, Crane
//! 2021, Thm 1.1: with Gauss–Bonnet, every prescription of positive cone angles is realised):
//! K̄_i < 2π inside, K̄_i < π on the boundary. \throw InvalidInput naming `what` (e.g. the
//! cone file), the vertex and the value.
void check_targets(const IntrinsicTriangulation& tri, const std::vector<double>& targets, const std::string& what);

}  // namespace msp
