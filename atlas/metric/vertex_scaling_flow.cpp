#include "msp/atlas/metric/vertex_scaling_flow.h"

#include "msp/core/stopwatch.h"

#include "msp/core/tolerances.h"
#include "msp/atlas/metric/vertex_scaling_energy.h"
#include "msp/core/errors.h"

#include <Eigen/Sparse>
#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

namespace msp {
namespace {


// The Newton system: the cotan Laplacian with the rows and columns of the pinned vertices (the
// fixed vertices, or the gauge vertex when none is fixed) replaced by the identity, so that
// their u stays put; lower triangle, compressed column storage. The pattern is built once per
// connectivity; fill() only rewrites values (no allocation).
class CotanSystem {
 public:
  // Pattern = the edges of tri between free vertices (loops left out). After flips the old
  // analysis is kept if every edge still has an entry (covers()). Adding the diamond
  // diagonals to the pattern (so that most flips stay inside it) was measured: it tripled the
  // numeric factorisation time on a 100k-face mesh, so it is not done.
  void build_pattern(const IntrinsicTriangulation& tri, const std::vector<char>& pinned) {
    const int nv = tri.n_vertices();
    pinned_ = &pinned;
    trip_.clear();
    trip_.reserve(static_cast<std::size_t>(nv) + tri.n_edges());
    for (int v = 0; v < nv; ++v) trip_.emplace_back(v, v, 1.0);
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e);
      const int i = tri.tail(h), j = tri.head(h);
      if (i != j && !pinned[i] && !pinned[j]) trip_.emplace_back(std::max(i, j), std::min(i, j), 1.0);
    }
    A_.resize(nv, nv);
    A_.setFromTriplets(trip_.begin(), trip_.end());
    A_.makeCompressed();
    diag_slot_.resize(nv);
    for (int v = 0; v < nv; ++v) diag_slot_[v] = slot(v, v);
    covers(tri);
  }

  // Maps every edge of tri to its entry; false if some edge is not in the analysed pattern.
  bool covers(const IntrinsicTriangulation& tri) {
    const std::vector<char>& pinned = *pinned_;
    edge_slot_.resize(tri.n_edges());
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e);
      const int i = tri.tail(h), j = tri.head(h);
      if (i == j || pinned[i] || pinned[j]) {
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
    const std::vector<char>& pinned = *pinned_;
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
    for (int v = 0; v < tri.n_vertices(); ++v) {
      if (pinned[v]) val[diag_slot_[v]] = 1.0;
    }
  }

  Eigen::SparseMatrix<double>& matrix() { return A_; }

 private:
  int slot(int row, int col) const {
    const int* inner = A_.innerIndexPtr();
    const int* begin = inner + A_.outerIndexPtr()[col];
    const int* end = inner + A_.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return (it != end && *it == row) ? static_cast<int>(it - inner) : -1;
  }

  Eigen::SparseMatrix<double> A_;
  std::vector<Eigen::Triplet<double>> trip_;
  std::vector<int> edge_slot_, diag_slot_;
  const std::vector<char>* pinned_ = nullptr;
};

// Supernodal Cholesky of the Newton system through CHOLMOD's C interface (Eigen's wrapper
// cannot pass a permutation). A fill-reducing ordering is kept across analyses: after flips
// change the pattern, the analysis reuses the permutation (symbolic work only) unless the fill
// has grown by more than 25 %, and only then orders again. Measured on the 10⁵-face genus-2
// cases: METIS halves the factorisation flops against AMD but costs ~0.3 s per ordering (about
// two factorisations), so it pays only because it is not redone at every pattern change.
class NewtonSolver {
 public:
  NewtonSolver() {
    cholmod_start(&c_);
    c_.supernodal = CHOLMOD_SUPERNODAL;
    c_.final_asis = 1;
    c_.quick_return_if_not_posdef = 1;
  }
  ~NewtonSolver() {
    if (L_) cholmod_free_factor(&L_, &c_);
    if (x_) cholmod_free_dense(&x_, &c_);
    if (y_) cholmod_free_dense(&y_, &c_);
    if (e_) cholmod_free_dense(&e_, &c_);
    cholmod_finish(&c_);
  }
  NewtonSolver(const NewtonSolver&) = delete;
  NewtonSolver& operator=(const NewtonSolver&) = delete;

  // Symbolic analysis; returns false if CHOLMOD failed.
  bool analyse(Eigen::SparseMatrix<double>& A) {
    cholmod_sparse S = view(A);
    if (L_) cholmod_free_factor(&L_, &c_);
    if (!perm_.empty()) {
      c_.nmethods = 1;
      c_.method[0].ordering = CHOLMOD_GIVEN;
      L_ = cholmod_analyze_p(&S, perm_.data(), nullptr, 0, &c_);
      if (L_ && c_.lnz <= 1.25 * ordered_lnz_) return true;
      if (L_) cholmod_free_factor(&L_, &c_);
    }
    // The first pattern (u = 0) often changes wholesale in the first steps (a cone's star grows
    // by hundreds of edges), so it gets CHOLMOD's default (AMD; METIS too if AMD's fill looks
    // poor, as on 10⁶ faces); the later ones, which then stay, get the better of AMD and METIS.
    if (n_orderings == 0) {
      c_.nmethods = 0;
    } else {
      c_.nmethods = 2;
      c_.method[0].ordering = CHOLMOD_AMD;
      c_.method[1].ordering = CHOLMOD_METIS;
    }
    L_ = cholmod_analyze(&S, &c_);
    if (!L_) return false;
    const int* p = static_cast<const int*>(L_->Perm);
    perm_.assign(p, p + A.rows());
    ordered_lnz_ = c_.lnz;
    ++n_orderings;
    return true;
  }
  // Numeric factorisation; false if the matrix is not positive definite (or CHOLMOD failed).
  bool factorize(Eigen::SparseMatrix<double>& A) {
    cholmod_sparse S = view(A);
    return L_ && cholmod_factorize(&S, L_, &c_) && c_.status == CHOLMOD_OK && L_->minor == L_->n;
  }
  // x = A⁻¹ b; false on failure.
  bool solve(Eigen::VectorXd& b, Eigen::VectorXd& x) {
    cholmod_dense B;
    B.nrow = static_cast<std::size_t>(b.size());
    B.ncol = 1;
    B.nzmax = B.nrow;
    B.d = B.nrow;
    B.x = b.data();
    B.z = nullptr;
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, L_, &B, nullptr, &x_, nullptr, &y_, &e_, &c_)) return false;
    x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x_->x), b.size());
    return true;
  }
  int n_orderings = 0;  // full (AMD/METIS) orderings done

 private:
  static cholmod_sparse view(Eigen::SparseMatrix<double>& A) {  // lower triangle, compressed
    cholmod_sparse S;
    S.nrow = static_cast<std::size_t>(A.rows());
    S.ncol = static_cast<std::size_t>(A.cols());
    S.nzmax = static_cast<std::size_t>(A.nonZeros());
    S.p = A.outerIndexPtr();
    S.i = A.innerIndexPtr();
    S.nz = nullptr;
    S.x = A.valuePtr();
    S.z = nullptr;
    S.stype = -1;
    S.itype = CHOLMOD_INT;
    S.xtype = CHOLMOD_REAL;
    S.dtype = CHOLMOD_DOUBLE;
    S.sorted = 1;
    S.packed = 1;
    return S;
  }
  cholmod_common c_{};
  cholmod_factor* L_ = nullptr;
  cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;
  std::vector<int> perm_;
  double ordered_lnz_ = 0.0;
};

double neumaier_total(const std::vector<double>& x) {
  NeumaierSum s;
  for (double v : x) s.add(v);
  return s.value();
}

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
  if (!FlowControl::is_valid(why)) return false;
  for (char c : fixed_vertices)
    if (c != 0 && c != 1) {
      if (why) *why = "fixed_vertices entries must be 0 or 1";
      return false;
    }
  return true;
}

bool accept_line_search_step(const LineSearchPoint& current, const LineSearchPoint& trial, double step, double slope,
                             double armijo) {
  if (!std::isfinite(trial.energy) || !std::isfinite(trial.gradient_norm) || !std::isfinite(trial.energy_rounding)) {
    return false;
  }
  const double de = trial.energy - current.energy;
  if (de <= armijo * step * slope) return true;
  const double noise = current.energy_rounding + trial.energy_rounding;
  const double predicted = step * std::abs(slope);
  return predicted <= 4.0 * noise && de <= noise && trial.gradient_norm < current.gradient_norm;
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
  if (!opt.fixed_vertices.empty() && static_cast<int>(opt.fixed_vertices.size()) != nv) {
    throw InvalidInput("fixed_vertices has " + std::to_string(opt.fixed_vertices.size()) + " entries for " +
                       std::to_string(nv) + " vertices");
  }
  if (static_cast<int>(target_curvature.size()) != nv) {
    throw InvalidInput("target curvatures: " + std::to_string(target_curvature.size()) + " values for " +
                       std::to_string(nv) + " vertices");
  }
  const bool any_fixed = std::find(opt.fixed_vertices.begin(), opt.fixed_vertices.end(), 1) != opt.fixed_vertices.end();
  auto is_fixed = [&](int v) { return any_fixed && opt.fixed_vertices[v] != 0; };
  // Pinned in the Newton system: the fixed vertices, or the gauge vertex.
  const int gauge = any_fixed ? -1 : (opt.gauge_vertex >= 0 ? opt.gauge_vertex : 0);
  std::vector<char> pinned(nv, 0);
  for (int v = 0; v < nv; ++v) pinned[v] = is_fixed(v) ? 1 : 0;
  if (gauge >= 0) pinned[gauge] = 1;

  // ---- the target that is solved for ----
  R.target_curvature = target_curvature;
  if (any_fixed) {
    for (int v = 0; v < nv; ++v) {
      if (is_fixed(v)) R.target_curvature[v] = 0.0;  // unused; keeps target_angle_sums finite
    }
  } else {
    const double two_pi_chi = 2.0 * std::numbers::pi * input.euler_characteristic();
    for (int v = 0; v < nv; ++v) {
      if (!std::isfinite(target_curvature[v])) {
        throw InvalidInput("target curvature of vertex " + std::to_string(v) + " is not finite");
      }
    }
    const double sum = neumaier_total(target_curvature);
    R.gauss_bonnet_residual = sum - two_pi_chi;
    if (!(std::abs(R.gauss_bonnet_residual) <= tolerance::gauss_bonnet)) {
      std::ostringstream s;
      s.precision(17);
      s << "target curvatures violate Gauss-Bonnet: sum = " << sum << ", 2*pi*chi = " << two_pi_chi
        << " (chi = " << input.euler_characteristic() << "), residual " << R.gauss_bonnet_residual << " exceeds "
        << tolerance::gauss_bonnet;
      throw InvalidInput(s.str());
    }
    // Project onto Σ K̄ = 2πχ: the admitted residual spread evenly (twice, the second pass
    // removes the rounding of the first). Left in, it would end up at the gauge vertex and make
    // a tolerance below |residual| unreachable.
    for (int pass = 0; pass < 2; ++pass) {
      const double shift = (neumaier_total(R.target_curvature) - two_pi_chi) / nv;
      for (double& k : R.target_curvature) k -= shift;
    }
  }
  const std::vector<double> theta = target_angle_sums(input, R.target_curvature);
  // max |K − K̄| and ‖K − K̄‖₂ over the free vertices (+inf if any is not finite).
  auto error_of = [&](const std::vector<double>& g, double* norm2) {
    double m = 0.0;
    NeumaierSum s2;
    for (int v = 0; v < nv; ++v) {
      if (is_fixed(v)) continue;
      if (!std::isfinite(g[v])) {
        *norm2 = std::numeric_limits<double>::infinity();
        return std::numeric_limits<double>::infinity();
      }
      m = std::max(m, std::abs(g[v]));
      s2.add(g[v] * g[v]);
    }
    *norm2 = std::sqrt(s2.value());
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
  double gnorm = 0.0;
  double err = error_of(grad, &gnorm);
  R.error_history.push_back(err);
  if (!opt.use_delaunay_flips && ev.n_degenerate_faces > 0) {
    R.stop = RicciFlowStop::invalid_triangles;
    R.message = std::to_string(ev.n_degenerate_faces) +
                " faces of the start metric violate the triangle inequality (enable use_delaunay_flips)";
  }

  CotanSystem system;
  NewtonSolver solver;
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
    // Without fixed vertices the Hessian's kernel is the constants and Σ ∇E = 0 in exact
    // arithmetic; its rounding (~n eps) is removed from the right-hand side so that the pinned
    // solve is consistent and the residual is spread over all vertices, not left at the gauge.
    const double mean_grad = gauge >= 0 ? neumaier_total(grad) / nv : 0.0;
    // ---- direction ----
    bool newton = opt.method == RicciFlowMethod::newton;
    if (newton) {
      auto t = Clock::now();
      bool analyse = !analysed;
      if (!analysed) {
        system.build_pattern(tri, pinned);
      } else if (R.n_flips != pattern_flips && !system.covers(tri)) {
        system.build_pattern(tri, pinned);
        analyse = true;
      }
      pattern_flips = R.n_flips;
      system.fill(tri, cot);
      R.timings.assemble += seconds_since(t);
      bool ok = true;
      if (analyse) {
        t = Clock::now();
        ok = solver.analyse(system.matrix());
        R.timings.analyse += seconds_since(t);
        ++R.n_analyses;
        analysed = ok;
      }
      if (ok) {
        t = Clock::now();
        ok = solver.factorize(system.matrix());
        ++R.n_factorizations;
        R.timings.factorize += seconds_since(t);
      }
      if (ok) {
        t = Clock::now();
        for (int v = 0; v < nv; ++v) rhs[v] = pinned[v] ? 0.0 : -(grad[v] - mean_grad);
        ok = solver.solve(rhs, dir) && dir.allFinite();
        R.timings.solve += seconds_since(t);
      }
      if (!ok) newton = false;
      if (!newton) ++R.n_solver_fallbacks;
    }
    if (!newton) {
      const double eps = opt.method == RicciFlowMethod::gradient ? opt.gradient_step : 1.0;
      for (int v = 0; v < nv; ++v) dir[v] = pinned[v] ? 0.0 : -eps * (grad[v] - mean_grad);
    }
    double slope = 0.0;
    for (int v = 0; v < nv; ++v) slope += grad[v] * dir[v];
    if (!(slope < 0.0)) {  // not a descent direction (cannot happen for PD systems): steepest descent
      for (int v = 0; v < nv; ++v) dir[v] = pinned[v] ? 0.0 : -grad[v];
      slope = 0.0;
      for (int v = 0; v < nv; ++v) slope += grad[v] * dir[v];
    }
    // ---- backtracking line search on the convex energy (accept_line_search_step) ----
    const LineSearchPoint current{ev.energy, ev.energy_rounding, gnorm};
    double step = 1.0;
    bool accepted = false;
    VertexScalingEvaluation ev_trial;
    double err_trial = 0.0, gnorm_trial = 0.0;
    for (int ls = 0; ls < opt.max_line_search_steps; ++ls, step *= 0.5) {
      for (int v = 0; v < nv; ++v) u_trial[v] = u[v] + step * dir[v];
      tri.set_conformal_factors(u_trial);
      flip();
      ev_trial = evaluate(grad_trial, cot_trial);
      err_trial = error_of(grad_trial, &gnorm_trial);
      const bool valid = opt.use_delaunay_flips || ev_trial.n_degenerate_faces == 0;
      const LineSearchPoint trial{ev_trial.energy, ev_trial.energy_rounding, gnorm_trial};
      if (valid && std::isfinite(err_trial) && accept_line_search_step(current, trial, step, slope, opt.armijo)) {
        accepted = true;
        break;
      }
      ++R.n_step_halvings;
    }
    if (!accepted) {
      tri.set_conformal_factors(u);
      flip();
      ev = evaluate(grad, cot);
      err = error_of(grad, &gnorm);
      R.stop = RicciFlowStop::line_search_failed;
      std::ostringstream s;
      s << "no step decreased the energy (or, below its rounding " << ev.energy_rounding
        << ", the gradient norm) after " << opt.max_line_search_steps << " halvings; max|K-Kbar| = " << err;
      R.message = s.str();
      break;
    }
    u.swap(u_trial);
    grad.swap(grad_trial);
    cot.swap(cot_trial);
    ev = ev_trial;
    err = err_trial;
    gnorm = gnorm_trial;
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
  R.n_orderings = solver.n_orderings;
  R.u = u;
  R.edge_lengths = tri.edge_lengths();
  R.triangulation = std::move(tri);
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
