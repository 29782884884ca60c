#include "msp/atlas/metric/uniform_flat_metric.h"

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/metric/target_curvature.h"
#include "msp/atlas/metric/vertex_scaling_energy.h"
#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

#include <Eigen/SparseLU>

#include <cmath>
#include <numbers>
#include <numeric>

namespace msp {

namespace {

constexpr double pi = std::numbers::pi;

struct State {
  IntrinsicTriangulation tri;
  std::vector<BoundaryLoopSides> loops;
  std::vector<double> residual, target, cot;
  double max_error = 0, norm = 0;
  std::size_t flips = 0;
};

State evaluate(const IntrinsicTriangulation& base, const std::vector<double>& u, const std::vector<double>& theta,
               const std::vector<int>& m) {
  State s{base, {}, {}, {}, {}, 0, 0, 0};
  s.tri.set_conformal_factors(u);
  s.flips = s.tri.flip_to_delaunay(FlipKind::ptolemy).flips;
  std::vector<double> k;
  evaluate_vertex_scaling(s.tri, theta, false, k, &s.cot);  // k = Θ − Σθ = K (zero targets)
  s.loops = boundary_loops(s.tri);
  s.target = circle_boundary_targets(s.tri, s.loops, m);
  s.residual.resize(k.size());
  for (std::size_t v = 0; v < k.size(); ++v) {
    s.residual[v] = k[v] - s.target[v];
    s.max_error = std::max(s.max_error, std::abs(s.residual[v]));
    s.norm += s.residual[v] * s.residual[v];
  }
  s.norm = std::sqrt(s.norm);
  return s;
}

constexpr int pin = 0;  // F is invariant under u -> u + c (Σ m_k = χ): fix u_0
int reduced_index(int v) { return v < pin ? v : v - 1; }

//! The Newton matrix of the circle condition at s, J = A + G C Gᵀ, on the vertices other than
//! the pinned one: A = cotan Laplacian − Σ_k (2π m_k / L_k) ∇²L_k, C = diag(c_k), c_k = 2π m_k / L_k²,
//! G's columns g_k = ∇L_k (∂L_k/∂u_i = (ℓ_{i−1,i} + ℓ_{i,i+1})/2), ∇²L_k = Σ_e ℓ_e/4 (e_a + e_b)(e_a + e_b)ᵀ.
struct CircleNewtonSystem {
  Eigen::SparseMatrix<double> A;
  Eigen::MatrixXd G;
  Eigen::VectorXd c;
};

CircleNewtonSystem circle_newton_system(const State& s, const std::vector<int>& m) {
  const int nr = s.tri.n_vertices() - 1;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(4 * static_cast<std::size_t>(s.tri.n_edges()));
  auto add = [&](int a, int b, double w) {
    if (a != pin && b != pin) t.emplace_back(reduced_index(a), reduced_index(b), w);
  };
  for (int e = 0; e < s.tri.n_edges(); ++e) {
    const int h = s.tri.edge_halfedge(e), tw = s.tri.twin(h);
    const int a = s.tri.tail(h), b = s.tri.head(h);
    if (a == b) continue;
    const double w = 0.5 * (s.cot[static_cast<std::size_t>(h)] + (tw >= 0 ? s.cot[static_cast<std::size_t>(tw)] : 0.0));
    add(a, a, w);
    add(b, b, w);
    add(a, b, -w);
    add(b, a, -w);
  }
  CircleNewtonSystem J;
  J.G = Eigen::MatrixXd::Zero(nr, static_cast<Eigen::Index>(s.loops.size()));
  J.c.resize(static_cast<Eigen::Index>(s.loops.size()));
  for (std::size_t k = 0; k < s.loops.size(); ++k) {
    const double L = loop_length(s.tri, s.loops[k]);
    const double coef = 2 * pi * m[k] / L;
    for (int h : s.loops[k].halfedges) {
      const double l = s.tri.length(s.tri.edge(h));
      const int a = s.tri.tail(h), b = s.tri.head(h);
      add(a, a, -coef * l / 4);
      add(b, b, -coef * l / 4);
      add(a, b, -coef * l / 4);
      add(b, a, -coef * l / 4);
      if (a != pin) J.G(reduced_index(a), static_cast<Eigen::Index>(k)) += l / 2;
      if (b != pin) J.G(reduced_index(b), static_cast<Eigen::Index>(k)) += l / 2;
    }
    J.c[static_cast<Eigen::Index>(k)] = 2 * pi * m[k] / (L * L);
  }
  J.A.resize(nr, nr);
  J.A.setFromTriplets(t.begin(), t.end());
  return J;
}

//! The Newton step d = −J⁻¹ residual (reduced indices); false if A cannot be factorised.
//! Woodbury: (A + G C Gᵀ)⁻¹ b = y − Y (C⁻¹ + Gᵀ Y)⁻¹ Gᵀ y, y = A⁻¹ b, Y = A⁻¹ G. Loops with
//! m_k = 0 have c_k = 0 and are left out.
bool circle_newton_step(const CircleNewtonSystem& J, const std::vector<double>& residual, Eigen::VectorXd& d) {
  const int n = static_cast<int>(residual.size()), nr = n - 1;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(J.A);
  if (lu.info() != Eigen::Success) return false;
  Eigen::VectorXd rhs(nr);
  for (int v = 0; v < n; ++v)
    if (v != pin) rhs[reduced_index(v)] = -residual[static_cast<std::size_t>(v)];
  const Eigen::VectorXd y = lu.solve(rhs);
  d = y;
  std::vector<Eigen::Index> active;
  for (Eigen::Index k = 0; k < J.c.size(); ++k)
    if (J.c[k] != 0) active.push_back(k);
  if (!active.empty()) {
    Eigen::MatrixXd Ga(nr, static_cast<Eigen::Index>(active.size()));
    Eigen::VectorXd inv_c(static_cast<Eigen::Index>(active.size()));
    for (std::size_t j = 0; j < active.size(); ++j) {
      Ga.col(static_cast<Eigen::Index>(j)) = J.G.col(active[j]);
      inv_c[static_cast<Eigen::Index>(j)] = 1.0 / J.c[active[j]];
    }
    const Eigen::MatrixXd Y = lu.solve(Ga);
    Eigen::MatrixXd S = Ga.transpose() * Y;
    S.diagonal() += inv_c;
    d -= Y * S.partialPivLu().solve(Ga.transpose() * y);
  }
  return true;
}

}  // namespace

UniformFlatMetricResult uniform_flat_metric(const IntrinsicTriangulation& tri, const std::vector<int>& m,
                                            const UniformFlatMetricOptions& options) {
  const int n = tri.n_vertices();
  const std::vector<BoundaryLoopSides> loops0 = boundary_loops(tri);
  if (loops0.empty()) throw InvalidInput("the uniform flat metric needs a surface with boundary");
  if (m.size() != loops0.size())
    throw InvalidInput("uniform flat metric: " + std::to_string(m.size()) + " multiplicities for " +
                       std::to_string(loops0.size()) + " boundary loops");
  if (std::accumulate(m.begin(), m.end(), 0) != tri.euler_characteristic())
    throw InvalidInput("uniform flat metric: the loop multiplicities must sum to χ = " +
                       std::to_string(tri.euler_characteristic()));
  std::vector<double> theta(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) theta[static_cast<std::size_t>(v)] = tri.is_boundary_vertex(v) ? pi : 2 * pi;

  UniformFlatMetricResult r;
  std::vector<double> u = options.initial_u.empty() ? std::vector<double>(static_cast<std::size_t>(n), 0.0) : options.initial_u;
  State s = evaluate(tri, u, theta, m);
  r.n_flips += s.flips;
  r.error_history.push_back(s.max_error);
  for (; r.iterations < options.max_iterations && s.max_error >= options.tolerance; ++r.iterations) {
    Eigen::VectorXd d;
    if (!circle_newton_step(circle_newton_system(s, m), s.residual, d)) {
      r.message = "the Newton matrix could not be factorised";
      break;
    }
    // Backtracking on the residual norm.
    bool accepted = false;
    double step = 1.0;
    for (int ls = 0; ls < options.max_line_search_steps; ++ls, step *= 0.5) {
      std::vector<double> trial = u;
      for (int v = 0; v < n; ++v)
        if (v != pin) trial[static_cast<std::size_t>(v)] += step * d[reduced_index(v)];
      State next = evaluate(tri, trial, theta, m);
      r.n_flips += next.flips;
      if (std::isfinite(next.norm) && next.norm < (1 - 1e-4 * step) * s.norm) {
        u = std::move(trial);
        s = std::move(next);
        accepted = true;
        break;
      }
    }
    r.error_history.push_back(s.max_error);
    if (options.progress)
      options.progress->line("uniform flat metric: iteration " + std::to_string(r.iterations + 1) + ", max |K - K_target| = " +
                             format_g(s.max_error) + ", step " + format_g(accepted ? step : 0.0));
    if (!accepted) {
      r.message = "line search failed at max |K - K_target| = " + format_g(s.max_error);
      ++r.iterations;
      break;
    }
  }
  r.ok = std::isfinite(s.max_error) && s.max_error < options.tolerance;
  if (r.ok) r.message = "converged";
  else if (r.message.empty()) r.message = "iteration budget spent at max |K - K_target| = " + format_g(s.max_error);
  r.u = u;
  r.target_curvature = s.target;
  r.triangulation = std::move(s.tri);
  return r;
}

}  // namespace msp
