#include "atlas/hyperbolic_metric.h"

#include "atlas/hyperbolic_triangle.h"
#include "io/errors.h"

#include <Eigen/CholmodSupport>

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
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// sinh γ, cosh γ and γ of a circle-packing radius from u = ln tanh(γ/2) < 0, with t = e^u:
// sinh γ = 2t/(1−t²), cosh γ = (1+t²)/(1−t²), γ = log1p(t) − log1p(−t); 1 − t² = −expm1(2u).
struct Radius {
  double gamma, sinh_g, cosh_g;
};
Radius radius_of(double u) {
  const double t = std::exp(u), d = -std::expm1(2.0 * u);
  return {std::log1p(t) - std::log1p(-t), 2.0 * t / d, (1.0 + t * t) / d};
}

// Length of edge e between a and b (ua, ub their factors) and ∂l/∂u_a, ∂l/∂u_b.
struct SideLength {
  double l, d_a, d_b;
};
SideLength side_length(const HyperbolicMetric& m, int e, double ua, double ub) {
  if (m.scheme == HyperbolicScheme::vertex_scaling) {
    const double l = 2.0 * std::asinh(std::exp(0.5 * (ua + ub)) * m.eta[e]);
    const double d = std::tanh(0.5 * l);
    return {l, d, d};
  }
  if (!(ua < 0.0 && ub < 0.0)) return {nan, nan, nan};
  const Radius A = radius_of(ua), B = radius_of(ub);
  const double sh = std::sinh(0.5 * (A.gamma + B.gamma));
  const double q = sh * sh - 0.5 * A.sinh_g * B.sinh_g * (1.0 - m.eta[e]);
  const double l = 2.0 * std::asinh(std::sqrt(std::max(q, 0.0)));
  const double sl = std::sinh(l);
  if (!(sl > 0.0)) return {l, nan, nan};
  return {l, A.sinh_g * (A.sinh_g * B.cosh_g + A.cosh_g * B.sinh_g * m.eta[e]) / sl,
          B.sinh_g * (B.sinh_g * A.cosh_g + B.cosh_g * A.sinh_g * m.eta[e]) / sl};
}

std::string describe_edge(const IntrinsicTriangulation& tri, int e) {
  const int h = tri.edge_halfedge(e);
  std::ostringstream s;
  s << "edge " << e << " (vertices " << tri.tail(h) << "-" << tri.head(h) << ")";
  return s.str();
}

double norm2(const std::vector<double>& g) {
  double s = 0.0;
  for (double x : g) s += x * x;
  return std::sqrt(s);
}

// The preconditions of hyperbolic_flow (see the header); returns Σ K̄.
double check_flow_input(const IntrinsicTriangulation& tri, const HyperbolicMetric& metric,
                        const std::vector<double>& target, const HyperbolicFlowOptions& opt) {
  std::string why;
  if (!opt.is_valid(&why)) throw InvalidInput("hyperbolic flow options: " + why);
  const std::size_t nv = static_cast<std::size_t>(tri.n_vertices());
  auto check_size = [&](const char* what, std::size_t size, std::size_t expected) {
    if (size != expected) {
      throw InvalidInput(std::string("hyperbolic flow: ") + what + " has " + std::to_string(size) + " values for " +
                         std::to_string(expected) + " elements of the triangulation");
    }
  };
  check_size("the metric's u0", metric.u0.size(), nv);
  check_size("the metric's eta", metric.eta.size(), static_cast<std::size_t>(tri.n_edges()));
  check_size("the target curvature", target.size(), nv);
  if (!opt.initial_u.empty()) check_size("initial_u", opt.initial_u.size(), nv);
  for (std::size_t v = 0; v < opt.initial_u.size(); ++v) {
    if (metric.scheme == HyperbolicScheme::circle_packing && !(opt.initial_u[v] < 0.0)) {
      throw InvalidInput("hyperbolic flow: initial_u of vertex " + std::to_string(v) +
                         " is >= 0, but u = ln tanh(gamma/2) < 0");
    }
  }
  double sum = 0.0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!std::isfinite(target[v])) {
      throw InvalidInput("hyperbolic flow: target curvature of vertex " + std::to_string(v) + " is not finite");
    }
    sum += target[v];
  }
  return sum;
}

}  // namespace

const char* to_string(HyperbolicScheme scheme) {
  switch (scheme) {
    case HyperbolicScheme::circle_packing: return "hyperbolic circle packing";
    case HyperbolicScheme::vertex_scaling: return "hyperbolic vertex scaling";
  }
  return "unknown";
}

HyperbolicMetric make_hyperbolic_metric(const IntrinsicTriangulation& tri, HyperbolicScheme scheme,
                                        double length_scale) {
  if (!(length_scale > 0.0) || !std::isfinite(length_scale)) {
    throw InvalidInput("hyperbolic metric: length_scale must be positive and finite, got " +
                       std::to_string(length_scale));
  }
  const int nv = tri.n_vertices(), ne = tri.n_edges();
  HyperbolicMetric m;
  m.scheme = scheme;
  m.length_scale = length_scale;
  std::vector<double> len(ne);
  for (int e = 0; e < ne; ++e) {
    len[e] = length_scale * tri.length(e);
    if (!(len[e] > 0.0) || !std::isfinite(len[e])) {
      std::ostringstream s;
      s << "hyperbolic metric: " << describe_edge(tri, e) << " has length " << len[e];
      throw InvalidInput(s.str());
    }
  }
  m.eta.resize(ne);
  if (scheme == HyperbolicScheme::vertex_scaling) {
    m.u0.assign(nv, 0.0);
    for (int e = 0; e < ne; ++e) m.eta[e] = std::sinh(0.5 * len[e]);
    return m;
  }
  std::vector<double> rsum(nv, 0.0);
  std::vector<int> count(nv, 0);
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto h = tri.face_halfedges(f);
    for (int k = 0; k < 3; ++k) {  // corner tail(h_k) lies between sides h_k and h_{k+2}
      const double r = 0.5 * ((len[tri.edge(h[k])] + len[tri.edge(h[(k + 2) % 3])]) - len[tri.edge(h[(k + 1) % 3])]);
      const int v = tri.tail(h[k]);
      if (!(r > 0.0)) {
        std::ostringstream s;
        s << "hyperbolic metric: face " << f << " violates the triangle inequality at vertex " << v
          << " (corner radius " << r << ")";
        throw InvalidInput(s.str());
      }
      rsum[v] += r;
      ++count[v];
    }
  }
  std::vector<double> gamma(nv);
  m.u0.resize(nv);
  for (int v = 0; v < nv; ++v) {
    if (count[v] == 0) throw InvalidInput("hyperbolic metric: vertex " + std::to_string(v) + " has no face");
    gamma[v] = rsum[v] / count[v];
    m.u0[v] = std::log(std::tanh(0.5 * gamma[v]));
  }
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e);
    const double gi = gamma[tri.tail(h)], gj = gamma[tri.head(h)], sig = gi + gj;
    double eta = 1.0 + 2.0 * std::sinh(0.5 * (len[e] + sig)) * std::sinh(0.5 * (len[e] - sig)) /
                           (std::sinh(gi) * std::sinh(gj));
    if (eta > 1.0) {
      eta = 1.0;
      ++m.n_clamped_low;
    } else if (!(eta >= 0.0)) {
      eta = 0.0;
      ++m.n_clamped_high;
    }
    m.eta[e] = eta;
  }
  return m;
}

double uniformization_length_scale(const IntrinsicTriangulation& tri) {
  const int chi = tri.euler_characteristic();
  const double area = tri.total_area();
  if (chi >= 0 || !(area > 0.0) || !std::isfinite(area)) {
    std::ostringstream s;
    s << "uniformization length scale: needs chi < 0 and a positive area, got chi = " << chi << ", area " << area;
    throw InvalidInput(s.str());
  }
  return std::sqrt(-2.0 * std::numbers::pi * chi / area);
}

std::vector<double> hyperbolic_edge_lengths(const IntrinsicTriangulation& tri, const HyperbolicMetric& metric,
                                            const std::vector<double>& u) {
  std::vector<double> l(tri.n_edges());
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e);
    l[e] = side_length(metric, e, u[tri.tail(h)], u[tri.head(h)]).l;
  }
  return l;
}

HyperbolicEvaluation evaluate_hyperbolic(const IntrinsicTriangulation& tri, const HyperbolicMetric& metric,
                                         const std::vector<double>& u, bool with_jacobian) {
  const int nv = tri.n_vertices();
  HyperbolicEvaluation ev;
  std::vector<double> angle_sum(nv, 0.0);
  if (with_jacobian) ev.face_jacobian.assign(9 * static_cast<std::size_t>(tri.n_faces()), 0.0);
  double area = 0.0, area_c = 0.0;  // Kahan-compensated sum
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto h = tri.face_halfedges(f);
    int v[3];
    SideLength s[3];  // side h_k from v_k to v_{k+1}, opposite corner v_{k+2}
    for (int k = 0; k < 3; ++k) v[k] = tri.tail(h[k]);
    for (int k = 0; k < 3; ++k) s[k] = side_length(metric, tri.edge(h[k]), u[v[k]], u[v[(k + 1) % 3]]);
    if (!(std::isfinite(s[0].l) && std::isfinite(s[1].l) && std::isfinite(s[2].l))) {
      ++ev.n_degenerate_faces;  // no lengths at all: its angles are left out of the sums
      continue;
    }
    const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(s[0].l, s[1].l, s[2].l);
    for (int k = 0; k < 3; ++k) angle_sum[v[(k + 2) % 3]] += a.angle[k];
    if (!a.valid) {
      ++ev.n_degenerate_faces;
      continue;
    }
    const double y = hyperbolic_triangle_area(a) - area_c, t = area + y;
    area_c = (t - area) - y;
    area = t;
    if (!with_jacobian) continue;
    const HyperbolicAngleDerivatives D = hyperbolic_angle_derivatives(s[0].l, s[1].l, s[2].l, a);
    double* J = &ev.face_jacobian[9 * static_cast<std::size_t>(f)];
    for (int c = 0; c < 3; ++c) {
      const int k_angle = (c + 1) % 3;  // θ at v_c is opposite side h_{c+1}
      for (int k = 0; k < 3; ++k) {     // side h_k depends on u at v_k (d_a) and v_{k+1} (d_b)
        J[3 * c + k] += D.d[k_angle][k] * s[k].d_a;
        J[3 * c + (k + 1) % 3] += D.d[k_angle][k] * s[k].d_b;
      }
    }
  }
  ev.area = area;
  ev.curvature.resize(nv);
  for (int i = 0; i < nv; ++i) ev.curvature[i] = (tri.is_boundary_vertex(i) ? 1.0 : 2.0) * std::numbers::pi - angle_sum[i];
  return ev;
}

Eigen::SparseMatrix<double> hyperbolic_curvature_jacobian(const IntrinsicTriangulation& tri,
                                                          const HyperbolicMetric& metric,
                                                          const std::vector<double>& u) {
  const HyperbolicEvaluation ev = evaluate_hyperbolic(tri, metric, u, true);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(ev.face_jacobian.size());
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto h = tri.face_halfedges(f);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) trip.emplace_back(tri.tail(h[a]), tri.tail(h[b]), -ev.face_jacobian[9 * f + 3 * a + b]);
  }
  Eigen::SparseMatrix<double> H(tri.n_vertices(), tri.n_vertices());
  H.setFromTriplets(trip.begin(), trip.end());
  return H;
}

std::string HyperbolicFlowResult::brief_report() const {
  std::ostringstream s;
  s << to_string(scheme) << " flow: " << to_string(stop) << " after " << iterations << " iterations, max|K-Kbar| = "
    << max_curvature_error << ", area " << hyperbolic_area << " (target " << target_area << "), "
    << n_step_halvings << " halvings (" << n_invalid_trials << " invalid), " << timings.total << " s";
  return s.str();
}

HyperbolicFlowResult hyperbolic_flow(const IntrinsicTriangulation& tri, const HyperbolicMetric& metric,
                                     const std::vector<double>& target_curvature, const HyperbolicFlowOptions& opt) {
  const auto t_total = Clock::now();
  const auto t0 = Clock::now();
  const int nv = tri.n_vertices(), nf = tri.n_faces();
  const double sum = check_flow_input(tri, metric, target_curvature, opt);
  HyperbolicFlowResult R;
  R.scheme = metric.scheme;
  R.target_area = sum - 2.0 * std::numbers::pi * tri.euler_characteristic();
  if (!(R.target_area > 0.0)) {
    std::ostringstream s;
    s << "hyperbolic flow: sum of target curvatures " << sum << " <= 2*pi*chi = "
      << 2.0 * std::numbers::pi * tri.euler_characteristic() << " (chi = " << tri.euler_characteristic()
      << "): Gauss-Bonnet needs a positive hyperbolic area";
    throw InvalidInput(s.str());
  }
  const bool newton = opt.method == FlowMethod::newton;
  std::vector<double> u = opt.initial_u.empty() ? metric.u0 : opt.initial_u;
  std::vector<double> u_trial(nv), grad(nv), grad_trial(nv), J, J_trial;
  auto evaluate = [&](const std::vector<double>& x, std::vector<double>& g, std::vector<double>& jac) {
    const auto t = Clock::now();
    HyperbolicEvaluation ev = evaluate_hyperbolic(tri, metric, x, newton);
    for (int v = 0; v < nv; ++v) g[v] = ev.curvature[v] - target_curvature[v];
    jac.swap(ev.face_jacobian);
    R.timings.evaluate += seconds_since(t);
    return ev.n_degenerate_faces;
  };
  auto error_of = [&](const std::vector<double>& g) {
    double m = 0.0;
    for (double x : g) {
      if (!std::isfinite(x)) return std::numeric_limits<double>::infinity();
      m = std::max(m, std::abs(x));
    }
    return m;
  };
  // Newton matrix ∂K/∂u: pattern of all corner pairs, built once; slot[9f + 3a + b] is the value
  // index of (v_a, v_b). Both triangles are stored; CHOLMOD reads the lower one.
  Eigen::SparseMatrix<double> A(nv, nv);
  std::vector<int> slot;
  if (newton) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(9 * static_cast<std::size_t>(nf) + nv);
    for (int v = 0; v < nv; ++v) trip.emplace_back(v, v, 0.0);
    for (int f = 0; f < nf; ++f) {
      const auto h = tri.face_halfedges(f);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) trip.emplace_back(tri.tail(h[a]), tri.tail(h[b]), 0.0);
    }
    A.setFromTriplets(trip.begin(), trip.end());
    A.makeCompressed();
    slot.resize(9 * static_cast<std::size_t>(nf));
    const int* inner = A.innerIndexPtr();
    for (int f = 0; f < nf; ++f) {
      const auto h = tri.face_halfedges(f);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          const int row = tri.tail(h[a]), col = tri.tail(h[b]);
          const int* it = std::lower_bound(inner + A.outerIndexPtr()[col], inner + A.outerIndexPtr()[col + 1], row);
          slot[9 * f + 3 * a + b] = static_cast<int>(it - inner);
        }
      }
    }
  }
  R.timings.setup += seconds_since(t0);

  int n_degenerate = evaluate(u, grad, J);
  double err = error_of(grad);
  R.error_history.push_back(err);
  if (n_degenerate > 0) {
    R.stop = HyperbolicFlowStop::invalid_triangles;
    R.message = std::to_string(n_degenerate) + " faces of the start metric are not hyperbolic triangles";
  }
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod;
  cholmod.cholmod().print = 0;
  bool analysed = false;
  Eigen::VectorXd rhs(nv), dir(nv);
  while (R.stop != HyperbolicFlowStop::invalid_triangles) {
    if (err < opt.tolerance) {
      R.stop = HyperbolicFlowStop::converged;
      break;
    }
    if (R.iterations >= opt.max_iterations) {
      R.stop = HyperbolicFlowStop::max_iterations;
      break;
    }
    if (newton) {
      auto t = Clock::now();
      double* val = A.valuePtr();
      std::fill(val, val + A.nonZeros(), 0.0);
      for (std::size_t k = 0; k < slot.size(); ++k) val[slot[k]] -= J[k];
      R.timings.assemble += seconds_since(t);
      if (!analysed) {
        t = Clock::now();
        cholmod.analyzePattern(A);
        analysed = true;
        R.timings.analyse += seconds_since(t);
      }
      t = Clock::now();
      cholmod.factorize(A);
      ++R.n_factorizations;
      R.timings.factorize += seconds_since(t);
      bool ok = cholmod.info() == Eigen::Success;
      if (ok) {
        t = Clock::now();
        for (int v = 0; v < nv; ++v) rhs[v] = -grad[v];
        dir = cholmod.solve(rhs);
        R.timings.solve += seconds_since(t);
        ok = cholmod.info() == Eigen::Success && dir.allFinite();
      }
      if (!ok) {
        R.stop = HyperbolicFlowStop::solver_failed;
        R.message = "CHOLMOD could not factorise dK/du (not positive definite?) at iteration " +
                    std::to_string(R.iterations + 1);
        break;
      }
    } else {
      for (int v = 0; v < nv; ++v) dir[v] = -opt.gradient_step * grad[v];
    }
    double slope = 0.0;  // g(0)·d, the energy's directional derivative
    for (int v = 0; v < nv; ++v) slope += grad[v] * dir[v];
    const double res0 = norm2(grad);
    double step = 1.0, err_trial = 0.0;
    bool accepted = false;
    for (int ls = 0; ls < opt.max_line_search_steps; ++ls, step *= 0.5) {
      bool inside = true;
      for (int v = 0; v < nv; ++v) {
        u_trial[v] = u[v] + step * dir[v];
        if (metric.scheme == HyperbolicScheme::circle_packing && !(u_trial[v] < 0.0)) inside = false;
      }
      if (!inside || evaluate(u_trial, grad_trial, J_trial) > 0) {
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
      R.stop = HyperbolicFlowStop::line_search_failed;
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
      char line[160];
      std::snprintf(line, sizeof line, "%s iteration %3d: max|K-Kbar| = %.3e, step %.3g", to_string(metric.scheme),
                    R.iterations, err, step);
      opt.progress->line(line);
    }
  }
  R.max_curvature_error = err;
  R.converged = R.stop == HyperbolicFlowStop::converged && err < opt.tolerance;
  if (R.message.empty()) {
    std::ostringstream s;
    s << to_string(R.stop) << ": max|K-Kbar| = " << err << " (tolerance " << opt.tolerance << ") after "
      << R.iterations << " iterations";
    R.message = s.str();
  }
  R.u = u;
  R.edge_lengths = hyperbolic_edge_lengths(tri, metric, u);
  R.n_degenerate_faces = n_degenerate;
  long double area = 0.0;
  for (int f = 0; f < nf; ++f) {
    const auto h = tri.face_halfedges(f);
    area += hyperbolic_triangle_area_from_lengths(R.edge_lengths[tri.edge(h[0])], R.edge_lengths[tri.edge(h[1])],
                                                  R.edge_lengths[tri.edge(h[2])]);
  }
  R.hyperbolic_area = static_cast<double>(area);
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
