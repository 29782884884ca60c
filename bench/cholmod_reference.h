#pragma once
// The yardstick of the flow benchmarks: one CHOLMOD supernodal LLT (the flows' solver) of a
// sparse symmetric matrix, analyse + factorise + solve, in seconds (assembly not included).
#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <cstdio>

#include "msp/core/stopwatch.h"

namespace msp::bench {

//! \param lower the lower triangle, compressed. The right-hand side is b_v = (v mod 7) − 3, minus
//! its mean when `zero_mean` (a Laplacian's range).
inline double cholmod_reference_seconds(const Eigen::SparseMatrix<double>& lower, bool zero_mean) {
  Eigen::VectorXd b(lower.rows());
  for (int v = 0; v < lower.rows(); ++v) b[v] = (v % 7) - 3.0;
  if (zero_mean) b.array() -= b.mean();
  const auto t0 = Clock::now();
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver;
  solver.analyzePattern(lower);
  solver.factorize(lower);
  const Eigen::VectorXd x = solver.solve(b);
  const double s = seconds_since(t0);
  if (solver.info() != Eigen::Success || !x.allFinite()) std::fprintf(stderr, "reference: CHOLMOD failed\n");
  return s;
}

}  // namespace msp::bench
