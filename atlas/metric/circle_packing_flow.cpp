#include "msp/atlas/metric/circle_packing_flow.h"

#include "msp/core/stopwatch.h"

#include "msp/core/errors.h"
#include "msp/core/tolerances.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

namespace msp {
namespace {


// The Newton matrix ∂K/∂u with the gauge vertex's row and column replaced by the identity, full
// (both triangles) so that SparseLU can use it too; CHOLMOD reads the lower triangle. The
// pattern is the edges of the fixed triangulation; assemble() adds the per-halfedge weights.
class JacobianSlots {
 public:
  FixedSparsePattern build(const IntrinsicTriangulation& tri, int gauge) {
    const int nv = tri.n_vertices();
    gauge_ = gauge;
    std::vector<std::pair<int, int>> pairs;
    pairs.reserve(static_cast<std::size_t>(tri.n_edges()));
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e);
      const int i = tri.tail(h), j = tri.head(h);
      if (i == j || i == gauge || j == gauge) continue;
      pairs.emplace_back(i, j);
    }
    FixedSparsePattern P(nv, pairs);
    diag_.resize(nv);
    for (int v = 0; v < nv; ++v) diag_[v] = P.slot(v, v);
    upper_.assign(tri.n_halfedges(), -1);
    lower_.assign(tri.n_halfedges(), -1);
    for (int h = 0; h < tri.n_halfedges(); ++h) {
      const int a = tri.tail(h), b = tri.head(h);
      if (a == b || a == gauge || b == gauge) continue;
      upper_[h] = P.slot(a, b);
      lower_[h] = P.slot(b, a);
    }
    return P;
  }

  // val zeroed by the driver; w the halfedge weights of evaluate_unified.
  void assemble(const IntrinsicTriangulation& tri, const std::vector<double>& w, double* val) const {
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

 private:
  std::vector<int> diag_, upper_, lower_;
  int gauge_ = 0;
};

}  // namespace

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

  const double setup = seconds_since(t0);

  JacobianSlots slots;
  CurvatureNewtonProblem P;
  P.n = nv;
  P.evaluate = [&](const std::vector<double>& x, bool with_jacobian, std::vector<double>& g,
                   std::vector<double>& weights) {
    UnifiedEvaluation ev = evaluate_unified(tri, metric, x, with_jacobian);
    for (int v = 0; v < nv; ++v) g[v] = ev.curvature[v] - target[v];
    weights.swap(ev.halfedge_weight);
    return ev.n_degenerate_faces;  // with some: the error is of the extended angles, reported as such
  };
  P.build_pattern = [&] { return slots.build(tri, gauge); };
  P.assemble = [&](const std::vector<double>& w, double* val) { slots.assemble(tri, w, val); };
  P.error = error_of;
  P.pinned = gauge;
  P.lu_fallback = true;
  P.label = std::string(to_string(metric.scheme)) + " flow";
  P.invalid_start = "violate the triangle inequality";
  static_cast<CurvatureNewtonReport&>(R) =
      curvature_newton(P, opt.initial_u.empty() ? metric.u0 : opt.initial_u, opt);
  R.timings.setup += setup;
  R.edge_lengths = unified_edge_lengths(tri, metric, R.u);
  for (double l : R.edge_lengths) {
    if (!std::isfinite(l)) {  // only possible for an invalid start (l² ≤ 0 somewhere): return none
      R.edge_lengths.clear();
      R.message += "; some l^2 <= 0, so no edge lengths are returned";
      break;
    }
  }
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
