#include "msp/atlas/hyperbolic/hyperbolic_metric.h"

#include "msp/core/stopwatch.h"

#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"
#include "msp/core/errors.h"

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
  // A boundary vertex with a single corner has K = π − θ ∈ (0, π) for every hyperbolic triangle:
  // a target outside that interval (K̄ = 0, a geodesic boundary, in particular) is unreachable.
  std::vector<int> corners(nv, 0);
  for (int h = 0; h < tri.n_halfedges(); ++h) ++corners[static_cast<std::size_t>(tri.tail(h))];
  for (std::size_t v = 0; v < nv; ++v) {
    const int i = static_cast<int>(v);
    if (!tri.is_boundary_vertex(i) || corners[v] != 1) continue;
    if (!(target[v] > 0.0 && target[v] < std::numbers::pi)) {
      std::ostringstream s;
      s << "hyperbolic flow: boundary vertex " << v << " lies in one face only, so its geodesic curvature pi - theta"
        << " is in (0, pi) for every metric; the target " << target[v]
        << " cannot be reached on this triangulation (split the edge opposite it first)";
      throw InvalidInput(s.str());
    }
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
                       format_g(length_scale));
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
  const double setup = seconds_since(t0);

  CurvatureNewtonProblem P;
  P.n = nv;
  P.evaluate = [&](const std::vector<double>& x, bool with_jacobian, std::vector<double>& g,
                   std::vector<double>& jac) {
    HyperbolicEvaluation ev = evaluate_hyperbolic(tri, metric, x, with_jacobian);
    for (int v = 0; v < nv; ++v) g[v] = ev.curvature[v] - target_curvature[v];
    jac.swap(ev.face_jacobian);
    return ev.n_degenerate_faces;
  };
  if (metric.scheme == HyperbolicScheme::circle_packing) {
    P.admissible = [](const std::vector<double>& x) {
      return std::all_of(x.begin(), x.end(), [](double ui) { return ui < 0.0; });  // γ = 2 artanh e^u
    };
  }
  // ∂K/∂u on the pattern of all corner pairs; slot[9f + 3a + b] is the value index of (v_a, v_b).
  std::vector<int> slot;
  P.build_pattern = [&] {
    std::vector<std::pair<int, int>> pairs;
    pairs.reserve(9 * static_cast<std::size_t>(nf));
    for (int f = 0; f < nf; ++f) {
      const auto h = tri.face_halfedges(f);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) pairs.emplace_back(tri.tail(h[a]), tri.tail(h[b]));
    }
    FixedSparsePattern pattern(nv, pairs);
    slot.resize(9 * static_cast<std::size_t>(nf));
    for (std::size_t k = 0; k < pairs.size(); ++k) slot[k] = pattern.slot(pairs[k].first, pairs[k].second);
    return pattern;
  };
  P.assemble = [&](const std::vector<double>& J, double* val) {
    for (std::size_t k = 0; k < slot.size(); ++k) val[slot[k]] -= J[k];
  };
  P.label = to_string(metric.scheme);
  P.invalid_start = "are not hyperbolic triangles";
  static_cast<CurvatureNewtonReport&>(R) = curvature_newton(P, opt.initial_u.empty() ? metric.u0 : opt.initial_u, opt);
  R.timings.setup += setup;
  R.edge_lengths = hyperbolic_edge_lengths(tri, metric, R.u);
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
