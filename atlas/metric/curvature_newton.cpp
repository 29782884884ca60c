#include "msp/atlas/metric/curvature_newton.h"

#include "msp/core/stopwatch.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseLU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace msp {
namespace {


double norm2(const std::vector<double>& g) {
  double s = 0.0;
  for (double x : g) s += x * x;
  return std::sqrt(s);
}

double max_abs(const std::vector<double>& g) {
  double m = 0.0;
  for (double x : g) {
    if (!std::isfinite(x)) return std::numeric_limits<double>::infinity();
    m = std::max(m, std::abs(x));
  }
  return m;
}

}  // namespace

std::string to_string(CurvatureFlowStop stop) {
  switch (stop) {
    case CurvatureFlowStop::converged: return "converged";
    case CurvatureFlowStop::max_iterations: return "max_iterations";
    case CurvatureFlowStop::line_search_failed: return "line_search_failed";
    case CurvatureFlowStop::invalid_triangles: return "invalid_triangles";
    case CurvatureFlowStop::solver_failed: return "solver_failed";
    case CurvatureFlowStop::stalled: return "stalled";
  }
  return "unknown";
}

FixedSparsePattern::FixedSparsePattern(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(n) + 2 * pairs.size());
  for (int v = 0; v < n; ++v) trip.emplace_back(v, v, 0.0);
  for (const auto& [i, j] : pairs) {
    trip.emplace_back(i, j, 0.0);
    if (i != j) trip.emplace_back(j, i, 0.0);
  }
  A_.resize(n, n);
  A_.setFromTriplets(trip.begin(), trip.end());
  A_.makeCompressed();
}

int FixedSparsePattern::slot(int row, int col) const {
  const int* inner = A_.innerIndexPtr();
  const int* begin = inner + A_.outerIndexPtr()[col];
  const int* end = inner + A_.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<int>(it - inner) : -1;
}

CurvatureNewtonReport curvature_newton(const CurvatureNewtonProblem& P, std::vector<double> u,
                                       const FlowControl& opt) {
  const int nv = P.n;
  const bool newton = opt.method == FlowMethod::newton;
  CurvatureNewtonReport R;
  auto error_of = [&](const std::vector<double>& g) { return P.error ? P.error(g) : max_abs(g); };
  std::vector<double> u_trial(nv), grad(nv), grad_trial(nv), J, J_trial;
  auto evaluate = [&](const std::vector<double>& x, std::vector<double>& g, std::vector<double>& jac) {
    const auto t = Clock::now();
    const int bad = P.evaluate(x, newton, g, jac);
    R.timings.evaluate += seconds_since(t);
    return bad;
  };

  int n_degenerate = evaluate(u, grad, J);
  double err = error_of(grad);  // with invalid faces: of whatever extension evaluate uses
  R.error_history.push_back(err);
  if (n_degenerate > 0) {
    R.stop = CurvatureFlowStop::invalid_triangles;
    R.message = std::to_string(n_degenerate) + " faces of the start metric " + P.invalid_start;
  }

  FixedSparsePattern pattern;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod;
  cholmod.cholmod().print = 0;  // "not positive definite" is handled (fallback or stop), not printed
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool analysed = false, lu_analysed = false;
  Eigen::VectorXd rhs(nv), dir(nv);

  while (R.stop != CurvatureFlowStop::invalid_triangles) {
    if (err < opt.tolerance) {
      R.stop = CurvatureFlowStop::converged;
      break;
    }
    if (R.iterations >= opt.max_iterations) {
      R.stop = CurvatureFlowStop::max_iterations;
      break;
    }
    // ---- direction ----
    if (newton) {
      auto t = Clock::now();
      if (!analysed) pattern = P.build_pattern();
      Eigen::SparseMatrix<double>& A = pattern.matrix();
      std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), 0.0);
      P.assemble(J, A.valuePtr());
      R.timings.assemble += seconds_since(t);
      if (!analysed) {
        t = Clock::now();
        cholmod.analyzePattern(A);
        R.timings.analyse += seconds_since(t);
        analysed = true;
      }
      t = Clock::now();
      cholmod.factorize(A);
      ++R.n_factorizations;
      R.timings.factorize += seconds_since(t);
      for (int v = 0; v < nv; ++v) rhs[v] = -grad[v];
      if (P.pinned >= 0) rhs[P.pinned] = 0.0;
      bool ok = false;
      if (cholmod.info() == Eigen::Success) {
        t = Clock::now();
        dir = cholmod.solve(rhs);
        R.timings.solve += seconds_since(t);
        ok = cholmod.info() == Eigen::Success && dir.allFinite();
      }
      if (!ok && P.lu_fallback) {  // not SPD (inversive distance far from u0, a degenerate Jacobian)
        ++R.n_lu_fallbacks;
        t = Clock::now();
        if (!lu_analysed) {
          lu.analyzePattern(A);
          lu_analysed = true;
        }
        lu.factorize(A);
        if (lu.info() == Eigen::Success) {
          dir = lu.solve(rhs);
          ok = lu.info() == Eigen::Success && dir.allFinite();
        }
        R.timings.factorize += seconds_since(t);
      }
      if (!ok) {
        R.stop = CurvatureFlowStop::solver_failed;
        R.message = (P.lu_fallback ? "neither CHOLMOD nor SparseLU factorised the Newton system at iteration "
                                   : "CHOLMOD could not factorise dK/du (not positive definite?) at iteration ") +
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
    double step = 1.0, err_trial = 0.0;
    bool accepted = false;
    for (int ls = 0; ls < opt.max_line_search_steps; ++ls, step *= 0.5) {
      for (int v = 0; v < nv; ++v) u_trial[v] = u[v] + step * dir[v];
      if ((P.admissible && !P.admissible(u_trial)) || evaluate(u_trial, grad_trial, J_trial) > 0) {
        ++R.n_step_halvings;
        ++R.n_invalid_trials;
        continue;
      }
      err_trial = error_of(grad_trial);
      double slope_trial = 0.0;
      for (int v = 0; v < nv; ++v) slope_trial += grad_trial[v] * dir[v];
      const bool finite = std::isfinite(err_trial) && std::isfinite(slope_trial);
      const bool energy_decrease = slope < 0.0 && 0.5 * step * (slope + slope_trial) <= opt.armijo * step * slope;
      const bool residual_decrease = norm2(grad_trial) <= (1.0 - opt.armijo * step) * res0;
      if (finite && (energy_decrease || residual_decrease)) {
        accepted = true;
        break;
      }
      ++R.n_step_halvings;
    }
    if (!accepted) {
      R.stop = CurvatureFlowStop::line_search_failed;
      std::ostringstream s;
      s << "no valid decreasing step after " << opt.max_line_search_steps << " halvings at iteration "
        << R.iterations + 1 << " (max|K-Kbar| = " << err << ")";
      R.message = s.str();
      break;
    }
    u.swap(u_trial);
    grad.swap(grad_trial);
    J.swap(J_trial);
    err = err_trial;
    n_degenerate = 0;  // accepted trials have none
    ++R.iterations;
    R.error_history.push_back(err);
    R.step_history.push_back(step);
    if (opt.progress) {
      char line[200];
      std::snprintf(line, sizeof line, "%s iteration %3d: max|K-Kbar| = %.3e, step %.3g", P.label.c_str(),
                    R.iterations, err, step);
      opt.progress->line(line);
    }
    const std::size_t w = static_cast<std::size_t>(opt.stall_window);
    if (newton && w > 0 && R.step_history.size() >= w &&
        std::all_of(R.step_history.end() - static_cast<std::ptrdiff_t>(w), R.step_history.end(),
                    [](double t) { return t <= 1.0 / 16; }) &&
        err > 0.5 * R.error_history[R.error_history.size() - 1 - w]) {
      R.stop = CurvatureFlowStop::stalled;
      break;
    }
  }
  R.max_curvature_error = err;
  R.converged = R.stop == CurvatureFlowStop::converged && err < opt.tolerance;
  if (R.message.empty()) {
    std::ostringstream s;
    s << to_string(R.stop) << ": max|K-Kbar| = " << err << " (tolerance " << opt.tolerance << ") after "
      << R.iterations << " iterations";
    R.message = s.str();
  }
  R.u = std::move(u);
  R.n_degenerate_faces = n_degenerate;
  return R;
}

ConvergenceRate quadratic_convergence(const std::vector<double>& e, double below, double floor) {
  ConvergenceRate r;
  for (std::size_t k = 0; k + 1 < e.size(); ++k) {
    if (e[k] < below && e[k + 1] > floor) {
      r.constant = std::max(r.constant, e[k + 1] / (e[k] * e[k]));
      ++r.steps;
    }
  }
  return r;
}

}  // namespace msp
