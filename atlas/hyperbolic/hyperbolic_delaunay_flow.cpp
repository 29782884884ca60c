#include "msp/atlas/hyperbolic/hyperbolic_delaunay_flow.h"

#include <Eigen/CholmodSupport>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"
#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

//! tri's connectivity with the λ-lengths sinh(s l_e / 2) as its lengths (Penner coordinates).
IntrinsicTriangulation lambda_triangulation(const IntrinsicTriangulation& tri, double s) {
  std::vector<Triangle> fv(at(tri.n_faces())), fe(at(tri.n_faces()));
  std::vector<double> lambda(at(tri.n_edges()));
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto h = tri.face_halfedges(f);
    for (int c = 0; c < 3; ++c) {
      fv[at(f)][c] = tri.tail(h[c]);
      fe[at(f)][c] = tri.edge(h[c]);
    }
  }
  for (int e = 0; e < tri.n_edges(); ++e) {
    const double l = s * tri.length(e);
    if (!(l > 0.0) || !std::isfinite(l)) {
      std::ostringstream m;
      m << "hyperbolic Delaunay flow: edge " << e << " has length " << l << " (times the length scale " << s << ")";
      throw InvalidInput(m.str());
    }
    lambda[at(e)] = std::sinh(0.5 * l);
  }
  return IntrinsicTriangulation::from_gluing(tri.n_vertices(), fv, fe, lambda);
}

//! The vertex-scaling data of T's current base: η_e = λ⁰_e = exp(λ-Penner coordinate / 2).
HyperbolicMetric metric_of(const IntrinsicTriangulation& T) {
  HyperbolicMetric m;
  m.scheme = HyperbolicScheme::vertex_scaling;
  m.u0.assign(at(T.n_vertices()), 0.0);
  m.eta.resize(at(T.n_edges()));
  for (int e = 0; e < T.n_edges(); ++e) m.eta[at(e)] = std::exp(0.5 * T.base_log_length(e));
  return m;
}

//! One point of the iteration: the triangulation flipped to Delaunay at u and K − K̄ there.
struct Point {
  IntrinsicTriangulation T;
  std::vector<double> u, g;
  int degenerate = 0;
  std::size_t flips = 0;
  double error = 0, norm = 0;
};

//! Flip P.T to λ-Delaunay at P.u and evaluate g = K − K̄. \throw FlipLimitReached.
void evaluate(Point& P, const std::vector<double>& target) {
  P.T.set_conformal_factors(P.u);
  P.flips = P.T.flip_to_delaunay(FlipKind::ptolemy).flips;
  const HyperbolicEvaluation ev = evaluate_hyperbolic(P.T, metric_of(P.T), P.u, false);
  P.degenerate = ev.n_degenerate_faces;
  P.g.resize(P.u.size());
  P.error = 0;
  P.norm = 0;
  for (std::size_t v = 0; v < P.u.size(); ++v) {
    P.g[v] = ev.curvature[v] - target[v];
    P.error = std::max(P.error, std::abs(P.g[v]));
    P.norm += P.g[v] * P.g[v];
  }
  P.norm = std::sqrt(P.norm);
  if (!std::isfinite(P.norm)) P.error = P.norm = std::numeric_limits<double>::infinity();
}

double dot(const std::vector<double>& a, const Eigen::VectorXd& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[static_cast<Eigen::Index>(i)];
  return s;
}

void check_input(const IntrinsicTriangulation& tri, const std::vector<double>& target,
                 const HyperbolicFlowOptions& opt, double& target_sum) {
  std::string why;
  if (!opt.is_valid(&why)) throw InvalidInput("hyperbolic Delaunay flow options: " + why);
  const std::size_t nv = at(tri.n_vertices());
  if (target.size() != nv || (!opt.initial_u.empty() && opt.initial_u.size() != nv))
    throw InvalidInput("hyperbolic Delaunay flow: the target curvature and initial_u need one value per vertex (" +
                       std::to_string(nv) + ")");
  target_sum = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!std::isfinite(target[v]))
      throw InvalidInput("hyperbolic Delaunay flow: target curvature of vertex " + std::to_string(v) + " is not finite");
    target_sum += target[v];
  }
  const double chi_term = 2.0 * std::numbers::pi * tri.euler_characteristic();
  if (!(target_sum - chi_term > 0.0)) {
    std::ostringstream s;
    s << "hyperbolic Delaunay flow: sum of target curvatures " << target_sum << " <= 2*pi*chi = " << chi_term
      << ": Gauss-Bonnet needs a positive hyperbolic area";
    throw InvalidInput(s.str());
  }
}

}  // namespace

double hyperbolic_delaunay_angle_margin(const IntrinsicTriangulation& tri, const std::vector<double>& lengths, int e) {
  const int h = tri.edge_halfedge(e), t = tri.twin(h);
  if (t < 0) return std::numeric_limits<double>::infinity();
  double opposite = 0, others = 0;
  for (int side : {h, t}) {
    const int a = side, b = tri.next(a), c = tri.next(b);  // a is the edge; θ opposite a is at tail(c)
    const HyperbolicTriangleAngles A =
        hyperbolic_triangle_angles(lengths[at(tri.edge(a))], lengths[at(tri.edge(b))], lengths[at(tri.edge(c))]);
    opposite += A.angle[0];
    others += A.angle[1] + A.angle[2];
  }
  return others - opposite;
}

HyperbolicDelaunayFlowResult hyperbolic_delaunay_flow(const IntrinsicTriangulation& tri, double length_scale,
                                                      const std::vector<double>& target,
                                                      const HyperbolicFlowOptions& opt) {
  const auto t_total = Clock::now();
  if (!(length_scale > 0.0) || !std::isfinite(length_scale))
    throw InvalidInput("hyperbolic Delaunay flow: length_scale must be positive and finite");
  double sum = 0;
  check_input(tri, target, opt, sum);
  HyperbolicDelaunayFlowResult R;
  R.scheme = HyperbolicScheme::vertex_scaling;
  R.target_area = sum - 2.0 * std::numbers::pi * tri.euler_characteristic();
  const int nv = tri.n_vertices();
  Point P;
  P.T = lambda_triangulation(tri, length_scale);
  P.u = opt.initial_u.empty() ? std::vector<double>(at(nv), 0.0) : opt.initial_u;
  auto stop = [&](CurvatureFlowStop s, const std::string& why) {
    R.stop = s;
    R.message = why;
  };
  try {
    auto t = Clock::now();
    evaluate(P, target);
    R.timings.evaluate += seconds_since(t);
  } catch (const FlipLimitReached& e) {
    stop(CurvatureFlowStop::invalid_triangles, std::string("the start metric's Delaunay flips did not end: ") + e.what());
  }
  R.n_flips = P.flips;
  R.error_history.push_back(P.error);
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt;
  bool analysed = false;
  std::size_t analysed_flips = 0;  // R.n_flips when the pattern was analysed
  while (R.message.empty()) {
    if (P.degenerate == 0 && P.error < opt.tolerance) {
      stop(CurvatureFlowStop::converged, "");
      break;
    }
    if (R.iterations >= opt.max_iterations) {
      stop(CurvatureFlowStop::max_iterations, "");
      break;
    }
    auto t = Clock::now();
    Eigen::SparseMatrix<double> H = hyperbolic_curvature_jacobian(P.T, metric_of(P.T), P.u);
    R.timings.assemble += seconds_since(t);
    t = Clock::now();
    if (!analysed || R.n_flips != analysed_flips) {
      llt.analyzePattern(H);
      analysed = true;
      analysed_flips = R.n_flips;
      ++R.n_analyses;
    }
    R.timings.analyse += seconds_since(t);
    t = Clock::now();
    llt.factorize(H);
    ++R.n_factorizations;
    R.timings.factorize += seconds_since(t);
    if (llt.info() != Eigen::Success) {
      stop(CurvatureFlowStop::solver_failed, "CHOLMOD found dK/du not positive definite");
      break;
    }
    t = Clock::now();
    const Eigen::VectorXd d = llt.solve(-Eigen::Map<const Eigen::VectorXd>(P.g.data(), nv));
    R.timings.solve += seconds_since(t);
    const double slope = dot(P.g, d);  // ∇f·d < 0
    if (!d.allFinite() || !(slope < 0)) {
      stop(CurvatureFlowStop::solver_failed, "the Newton direction is not finite or not a descent direction");
      break;
    }
    double step = 1.0;
    bool accepted = false;
    for (int k = 0; k <= opt.max_line_search_steps && !accepted; ++k, step *= 0.5) {
      Point trial;
      trial.T = P.T;
      trial.u = P.u;
      for (int v = 0; v < nv; ++v) trial.u[at(v)] += step * d[v];
      t = Clock::now();
      try {
        evaluate(trial, target);
      } catch (const FlipLimitReached&) {
        trial.degenerate = 1;
      }
      R.timings.evaluate += seconds_since(t);
      R.n_trial_flips += trial.flips;
      const bool valid = trial.degenerate == 0 && std::isfinite(trial.norm);
      const double trapezoid = 0.5 * step * (slope + dot(trial.g, d));  // ≈ f(u + t d) − f(u)
      accepted = valid && (trapezoid <= opt.armijo * step * slope || trial.norm <= (1 - opt.armijo * step) * P.norm);
      if (accepted) {
        R.n_flips += trial.flips;
        P = std::move(trial);
        R.step_history.push_back(step);
      } else {
        ++R.n_step_halvings;
        if (!valid) ++R.n_invalid_trials;
      }
    }
    if (!accepted) {
      stop(CurvatureFlowStop::line_search_failed, "");
      break;
    }
    ++R.iterations;
    R.error_history.push_back(P.error);
    if (opt.progress) {
      std::ostringstream s;
      s << "hyperbolic Delaunay flow iteration " << R.iterations << ": max|K - Kbar| = " << P.error << ", step "
        << R.step_history.back() << ", flips " << R.n_flips;
      opt.progress->line(s.str());
    }
  }
  if (R.message.empty() && R.stop != CurvatureFlowStop::converged) {
    std::ostringstream s;
    s << to_string(R.stop) << " after " << R.iterations << " iterations: max|K - Kbar| = " << P.error
      << " (tolerance " << opt.tolerance << ")";
    R.message = s.str();
  }
  R.ok = R.stop == CurvatureFlowStop::converged;
  R.max_curvature_error = P.error;
  R.n_degenerate_faces = P.degenerate;
  R.u = P.u;
  R.edge_lengths.resize(at(P.T.n_edges()));
  for (int e = 0; e < P.T.n_edges(); ++e) R.edge_lengths[at(e)] = 2.0 * std::asinh(P.T.length(e));
  long double area = 0.0;
  for (int f = 0; f < P.T.n_faces(); ++f) {
    const auto h = P.T.face_halfedges(f);
    area += hyperbolic_triangle_area_from_lengths(R.edge_lengths[at(P.T.edge(h[0]))], R.edge_lengths[at(P.T.edge(h[1]))],
                                                  R.edge_lengths[at(P.T.edge(h[2]))]);
  }
  R.hyperbolic_area = static_cast<double>(area);
  R.triangulation = std::move(P.T);
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
