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
#include <utility>

namespace msp {
namespace {


// The Newton system: the cotan Laplacian with the rows and columns of the pinned vertices (the
// fixed vertices, or the gauge vertex when none is fixed) replaced by the identity, so that
// their u stays put; lower triangle, compressed column storage. The pattern is built once per
// connectivity; fill() only rewrites values (no allocation).
class CotanSystem {
 public:
  // Pattern = the edges of tri between free vertices (loops left out). After flips the old
  // analysis is kept if every edge still has an entry (covers()). The diamond diagonals are
  // not added to the pattern (so that most flips would stay inside it): the fill makes the
  // numeric factorisation much slower (docs/benchmarks.md).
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
// has grown by more than 25 %, and only then orders again. METIS saves factorisation flops
// against AMD but an ordering costs about two factorisations (docs/benchmarks.md), so it pays
// only because it is not redone at every pattern change.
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
    // poor); the later ones, which then stay, get the better of AMD and METIS.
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
    case RicciFlowStop::flip_limit: return "flip_limit";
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

namespace {

//! The checks of vertex_scaling_flow's \throw list that do not need the target's sum.
void check_flow_inputs(const IntrinsicTriangulation& input, const std::vector<double>& target_curvature,
                       const RicciFlowOptions& opt) {
  std::string why;
  if (!opt.is_valid(&why)) throw InvalidInput("Ricci flow options: " + why);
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
}

//! The target that is solved for (RicciFlowResult::target_curvature); sets
//! R.gauss_bonnet_residual. \throw InvalidInput as vertex_scaling_flow says.
std::vector<double> solved_target(const IntrinsicTriangulation& input, const std::vector<double>& target_curvature,
                                  const std::vector<char>& fixed, bool any_fixed, RicciFlowResult& R) {
  const int nv = input.n_vertices();
  std::vector<double> target = target_curvature;
  if (any_fixed) {
    for (int v = 0; v < nv; ++v) {
      if (fixed[v]) target[v] = 0.0;  // unused; keeps target_angle_sums finite
    }
    return target;
  }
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
    const double shift = (neumaier_total(target) - two_pi_chi) / nv;
    for (double& k : target) k -= shift;
  }
  return target;
}

//! max |K − K̄| and ‖K − K̄‖₂ over the free vertices (+inf if any is not finite).
double free_error(const std::vector<double>& g, const std::vector<char>& fixed, double* norm2) {
  double m = 0.0;
  NeumaierSum s2;
  for (std::size_t v = 0; v < g.size(); ++v) {
    if (fixed[v]) continue;
    if (!std::isfinite(g[v])) {
      *norm2 = std::numeric_limits<double>::infinity();
      return std::numeric_limits<double>::infinity();
    }
    m = std::max(m, std::abs(g[v]));
    s2.add(g[v] * g[v]);
  }
  *norm2 = std::sqrt(s2.value());
  return m;
}

//! A point of the flow: u with the gradient K − K̄ and the cotangents at u, and its errors.
struct FlowPoint {
  std::vector<double> u, grad, cot;
  VertexScalingEvaluation ev;
  double err = 0.0, gnorm = 0.0;  //!< free_error: max and 2-norm
};

//! The Newton direction's state across iterations: the system's pattern and analysis, and the
//! flip count at the last pattern check.
class NewtonDirection {
 public:
  //! dir solves ∇²E dir = −(∇E − mean_grad) with the pinned vertices held; false if CHOLMOD
  //! fails or dir is not finite.
  bool compute(const IntrinsicTriangulation& tri, const std::vector<char>& pinned, const FlowPoint& at,
               double mean_grad, Eigen::VectorXd& rhs, Eigen::VectorXd& dir, RicciFlowResult& R) {
    auto t = Clock::now();
    bool analyse = !analysed_;
    if (!analysed_) {
      system_.build_pattern(tri, pinned);
    } else if (R.n_flips != pattern_flips_ && !system_.covers(tri)) {
      system_.build_pattern(tri, pinned);
      analyse = true;
    }
    pattern_flips_ = R.n_flips;
    system_.fill(tri, at.cot);
    R.timings.assemble += seconds_since(t);
    bool ok = true;
    if (analyse) {
      t = Clock::now();
      ok = solver_.analyse(system_.matrix());
      R.timings.analyse += seconds_since(t);
      ++R.n_analyses;
      analysed_ = ok;
    }
    if (ok) {
      t = Clock::now();
      ok = solver_.factorize(system_.matrix());
      ++R.n_factorizations;
      R.timings.factorize += seconds_since(t);
    }
    if (ok) {
      t = Clock::now();
      for (int v = 0; v < tri.n_vertices(); ++v) rhs[v] = pinned[v] ? 0.0 : -(at.grad[v] - mean_grad);
      ok = solver_.solve(rhs, dir) && dir.allFinite();
      R.timings.solve += seconds_since(t);
    }
    return ok;
  }
  int n_orderings() const { return solver_.n_orderings; }

 private:
  CotanSystem system_;
  NewtonSolver solver_;
  bool analysed_ = false;
  std::size_t pattern_flips_ = 0;
};

//! One vertex scaling solve: the triangulation being flipped, the current and trial points, and
//! the Newton state; writes its counters, timings and stop reason into R.
class VertexScalingSolve {
 public:
  //! fixed: per vertex, u held (RicciFlowOptions::fixed_vertices); gauge: the vertex pinned
  //! when none is fixed, −1 otherwise; theta: the target angle sums.
  VertexScalingSolve(const IntrinsicTriangulation& input, const RicciFlowOptions& opt, std::vector<char> fixed, int gauge,
                     std::vector<double> theta, RicciFlowResult& R)
      : opt_(opt), R_(R), nv_(input.n_vertices()), fixed_(std::move(fixed)), pinned_(fixed_), gauge_(gauge),
        theta_(std::move(theta)), tri_(input), rhs_(nv_), dir_(nv_) {
    if (gauge_ >= 0) pinned_[gauge_] = 1;  // pinned in the Newton system: the fixed vertices, or the gauge
    tri_.absorb_conformal_factors();
    current_.u = opt.initial_u.empty() ? std::vector<double>(nv_, 0.0) : opt.initial_u;
    trial_.u.resize(nv_);
    tri_.set_conformal_factors(current_.u);
  }

  //! Iterates until the tolerance is met, the budget is spent or the line search fails.
  void run() {
    flip();
    evaluate(current_);
    R_.error_history.push_back(current_.err);
    if (!opt_.use_delaunay_flips && current_.ev.n_degenerate_faces > 0) {
      R_.stop = RicciFlowStop::invalid_triangles;
      R_.message = std::to_string(current_.ev.n_degenerate_faces) +
                   " faces of the start metric violate the triangle inequality (enable use_delaunay_flips)";
      return;
    }
    for (;;) {
      if (current_.err < opt_.tolerance) {
        R_.stop = RicciFlowStop::converged;
        return;
      }
      if (R_.iterations >= opt_.max_iterations) {
        R_.stop = RicciFlowStop::max_iterations;
        return;
      }
      // Without fixed vertices the Hessian's kernel is the constants and Σ ∇E = 0 in exact
      // arithmetic; its rounding (~n eps) is removed from the right-hand side so that the pinned
      // solve is consistent and the residual is spread over all vertices, not left at the gauge.
      const double mean_grad = gauge_ >= 0 ? neumaier_total(current_.grad) / nv_ : 0.0;
      const double slope = direction(mean_grad);
      double step = 1.0;
      if (!line_search(slope, step)) {
        stop_line_search_failed();
        return;
      }
      std::swap(current_, trial_);
      ++R_.iterations;
      R_.error_history.push_back(current_.err);
      if (opt_.progress) {
        char line[160];
        std::snprintf(line, sizeof line, "flow iteration %3d: max|K-Kbar| = %.3e, step %.3g, flips %zu", R_.iterations,
                      current_.err, step, R_.n_flips);
        opt_.progress->line(line);
      }
    }
  }

  //! run(), with the flip cap of flip_to_delaunay reported as RicciFlowStop::flip_limit at the
  //! last accepted point (its conformal factors restored on the flipped triangulation).
  void run_within_flip_limit() {
    try {
      run();
    } catch (const FlipLimitReached& e) {
      tri_.set_conformal_factors(current_.u);
      R_.stop = RicciFlowStop::flip_limit;
      R_.message = e.what();
    }
  }

  //! Moves the final metric and the solve's summary into R.
  void finish() {
    const double err = current_.err;
    R_.max_curvature_error = err;
    R_.ok = R_.stop == RicciFlowStop::converged && err < opt_.tolerance;
    if (R_.message.empty()) {
      std::ostringstream s;
      s << to_string(R_.stop) << ": max|K-Kbar| = " << err << " (tolerance " << opt_.tolerance << ") after "
        << R_.iterations << " iterations";
      R_.message = s.str();
    }
    R_.n_orderings = newton_.n_orderings();
    R_.u = current_.u;
    R_.edge_lengths = tri_.edge_lengths();
    R_.triangulation = std::move(tri_);
  }

 private:
  void flip() {
    if (!opt_.use_delaunay_flips) return;
    const auto t = Clock::now();
    R_.n_flips += tri_.flip_to_delaunay(FlipKind::ptolemy).flips;
    R_.timings.delaunay += seconds_since(t);
  }

  //! p's gradient, cotangents and errors at the triangulation's current u.
  void evaluate(FlowPoint& p) {
    const auto t = Clock::now();
    p.ev = evaluate_vertex_scaling(tri_, theta_, true, p.grad, &p.cot);
    R_.timings.evaluate += seconds_since(t);
    p.err = free_error(p.grad, fixed_, &p.gnorm);
  }

  //! dir_ (Newton, or the gradient where Newton is off or fails) and its slope ∇E·dir_ < 0.
  double direction(double mean_grad) {
    bool newton = opt_.method == RicciFlowMethod::newton;
    if (newton && !newton_.compute(tri_, pinned_, current_, mean_grad, rhs_, dir_, R_)) {
      newton = false;
      ++R_.n_solver_fallbacks;
    }
    const std::vector<double>& grad = current_.grad;
    if (!newton) {
      const double eps = opt_.method == RicciFlowMethod::gradient ? opt_.gradient_step : 1.0;
      for (int v = 0; v < nv_; ++v) dir_[v] = pinned_[v] ? 0.0 : -eps * (grad[v] - mean_grad);
    }
    double slope = 0.0;
    for (int v = 0; v < nv_; ++v) slope += grad[v] * dir_[v];
    if (!(slope < 0.0)) {  // not a descent direction (cannot happen for PD systems): steepest descent
      for (int v = 0; v < nv_; ++v) dir_[v] = pinned_[v] ? 0.0 : -grad[v];
      slope = 0.0;
      for (int v = 0; v < nv_; ++v) slope += grad[v] * dir_[v];
    }
    return slope;
  }

  //! Backtracking from step = 1 by halving (accept_line_search_step); true with the accepted
  //! point in trial_ and its length in step.
  bool line_search(double slope, double& step) {
    const LineSearchPoint current{current_.ev.energy, current_.ev.energy_rounding, current_.gnorm};
    for (int ls = 0; ls < opt_.max_line_search_steps; ++ls, step *= 0.5) {
      for (int v = 0; v < nv_; ++v) trial_.u[v] = current_.u[v] + step * dir_[v];
      tri_.set_conformal_factors(trial_.u);
      flip();
      evaluate(trial_);
      const bool valid = opt_.use_delaunay_flips || trial_.ev.n_degenerate_faces == 0;
      const LineSearchPoint trial{trial_.ev.energy, trial_.ev.energy_rounding, trial_.gnorm};
      if (valid && std::isfinite(trial_.err) && accept_line_search_step(current, trial, step, slope, opt_.armijo))
        return true;
      ++R_.n_step_halvings;
    }
    return false;
  }

  //! Back to the current point (re-evaluated on its own triangulation), with the reason.
  void stop_line_search_failed() {
    tri_.set_conformal_factors(current_.u);
    flip();
    evaluate(current_);
    R_.stop = RicciFlowStop::line_search_failed;
    std::ostringstream s;
    s << "no step decreased the energy (or, below its rounding " << current_.ev.energy_rounding
      << ", the gradient norm) after " << opt_.max_line_search_steps << " halvings; max|K-Kbar| = " << current_.err;
    R_.message = s.str();
  }

  const RicciFlowOptions& opt_;
  RicciFlowResult& R_;
  const int nv_;
  const std::vector<char> fixed_;
  std::vector<char> pinned_;
  const int gauge_;
  const std::vector<double> theta_;
  IntrinsicTriangulation tri_;
  FlowPoint current_, trial_;
  Eigen::VectorXd rhs_, dir_;
  NewtonDirection newton_;
};

}  // namespace

RicciFlowResult vertex_scaling_flow(const IntrinsicTriangulation& input, const std::vector<double>& target_curvature,
                                    const RicciFlowOptions& opt) {
  const auto t_total = Clock::now();
  check_flow_inputs(input, target_curvature, opt);
  RicciFlowResult R;
  const auto t0 = Clock::now();
  const int nv = input.n_vertices();
  const bool any_fixed = std::find(opt.fixed_vertices.begin(), opt.fixed_vertices.end(), 1) != opt.fixed_vertices.end();
  std::vector<char> fixed(nv, 0);
  for (int v = 0; v < nv; ++v) fixed[v] = any_fixed && opt.fixed_vertices[v] != 0 ? 1 : 0;
  const int gauge = any_fixed ? -1 : (opt.gauge_vertex >= 0 ? opt.gauge_vertex : 0);
  R.target_curvature = solved_target(input, target_curvature, fixed, any_fixed, R);
  VertexScalingSolve solve(input, opt, std::move(fixed), gauge, target_angle_sums(input, R.target_curvature), R);
  R.timings.setup += seconds_since(t0);
  solve.run_within_flip_limit();
  solve.finish();
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
