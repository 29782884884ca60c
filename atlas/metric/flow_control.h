#pragma once
//! What every Ricci-flow solver of msp is told: when to stop, Newton or the papers' gradient
//! flow, line-search limits, gauge, start, progress. Shared by vertex_scaling_flow
//! (ricci_flow.h) and circle_packing_flow (circle_packing_flow.h).
#include "msp/core/progress.h"

#include <string>
#include <vector>

namespace msp {

enum class FlowMethod {
  newton,    //!< Newton's method on the convex energy with backtracking (the default)
  gradient,  //!< the papers' gradient flow u ← u − ε (K − K̄), with the same step safeguards
};

struct FlowControl {
  double tolerance = 1e-10;       //!< stop when max_i |K_i − K̄_i| < tolerance (radians)
  int max_iterations = 200;       //!< Newton or gradient iterations
  FlowMethod method = FlowMethod::newton;
  double gradient_step = 0.1;     //!< ε of the gradient flow (dimensionless; ≤ 1/λ_max(L) is stable)
  int max_line_search_steps = 60; //!< halvings of the step before giving up
  double armijo = 1e-4;           //!< sufficient-decrease constant c in E(u+td) ≤ E(u) + c t ∇E·d
  //! Vertex whose u the Newton step keeps fixed (the Hessian's kernel is the constants); −1:
  //! vertex 0.
  int gauge_vertex = -1;
  std::vector<double> initial_u;  //!< starting conformal factors; empty: the scheme's default
  Progress* progress = nullptr;   //!< one line per iteration; nullptr = silent
  //! Newton only: stop (CurvatureFlowStop::stalled) once the last stall_window accepted steps
  //! were all ≤ 1/16 and max|K − K̄| fell by less than half over them — the step blocked by a
  //! triangle inequality every time, where a converging Newton run takes full steps within a
  //! few iterations. 0: never (run to max_iterations).
  int stall_window = 0;

  //! True if every field is usable; otherwise false and *why (if given) says which is not.
  //! (Sizes against the mesh are checked by the solvers.)
  bool is_valid(std::string* why = nullptr) const;
};

}  // namespace msp
