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
#include <utility>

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

namespace {

//! P.evaluate at x, timed into R.
int evaluate_point(const CurvatureNewtonProblem& P, bool with_jacobian, const std::vector<double>& x, std::vector<double>& g,
                   std::vector<double>& jac, CurvatureNewtonReport& R) {
  const auto t = Clock::now();
  const int bad = P.evaluate(x, with_jacobian, g, jac);
  R.timings.evaluate += seconds_since(t);
  return bad;
}

double error_of(const CurvatureNewtonProblem& P, const std::vector<double>& g) { return P.error ? P.error(g) : max_abs(g); }

//! The Newton system across iterations: the fixed pattern with CHOLMOD's one symbolic analysis,
//! and SparseLU's for the fallback.
class NewtonSystem {
 public:
  NewtonSystem() { cholmod_.cholmod().print = 0; }  // "not positive definite" is handled, not printed

  //! dir solves ∂K/∂u dir = −g (0 at the pinned vertex); false, with R.stop = solver_failed and
  //! the message, if neither CHOLMOD nor (when enabled) SparseLU gives a finite direction.
  bool direction(const CurvatureNewtonProblem& P, const std::vector<double>& J, const std::vector<double>& grad,
                 Eigen::VectorXd& rhs, Eigen::VectorXd& dir, CurvatureNewtonReport& R) {
    auto t = Clock::now();
    if (!analysed_) pattern_ = P.build_pattern();
    Eigen::SparseMatrix<double>& A = pattern_.matrix();
    std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), 0.0);
    P.assemble(J, A.valuePtr());
    R.timings.assemble += seconds_since(t);
    if (!analysed_) {
      t = Clock::now();
      cholmod_.analyzePattern(A);
      R.timings.analyse += seconds_since(t);
      analysed_ = true;
    }
    t = Clock::now();
    cholmod_.factorize(A);
    ++R.n_factorizations;
    R.timings.factorize += seconds_since(t);
    for (int v = 0; v < P.n; ++v) rhs[v] = -grad[v];
    if (P.pinned >= 0) rhs[P.pinned] = 0.0;
    bool ok = false;
    if (cholmod_.info() == Eigen::Success) {
      t = Clock::now();
      dir = cholmod_.solve(rhs);
      R.timings.solve += seconds_since(t);
      ok = cholmod_.info() == Eigen::Success && dir.allFinite();
    }
    if (!ok && P.lu_fallback) {  // not SPD (inversive distance far from u0, a degenerate Jacobian)
      ++R.n_lu_fallbacks;
      t = Clock::now();
      if (!lu_analysed_) {
        lu_.analyzePattern(A);
        lu_analysed_ = true;
      }
      lu_.factorize(A);
      if (lu_.info() == Eigen::Success) {
        dir = lu_.solve(rhs);
        ok = lu_.info() == Eigen::Success && dir.allFinite();
      }
      R.timings.factorize += seconds_since(t);
    }
    if (!ok) {
      R.stop = CurvatureFlowStop::solver_failed;
      R.message = (P.lu_fallback ? "neither CHOLMOD nor SparseLU factorised the Newton system at iteration "
                                 : "CHOLMOD could not factorise dK/du (not positive definite?) at iteration ") +
                  std::to_string(R.iterations + 1);
    }
    return ok;
  }

 private:
  FixedSparsePattern pattern_;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
  bool analysed_ = false, lu_analysed_ = false;
};

//! An iterate: u, g = K(u) − K̄, the Jacobian data and the reported error.
struct NewtonPoint {
  std::vector<double> u, grad, J;
  double err = 0.0;
};

//! The step control of curvature_newton (see the header): step = 1, halved until the trial is
//! admissible, valid, finite and passes the energy or the residual decrease test. True with the
//! point in trial; the rejections are counted in R.
bool line_search(const CurvatureNewtonProblem& P, const FlowControl& opt, const NewtonPoint& at, const Eigen::VectorXd& dir,
                 double slope, double& step, NewtonPoint& trial, CurvatureNewtonReport& R) {
  const bool newton = opt.method == FlowMethod::newton;
  const double res0 = norm2(at.grad);
  for (int ls = 0; ls < opt.max_line_search_steps; ++ls, step *= 0.5) {
    for (int v = 0; v < P.n; ++v) trial.u[v] = at.u[v] + step * dir[v];
    if ((P.admissible && !P.admissible(trial.u)) || evaluate_point(P, newton, trial.u, trial.grad, trial.J, R) > 0) {
      ++R.n_step_halvings;
      ++R.n_invalid_trials;
      continue;
    }
    trial.err = error_of(P, trial.grad);
    double slope_trial = 0.0;
    for (int v = 0; v < P.n; ++v) slope_trial += trial.grad[v] * dir[v];
    const bool finite = std::isfinite(trial.err) && std::isfinite(slope_trial);
    const bool energy_decrease = slope < 0.0 && 0.5 * step * (slope + slope_trial) <= opt.armijo * step * slope;
    const bool residual_decrease = norm2(trial.grad) <= (1.0 - opt.armijo * step) * res0;
    if (finite && (energy_decrease || residual_decrease)) return true;
    ++R.n_step_halvings;
  }
  return false;
}

//! FlowControl::stall_window Newton steps of length ≤ 1/16 that did not halve the error.
bool stalled(const FlowControl& opt, const CurvatureNewtonReport& R, double err) {
  const std::size_t w = static_cast<std::size_t>(opt.stall_window);
  return opt.method == FlowMethod::newton && w > 0 && R.step_history.size() >= w &&
         std::all_of(R.step_history.end() - static_cast<std::ptrdiff_t>(w), R.step_history.end(),
                     [](double t) { return t <= 1.0 / 16; }) &&
         err > 0.5 * R.error_history[R.error_history.size() - 1 - w];
}

}  // namespace

CurvatureNewtonReport curvature_newton(const CurvatureNewtonProblem& P, std::vector<double> u,
                                       const FlowControl& opt) {
  const int nv = P.n;
  const bool newton = opt.method == FlowMethod::newton;
  CurvatureNewtonReport R;
  NewtonPoint at, trial;
  at.u = std::move(u);
  at.grad.resize(nv);
  trial.u.resize(nv);
  trial.grad.resize(nv);

  int n_degenerate = evaluate_point(P, newton, at.u, at.grad, at.J, R);
  at.err = error_of(P, at.grad);  // with invalid faces: of whatever extension evaluate uses
  R.error_history.push_back(at.err);
  if (n_degenerate > 0) {
    R.stop = CurvatureFlowStop::invalid_triangles;
    R.message = std::to_string(n_degenerate) + " faces of the start metric " + P.invalid_start;
  }

  NewtonSystem system;
  Eigen::VectorXd rhs(nv), dir(nv);
  while (R.stop != CurvatureFlowStop::invalid_triangles) {
    if (at.err < opt.tolerance) {
      R.stop = CurvatureFlowStop::converged;
      break;
    }
    if (R.iterations >= opt.max_iterations) {
      R.stop = CurvatureFlowStop::max_iterations;
      break;
    }
    if (!newton) {
      for (int v = 0; v < nv; ++v) dir[v] = -opt.gradient_step * at.grad[v];
    } else if (!system.direction(P, at.J, at.grad, rhs, dir, R)) {
      break;
    }
    double slope = 0.0;  // g(0)·d: the energy's directional derivative
    for (int v = 0; v < nv; ++v) slope += at.grad[v] * dir[v];
    double step = 1.0;
    if (!line_search(P, opt, at, dir, slope, step, trial, R)) {
      R.stop = CurvatureFlowStop::line_search_failed;
      std::ostringstream s;
      s << "no valid decreasing step after " << opt.max_line_search_steps << " halvings at iteration "
        << R.iterations + 1 << " (max|K-Kbar| = " << at.err << ")";
      R.message = s.str();
      break;
    }
    std::swap(at, trial);
    n_degenerate = 0;  // accepted trials have none
    ++R.iterations;
    R.error_history.push_back(at.err);
    R.step_history.push_back(step);
    if (opt.progress) {
      char line[200];
      std::snprintf(line, sizeof line, "%s iteration %3d: max|K-Kbar| = %.3e, step %.3g", P.label.c_str(),
                    R.iterations, at.err, step);
      opt.progress->line(line);
    }
    if (stalled(opt, R, at.err)) {
      R.stop = CurvatureFlowStop::stalled;
      break;
    }
  }
  R.max_curvature_error = at.err;
  R.ok = R.stop == CurvatureFlowStop::converged && at.err < opt.tolerance;
  if (R.message.empty()) {
    std::ostringstream s;
    s << to_string(R.stop) << ": max|K-Kbar| = " << at.err << " (tolerance " << opt.tolerance << ") after "
      << R.iterations << " iterations";
    R.message = s.str();
  }
  R.u = std::move(at.u);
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
