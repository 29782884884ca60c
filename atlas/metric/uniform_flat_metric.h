#pragma once
//! The uniform flat metric: flat inside, every boundary loop C_k of constant geodesic curvature
//! with total 2π m_k (Σ m_k = χ), i.e. a circle in the flat metric (Jin, Kim, Luo, Gu 2008,
//! "Discrete surface Ricci flow", §5.1). The paper iterates: flow to the targets
//! K̄(v_i) = m_k π (ℓ_{i−1,i} + ℓ_{i,i+1}) / L_k, recompute them from the new lengths, repeat.
//! That fixed-point iteration converges linearly with a rate close to 1 on real meshes
//! (docs/benchmarks.md), so msp solves the condition itself by Newton's method:
//!   r(u) = K(u) − K̄(u) = ∇F(u),  F(u) = E₀(u) − 2π Σ_k m_k ln L_k(u),
//! where E₀ is the vertex-scaling energy with zero targets (SSP 2008) and L_k the length of loop
//! k: indeed ∂(2π m_k ln L_k)/∂u_i = m_k π (ℓ_{i−1,i} + ℓ_{i,i+1}) / L_k. The Hessian is the
//! cotan Laplacian minus Σ_k 2π m_k ∇² ln L_k, a sparse matrix plus one rank-one term per loop,
//! solved by sparse LU and the Sherman–Morrison–Woodbury identity. Intrinsic Delaunay (Ptolemy)
//! flips keep every trial metric valid, as in atlas/metric/vertex_scaling_flow.h.
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/core/progress.h"

#include <cstddef>
#include <string>
#include <vector>

namespace msp {

struct UniformFlatMetricOptions {
  double tolerance = 1e-10;         //!< stop when max |K − K̄| < tolerance (radians)
  int max_iterations = 100;
  int max_line_search_steps = 40;
  std::vector<double> initial_u;    //!< empty: 0
  Progress* progress = nullptr;
};

struct UniformFlatMetricResult {
  bool ok = false;       //!< max |K − K̄| < tolerance
  std::string message;  //!< why it stopped, in words
  int iterations = 0;
  std::vector<double> error_history;  //!< max |K − K̄| per iteration ([0]: at the start)
  std::vector<double> u;
  IntrinsicTriangulation triangulation;  //!< final (flipped) triangulation with u applied
  std::vector<double> target_curvature;  //!< K̄(u) at the solution
  std::size_t n_flips = 0;
};

//! \param multiplicities m_k per loop of boundary_loops(tri); Σ m_k must equal χ.
//! \throw InvalidInput if the surface has no boundary, the sizes differ or Σ m_k ≠ χ.
UniformFlatMetricResult uniform_flat_metric(const IntrinsicTriangulation& tri, const std::vector<int>& multiplicities,
                                            const UniformFlatMetricOptions& options = {});

}  // namespace msp
