#include "atlas/circle_packing_flow.h"

#include "io/errors.h"
#include "io/tolerances.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseLU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

namespace msp {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The Newton matrix ∂K/∂u with the gauge vertex's row and column replaced by the identity, full
// (both triangles) so that SparseLU can use it too; CHOLMOD reads the lower triangle only. The
// pattern is the edges of the fixed triangulation, built once; fill() rewrites values.
class JacobianSystem {
 public:
  void build(const IntrinsicTriangulation& tri, int gauge) {
    const int nv = tri.n_vertices();
    gauge_ = gauge;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(nv + 2 * static_cast<std::size_t>(tri.n_edges()));
    for (int v = 0; v < nv; ++v) trip.emplace_back(v, v, 1.0);
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e);
      const int i = tri.tail(h), j = tri.head(h);
      if (i == j || i == gauge || j == gauge) continue;
      trip.emplace_back(i, j, 1.0);
      trip.emplace_back(j, i, 1.0);
    }
    A_.resize(nv, nv);
    A_.setFromTriplets(trip.begin(), trip.end());
    A_.makeCompressed();
    diag_.resize(nv);
    for (int v = 0; v < nv; ++v) diag_[v] = slot(v, v);
    upper_.assign(tri.n_halfedges(), -1);
    lower_.assign(tri.n_halfedges(), -1);
    for (int h = 0; h < tri.n_halfedges(); ++h) {
      const int a = tri.tail(h), b = tri.head(h);
      if (a == b || a == gauge || b == gauge) continue;
      upper_[h] = slot(a, b);
      lower_[h] = slot(b, a);
    }
  }

  void fill(const IntrinsicTriangulation& tri, const std::vector<double>& w) {
    double* val = A_.valuePtr();
    std::fill(val, val + A_.nonZeros(), 0.0);
    for (int h = 0; h < tri.n_halfedges(); ++h) {
      const int a = tri.tail(h), b = tri.head(h);
      if (a == b) continue;
      if (upper_[h] >= 0) {
        val[upper_[h]] -= w[h];
        val[lower_[h]] -= w[h];
      }
      val[diag_[a]] += w[h];
      val[diag_[b]] += w[h];
    }
    val[diag_[gauge_]] = 1.0;
  }

  const Eigen::SparseMatrix<double>& matrix() const { return A_; }

 private:
  int slot(int row, int col) const {
    const int* inner = A_.innerIndexPtr();
    const int* begin = inner + A_.outerIndexPtr()[col];
    const int* end = inner + A_.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return (it != end && *it == row) ? static_cast<int>(it - inner) : -1;
  }

  Eigen::SparseMatrix<double> A_;
  std::vector<int> diag_, upper_, lower_;
  int gauge_ = 0;
};

double norm2(const std::vector<double>& g) {
  double s = 0.0;
  for (double x : g) s += x * x;
  return std::sqrt(s);
}

}  // namespace

std::string to_string(CirclePackingStop stop) {
  switch (stop) {
    case CirclePackingStop::converged: return "converged";
    case CirclePackingStop::max_iterations: return "max_iterations";
    case CirclePackingStop::line_search_failed: return "line_search_failed";
    case CirclePackingStop::invalid_triangles: return "invalid_triangles";
    case CirclePackingStop::solver_failed: return "solver_failed";
  }
  return "unknown";
}

std::string CirclePackingFlowResult::brief_report() const {
  std::ostringstream s;
  s << to_string(scheme) << " flow: " << to_string(stop) << " after " << iterations << " iterations, max|K-Kbar| = "
    << max_curvature_error << ", " << n_factorizations << " factorizations, " << n_lu_fallbacks << " LU fallbacks, "
    << n_step_halvings << " halvings (" << n_invalid_trials << " invalid), " << timings.total << " s";
  return s.str();
}

CirclePackingFlowResult circle_packing_flow(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                            const std::vector<double>& target_curvature,
                                            const CirclePackingFlowOptions& opt) {
  const auto t_total = Clock::now();
  auto t0 = Clock::now();
  std::string why;
  if (!opt.is_valid(&why)) throw InvalidInput("circle packing flow options: " + why);
  const int nv = tri.n_vertices();
  if (static_cast<int>(metric.epsilon.size()) != nv || static_cast<int>(metric.u0.size()) != nv ||
      static_cast<int>(metric.eta.size()) != tri.n_edges()) {
    throw InvalidInput("circle packing flow: the metric does not match the triangulation (" +
                       std::to_string(metric.epsilon.size()) + " vertices, " + std::to_string(metric.eta.size()) +
                       " edges for " + std::to_string(nv) + ", " + std::to_string(tri.n_edges()) + ")");
  }
  if (static_cast<int>(target_curvature.size()) != nv) {
    throw InvalidInput("circle packing flow: " + std::to_string(target_curvature.size()) + " target curvatures for " +
                       std::to_string(nv) + " vertices");
  }
  for (int v = 0; v < nv; ++v) {
    if (!std::isfinite(target_curvature[v])) {
      throw InvalidInput("circle packing flow: target curvature of vertex " + std::to_string(v) + " is not finite");
    }
  }
  if (opt.gauge_vertex >= nv) {
    throw InvalidInput("gauge_vertex " + std::to_string(opt.gauge_vertex) + " >= " + std::to_string(nv) + " vertices");
  }
  if (!opt.initial_u.empty() && static_cast<int>(opt.initial_u.size()) != nv) {
    throw InvalidInput("initial_u has " + std::to_string(opt.initial_u.size()) + " values for " + std::to_string(nv) +
                       " vertices");
  }
  CirclePackingFlowResult R;
  R.scheme = metric.scheme;
  double sum = 0.0;
  for (double k : target_curvature) sum += k;
  const double two_pi_chi = 2.0 * std::numbers::pi * tri.euler_characteristic();
  R.gauss_bonnet_residual = sum - two_pi_chi;
  if (!(std::abs(R.gauss_bonnet_residual) <= tolerance::gauss_bonnet)) {
    std::ostringstream s;
    s.precision(17);
    s << "target curvatures violate Gauss-Bonnet: sum = " << sum << ", 2*pi*chi = " << two_pi_chi
      << " (chi = " << tri.euler_characteristic() << "), residual " << R.gauss_bonnet_residual << " exceeds "
      << tolerance::gauss_bonnet;
    throw InvalidInput(s.str());
  }
  const int gauge = opt.gauge_vertex >= 0 ? opt.gauge_vertex : 0;
  // K̄' = K̄ + δ/n with δ the residual, so that Σ K̄' = 2πχ exactly; g = K − K̄'.
  const double shift = R.gauss_bonnet_residual / nv;
  std::vector<double> target(nv);
  for (int v = 0; v < nv; ++v) target[v] = target_curvature[v] - shift;
  auto error_of = [&](const std::vector<double>& g) {
    double m = 0.0;
    for (double x : g) {
      if (!std::isfinite(x)) return std::numeric_limits<double>::infinity();
      m = std::max(m, std::abs(x - shift));  // |K − K̄| against the caller's K̄
    }
    return m;
  };

  std::vector<double> u = opt.initial_u.empty() ? metric.u0 : opt.initial_u;
  std::vector<double> u_trial(nv), grad(nv), grad_trial(nv), w, w_trial;
  Eigen::VectorXd rhs(nv), dir(nv);
  R.timings.setup += seconds_since(t0);

  int n_degenerate = 0;
  auto evaluate = [&](const std::vector<double>& x, std::vector<double>& g, std::vector<double>& weights) {
    const auto t = Clock::now();
    UnifiedEvaluation ev = evaluate_unified(tri, metric, x, opt.method == CirclePackingMethod::newton);
    for (int v = 0; v < nv; ++v) g[v] = ev.curvature[v] - target[v];
    weights.swap(ev.halfedge_weight);
    R.timings.evaluate += seconds_since(t);
    return ev.n_degenerate_faces;
  };

  n_degenerate = evaluate(u, grad, w);
  double err = error_of(grad);  // with degenerate faces: of the extended angles, reported as such
  R.error_history.push_back(err);
  if (n_degenerate > 0) {
    R.stop = CirclePackingStop::invalid_triangles;
    R.message = std::to_string(n_degenerate) + " faces of the start metric violate the triangle inequality";
  }

  JacobianSystem system;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod;
  cholmod.cholmod().print = 0;  // "not positive definite" is handled (LU fallback), not printed
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool analysed = false, lu_analysed = false;

  while (R.stop != CirclePackingStop::invalid_triangles) {
    if (err < opt.tolerance) {
      R.stop = CirclePackingStop::converged;
      break;
    }
    if (R.iterations >= opt.max_iterations) {
      R.stop = CirclePackingStop::max_iterations;
      break;
    }
    // ---- direction ----
    if (opt.method == CirclePackingMethod::newton) {
      auto t = Clock::now();
      if (!analysed) system.build(tri, gauge);
      system.fill(tri, w);
      R.timings.assemble += seconds_since(t);
      if (!analysed) {
        t = Clock::now();
        cholmod.analyzePattern(system.matrix());
        R.timings.analyse += seconds_since(t);
        analysed = true;
      }
      t = Clock::now();
      cholmod.factorize(system.matrix());
      ++R.n_factorizations;
      R.timings.factorize += seconds_since(t);
      for (int v = 0; v < nv; ++v) rhs[v] = -grad[v];
      rhs[gauge] = 0.0;
      bool ok = false;
      if (cholmod.info() == Eigen::Success) {
        t = Clock::now();
        dir = cholmod.solve(rhs);
        R.timings.solve += seconds_since(t);
        ok = cholmod.info() == Eigen::Success && dir.allFinite();
      }
      if (!ok) {  // not SPD (inversive distance far from u0, or a degenerate Jacobian): LU
        ++R.n_lu_fallbacks;
        t = Clock::now();
        if (!lu_analysed) {
          lu.analyzePattern(system.matrix());
          lu_analysed = true;
        }
        lu.factorize(system.matrix());
        if (lu.info() == Eigen::Success) {
          dir = lu.solve(rhs);
          ok = lu.info() == Eigen::Success && dir.allFinite();
        }
        R.timings.factorize += seconds_since(t);
      }
      if (!ok) {
        R.stop = CirclePackingStop::solver_failed;
        R.message = "neither CHOLMOD nor SparseLU factorised the Newton system at iteration " +
                    std::to_string(R.iterations + 1);
        break;
      }
    } else {
      for (int v = 0; v < nv; ++v) dir[v] = -opt.gradient_step * grad[v];
    }
    double slope = 0.0;  // g(0)·d: the energy's directional derivative
    for (int v = 0; v < nv; ++v) slope += grad[v] * dir[v];
    const double res0 = norm2(grad);
    // ---- step control ----
    double step = 1.0;
    bool accepted = false;
    double err_trial = 0.0;
    for (int ls = 0; ls < opt.max_line_search_steps; ++ls, step *= 0.5) {
      for (int v = 0; v < nv; ++v) u_trial[v] = u[v] + step * dir[v];
      const int bad = evaluate(u_trial, grad_trial, w_trial);
      if (bad > 0) {
        ++R.n_step_halvings;
        ++R.n_invalid_trials;
        continue;
      }
      err_trial = error_of(grad_trial);
      double slope_trial = 0.0;
      for (int v = 0; v < nv; ++v) slope_trial += grad_trial[v] * dir[v];
      const bool finite = std::isfinite(err_trial) && std::isfinite(slope_trial);
      const bool energy_decrease = 0.5 * step * (slope + slope_trial) <= opt.armijo * step * slope && slope < 0.0;
      const bool residual_decrease = norm2(grad_trial) <= (1.0 - opt.armijo * step) * res0;
      if (finite && (energy_decrease || residual_decrease)) {
        accepted = true;
        break;
      }
      ++R.n_step_halvings;
    }
    if (!accepted) {
      R.stop = CirclePackingStop::line_search_failed;
      std::ostringstream s;
      s << "no valid decreasing step after " << opt.max_line_search_steps << " halvings at iteration "
        << R.iterations + 1 << " (max|K-Kbar| = " << err << ")";
      R.message = s.str();
      break;
    }
    u.swap(u_trial);
    grad.swap(grad_trial);
    w.swap(w_trial);
    err = err_trial;
    ++R.iterations;
    R.error_history.push_back(err);
    R.step_history.push_back(step);
    if (opt.progress) {
      char line[160];
      std::snprintf(line, sizeof line, "%s flow iteration %3d: max|K-Kbar| = %.3e, step %.3g", to_string(metric.scheme),
                    R.iterations, err, step);
      opt.progress->line(line);
    }
  }
  R.max_curvature_error = err;
  R.converged = R.stop == CirclePackingStop::converged && err < opt.tolerance;
  if (R.message.empty()) {
    std::ostringstream s;
    s << to_string(R.stop) << ": max|K-Kbar| = " << err << " (tolerance " << opt.tolerance << ") after "
      << R.iterations << " iterations";
    R.message = s.str();
  }
  R.u = u;
  R.edge_lengths = unified_edge_lengths(tri, metric, u);
  for (double l : R.edge_lengths) {
    if (!std::isfinite(l)) {  // only possible for an invalid start (l² ≤ 0 somewhere): return none
      R.edge_lengths.clear();
      R.message += "; some l^2 <= 0, so no edge lengths are returned";
      break;
    }
  }
  R.n_degenerate_faces = n_degenerate;
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
