#include "atlas/ricci_flow.h"

#include "io/tolerances.h"
#include "atlas/vertex_scaling_energy.h"
#include "io/errors.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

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

// The Newton system: the cotan Laplacian with the gauge vertex's row and column replaced by
// the identity (so u_gauge stays fixed), lower triangle, compressed column storage. The
// pattern is built once per connectivity; fill() only rewrites values (no allocation).
class CotanSystem {
 public:
  // Pattern = the edges of tri (loops and edges at the gauge vertex left out). After flips the
  // old analysis is kept if every edge still has an entry (covers()). Adding the diamond
  // diagonals to the pattern (so that most flips stay inside it) was measured: it tripled the
  // numeric factorisation time on a 100k-face mesh, so it is not done.
  void build_pattern(const IntrinsicTriangulation& tri, int gauge) {
    const int nv = tri.n_vertices();
    gauge_ = gauge;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(nv + tri.n_edges());
    for (int v = 0; v < nv; ++v) trip.emplace_back(v, v, 1.0);
    auto add = [&](int i, int j) {
      if (i != j && i != gauge && j != gauge) trip.emplace_back(std::max(i, j), std::min(i, j), 1.0);
    };
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e);
      add(tri.tail(h), tri.head(h));
    }
    A_.resize(nv, nv);
    A_.setFromTriplets(trip.begin(), trip.end());
    A_.makeCompressed();
    diag_slot_.resize(nv);
    for (int v = 0; v < nv; ++v) diag_slot_[v] = slot(v, v);
    covers(tri);
  }

  // Maps every edge of tri to its entry; false if some edge is not in the analysed pattern.
  bool covers(const IntrinsicTriangulation& tri) {
    edge_slot_.resize(tri.n_edges());
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e);
      const int i = tri.tail(h), j = tri.head(h);
      if (i == j || i == gauge_ || j == gauge_) {
        edge_slot_[e] = -1;
        continue;
      }
      edge_slot_[e] = slot(std::max(i, j), std::min(i, j));
      if (edge_slot_[e] < 0) return false;
    }
    return true;
  }

  // Hessian of SSP 2008 Eq. (10): w_ij = ½ (cot α + cot β) per edge, L_ii = Σ w_ij.
  void fill(const IntrinsicTriangulation& tri, const std::vector<double>& cot) {
    double* val = A_.valuePtr();
    std::fill(val, val + A_.nonZeros(), 0.0);
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e), t = tri.twin(h);
      const int i = tri.tail(h), j = tri.head(h);
      if (i == j) continue;
      const double w = 0.5 * (cot[h] + (t >= 0 ? cot[t] : 0.0));
      if (edge_slot_[e] >= 0) val[edge_slot_[e]] -= w;
      val[diag_slot_[i]] += w;
      val[diag_slot_[j]] += w;
    }
    val[diag_slot_[gauge_]] = 1.0;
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
  std::vector<int> edge_slot_, diag_slot_;
  int gauge_ = 0;
};

}  // namespace

std::string to_string(RicciFlowStop stop) {
  switch (stop) {
    case RicciFlowStop::converged: return "converged";
    case RicciFlowStop::max_iterations: return "max_iterations";
    case RicciFlowStop::line_search_failed: return "line_search_failed";
    case RicciFlowStop::invalid_triangles: return "invalid_triangles";
  }
  return "unknown";
}

bool RicciFlowOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return fail("tolerance must be positive and finite");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(gradient_step > 0.0) || !std::isfinite(gradient_step)) return fail("gradient_step must be positive");
  if (max_line_search_steps < 1) return fail("max_line_search_steps must be >= 1");
  if (!(armijo > 0.0 && armijo < 0.5)) return fail("armijo must be in (0, 0.5)");
  if (gauge_vertex < -1) return fail("gauge_vertex must be -1 or a vertex index");
  for (double x : initial_u) {
    if (!std::isfinite(x)) return fail("initial_u contains a non-finite value");
  }
  return true;
}

std::string RicciFlowResult::brief_report() const {
  std::ostringstream s;
  s << "vertex scaling flow: " << to_string(stop) << " after " << iterations << " iterations, max|K-Kbar| = "
    << max_curvature_error << ", " << n_flips << " flips, " << n_factorizations << " factorizations ("
    << n_analyses << " analyses), " << timings.total << " s";
  return s.str();
}

RicciFlowResult vertex_scaling_flow(const IntrinsicTriangulation& input, const std::vector<double>& target_curvature,
                                    const RicciFlowOptions& opt) {
  const auto t_total = Clock::now();
  std::string why;
  if (!opt.is_valid(&why)) throw InvalidInput("Ricci flow options: " + why);
  RicciFlowResult R;
  auto t0 = Clock::now();
  const int nv = input.n_vertices();
  if (opt.gauge_vertex >= nv) throw InvalidInput("gauge_vertex " + std::to_string(opt.gauge_vertex) + " >= " + std::to_string(nv) + " vertices");
  if (!opt.initial_u.empty() && static_cast<int>(opt.initial_u.size()) != nv) {
    throw InvalidInput("initial_u has " + std::to_string(opt.initial_u.size()) + " values for " + std::to_string(nv) + " vertices");
  }
  const std::vector<double> theta_given = target_angle_sums(input, target_curvature);
  double sum = 0.0;
  for (double k : target_curvature) sum += k;
  R.gauss_bonnet_residual = sum - 2.0 * std::numbers::pi * input.euler_characteristic();
  if (!(std::abs(R.gauss_bonnet_residual) <= tolerance::gauss_bonnet)) {
    std::ostringstream s;
    s.precision(17);
    s << "target curvatures violate Gauss-Bonnet: sum = " << sum << ", 2*pi*chi = "
      << 2.0 * std::numbers::pi * input.euler_characteristic() << " (chi = " << input.euler_characteristic()
      << "), residual " << R.gauss_bonnet_residual << " exceeds " << tolerance::gauss_bonnet;
    throw InvalidInput(s.str());
  }
  const int gauge = opt.gauge_vertex >= 0 ? opt.gauge_vertex : 0;
  // The admitted residual (≤ 1e-9) is spread evenly: K̄'_i = K̄_i − δ/n, so that Σ K̄' = 2πχ
  // and the target is attainable; errors are measured against the caller's K̄ (g_i − δ/n).
  const double shift = R.gauss_bonnet_residual / nv;
  std::vector<double> theta = theta_given;
  for (double& x : theta) x += shift;
  auto error_of = [&](const std::vector<double>& g) {
    double m = 0.0;
    for (double x : g) {
      if (!std::isfinite(x)) return std::numeric_limits<double>::infinity();
      m = std::max(m, std::abs(x - shift));
    }
    return m;
  };

  IntrinsicTriangulation tri = input;
  tri.absorb_conformal_factors();
  std::vector<double> u = opt.initial_u.empty() ? std::vector<double>(nv, 0.0) : opt.initial_u;
  std::vector<double> u_trial(nv), grad, grad_trial, cot, cot_trial;
  Eigen::VectorXd rhs(nv), dir(nv);
  tri.set_conformal_factors(u);
  R.timings.setup += seconds_since(t0);

  std::size_t pattern_flips = 0;  // flip count at the last analysis
  auto flip = [&]() {
    if (!opt.use_delaunay_flips) return;
    const auto t = Clock::now();
    R.n_flips += tri.flip_to_delaunay(FlipKind::ptolemy).flips;
    R.timings.delaunay += seconds_since(t);
  };
  auto evaluate = [&](std::vector<double>& g, std::vector<double>& c) {
    const auto t = Clock::now();
    const VertexScalingEvaluation ev = evaluate_vertex_scaling(tri, theta, true, g, &c);
    R.timings.evaluate += seconds_since(t);
    return ev;
  };

  flip();
  VertexScalingEvaluation ev = evaluate(grad, cot);
  double err = error_of(grad);
  R.error_history.push_back(err);
  if (!opt.use_delaunay_flips && ev.n_degenerate_faces > 0) {
    R.stop = RicciFlowStop::invalid_triangles;
    R.message = std::to_string(ev.n_degenerate_faces) +
                " faces of the start metric violate the triangle inequality (enable use_delaunay_flips)";
  }

  CotanSystem system;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver;
  bool analysed = false;

  while (R.stop != RicciFlowStop::invalid_triangles) {
    if (err < opt.tolerance) {
      R.stop = RicciFlowStop::converged;
      break;
    }
    if (R.iterations >= opt.max_iterations) {
      R.stop = RicciFlowStop::max_iterations;
      break;
    }
    // ---- direction ----
    bool newton = opt.method == RicciFlowMethod::newton;
    if (newton) {
      auto t = Clock::now();
      bool analyse = !analysed;
      if (!analysed) {
        system.build_pattern(tri, gauge);
      } else if (R.n_flips != pattern_flips && !system.covers(tri)) {
        system.build_pattern(tri, gauge);
        analyse = true;
      }
      pattern_flips = R.n_flips;
      system.fill(tri, cot);
      R.timings.assemble += seconds_since(t);
      if (analyse) {
        t = Clock::now();
        solver.analyzePattern(system.matrix());
        R.timings.analyse += seconds_since(t);
        ++R.n_analyses;
        analysed = true;
      }
      t = Clock::now();
      solver.factorize(system.matrix());
      ++R.n_factorizations;
      R.timings.factorize += seconds_since(t);
      if (solver.info() == Eigen::Success) {
        t = Clock::now();
        for (int v = 0; v < nv; ++v) rhs[v] = -grad[v];
        rhs[gauge] = 0.0;
        dir = solver.solve(rhs);
        R.timings.solve += seconds_since(t);
        if (solver.info() != Eigen::Success || !dir.allFinite()) newton = false;
      } else {
        newton = false;
      }
      if (!newton) ++R.n_solver_fallbacks;
    }
    if (!newton) {
      const double eps = opt.method == RicciFlowMethod::gradient ? opt.gradient_step : 1.0;
      for (int v = 0; v < nv; ++v) dir[v] = -eps * grad[v];
      dir[gauge] = 0.0;
    }
    double slope = 0.0;
    for (int v = 0; v < nv; ++v) slope += grad[v] * dir[v];
    if (!(slope < 0.0)) {  // not a descent direction (cannot happen for PD systems): steepest descent
      for (int v = 0; v < nv; ++v) dir[v] = -grad[v];
      dir[gauge] = 0.0;
      slope = 0.0;
      for (int v = 0; v < nv; ++v) slope += grad[v] * dir[v];
    }
    // ---- backtracking line search on the convex energy (Armijo) ----
    double step = 1.0;
    bool accepted = false;
    VertexScalingEvaluation ev_trial;
    double err_trial = 0.0;
    for (int ls = 0; ls < opt.max_line_search_steps; ++ls, step *= 0.5) {
      for (int v = 0; v < nv; ++v) u_trial[v] = u[v] + step * dir[v];
      tri.set_conformal_factors(u_trial);
      flip();
      ev_trial = evaluate(grad_trial, cot_trial);
      err_trial = error_of(grad_trial);
      const double de = ev_trial.energy - ev.energy;
      const bool finite = std::isfinite(ev_trial.energy) && std::isfinite(err_trial);
      const bool valid = opt.use_delaunay_flips || ev_trial.n_degenerate_faces == 0;
      // Armijo, or — once the decrease is below the energy's rounding error — a smaller gradient.
      const bool decrease = de <= opt.armijo * step * slope ||
                            (de <= ev.energy_rounding + ev_trial.energy_rounding && err_trial < err);
      if (finite && valid && decrease) {
        accepted = true;
        break;
      }
      ++R.n_step_halvings;
    }
    if (!accepted) {
      tri.set_conformal_factors(u);
      flip();
      ev = evaluate(grad, cot);
      err = error_of(grad);
      R.stop = RicciFlowStop::line_search_failed;
      R.message = "no step decreased the energy after " + std::to_string(opt.max_line_search_steps) + " halvings";
      break;
    }
    u.swap(u_trial);
    grad.swap(grad_trial);
    cot.swap(cot_trial);
    ev = ev_trial;
    err = err_trial;
    ++R.iterations;
    R.error_history.push_back(err);
    if (opt.progress) {
      char line[160];
      std::snprintf(line, sizeof line, "flow iteration %3d: max|K-Kbar| = %.3e, step %.3g, flips %zu", R.iterations,
                    err, step, R.n_flips);
      opt.progress->line(line);
    }
  }
  R.max_curvature_error = err;
  R.converged = R.stop == RicciFlowStop::converged && err < opt.tolerance;
  if (R.message.empty()) {
    std::ostringstream s;
    s << to_string(R.stop) << ": max|K-Kbar| = " << err << " (tolerance " << opt.tolerance << ") after "
      << R.iterations << " iterations";
    R.message = s.str();
  }
  R.u = u;
  R.edge_lengths = tri.edge_lengths();
  R.triangulation = std::move(tri);
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
