#include "msp/atlas/metric/unified_metric.h"

#include "msp/atlas/mesh/triangle_geometry.h"
#include "msp/core/errors.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace msp {
namespace {

double squared(double x) { return x * x; }

// 2 × area of a triangle from its squared side lengths, by Heron in Kahan's stable ordering.
double twice_area(double L0, double L1, double L2) {
  double x = std::sqrt(L0), y = std::sqrt(L1), z = std::sqrt(L2);
  if (x < y) std::swap(x, y);
  if (y < z) std::swap(y, z);
  if (x < y) std::swap(x, y);
  const double q = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
  return q > 0.0 ? 0.5 * std::sqrt(q) : 0.0;
}

// w = ∂θ_a/∂u_b for the side ab of a triangle abc; squared lengths L_ab, L_bc, L_ca and powers
// p = εγ² (all divided by the same scale). Chain rule through the lengths, pivot b:
//   ∂θ_a/∂u_b = ∂θ_a/∂l_bc ∂l_bc/∂u_b + ∂θ_a/∂l_ab ∂l_ab/∂u_b
// with ∂θ_a/∂l_bc = l_bc/(2A), ∂θ_a/∂l_ab = −l_bc cos θ_b/(2A) (derivative of the cosine law) and
// ∂l_xy/∂u_x = (L_xy + p_x − p_y)/(2 l_xy) (from L = ε_xγ_x² + ε_yγ_y² + 2ηγ_xγ_y), the distance
// from x to the foot of the power centre on xy. This is the power-circle form of Zhang et al.
// 2014: (d_bc − d_ba cos θ_b)/sin θ_b is the power centre's distance to ab, and 2A = l_bc l_ab
// sin θ_b, so w = that distance / l_ab. The same with pivot a; the two are averaged (equal in
// exact arithmetic).
double side_weight(double Lab, double Lbc, double Lca, double pa, double pb, double pc, double two_area) {
  const double pivot_b = 0.5 * (Lbc + pb - pc) - (Lbc + Lab - Lca) * (Lab + pb - pa) / (4.0 * Lab);
  const double pivot_a = 0.5 * (Lca + pa - pc) - (Lca + Lab - Lbc) * (Lab + pa - pb) / (4.0 * Lab);
  return 0.5 * (pivot_a + pivot_b) / two_area;
}

// Squared hinge violations of γ_i + γ_j ≥ l and |(γ_i, γ_j)| ≤ l, summed over the edges.
double hinge_energy(const IntrinsicTriangulation& tri, const std::vector<double>& len, const std::vector<double>& g) {
  double F = 0.0;
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e);
    const double gi = g[tri.tail(h)], gj = g[tri.head(h)];
    F += squared(std::max(0.0, len[e] - gi - gj)) + squared(std::max(0.0, std::hypot(gi, gj) - len[e]));
  }
  return F;
}

// Damped Gauss–Newton on hinge_energy (RadiusInit::least_squares). Constants of the method:
// relative stop 1e-14 on the energy (·mean l²), Levenberg damping starting at 1e-6·(mean
// diagonal), multiplied by 10 on a rejected step and divided by 10 on an accepted one.
void least_squares_radii(const IntrinsicTriangulation& tri, const std::vector<double>& len, std::vector<double>& g) {
  const int nv = tri.n_vertices();
  double mean_l2 = 0.0;
  for (double l : len) mean_l2 += l * l / len.size();
  double F = hinge_energy(tri, len, g);
  double damping = -1.0;
  std::vector<double> trial(nv);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  for (int it = 0; it < 100 && F > 1e-14 * mean_l2 * tri.n_edges(); ++it) {
    std::vector<Eigen::Triplet<double>> trip;
    for (int v = 0; v < nv; ++v) trip.emplace_back(v, v, 0.0);  // keep the diagonal in the pattern
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(nv);
    auto add_residual = [&](int i, int j, double r, double di, double dj) {  // r with ∂r/∂γ = (di, dj)
      grad[i] += r * di;
      grad[j] += r * dj;
      trip.emplace_back(i, i, di * di);
      trip.emplace_back(j, j, dj * dj);
      trip.emplace_back(i, j, di * dj);
      trip.emplace_back(j, i, di * dj);
    };
    for (int e = 0; e < tri.n_edges(); ++e) {
      const int h = tri.edge_halfedge(e);
      const int i = tri.tail(h), j = tri.head(h);
      if (i == j) continue;  // a loop: both residuals in one variable; rare, left to the others
      const double gi = g[i], gj = g[j];
      if (len[e] - gi - gj > 0.0) add_residual(i, j, len[e] - gi - gj, -1.0, -1.0);
      const double n = std::hypot(gi, gj);
      if (n - len[e] > 0.0) add_residual(i, j, n - len[e], gi / n, gj / n);
    }
    Eigen::SparseMatrix<double> A(nv, nv);
    A.setFromTriplets(trip.begin(), trip.end());
    const Eigen::VectorXd A_diag = A.diagonal();
    const double diag = A_diag.sum() / nv;
    if (damping < 0.0) damping = 1e-6 * std::max(diag, 1e-300);
    bool accepted = false;
    for (int tries = 0; tries < 30 && !accepted; ++tries) {
      Eigen::SparseMatrix<double> M = A;
      M.diagonal().array() = A_diag.array() + damping;
      solver.compute(M);
      if (solver.info() != Eigen::Success) {
        damping *= 10.0;
        continue;
      }
      const Eigen::VectorXd d = solver.solve(-grad);
      bool positive = d.allFinite();
      for (int v = 0; v < nv && positive; ++v) {
        trial[v] = g[v] + d[v];
        positive = trial[v] > 0.0;
      }
      const double F_trial = positive ? hinge_energy(tri, len, trial) : std::numeric_limits<double>::infinity();
      if (F_trial < F) {
        g.swap(trial);
        F = F_trial;
        damping /= 10.0;
        accepted = true;
      } else {
        damping *= 10.0;
      }
    }
    if (!accepted) break;
  }
}

std::string describe_edge(const IntrinsicTriangulation& tri, int e) {
  const int h = tri.edge_halfedge(e);
  std::ostringstream s;
  s << "edge " << e << " (vertices " << tri.tail(h) << "-" << tri.head(h) << ")";
  return s.str();
}

}  // namespace

const char* to_string(ConformalScheme scheme) {
  switch (scheme) {
    case ConformalScheme::thurston: return "thurston";
    case ConformalScheme::inversive_distance: return "inversive";
    case ConformalScheme::vertex_scaling: return "yamabe";
  }
  return "unknown";
}

const char* to_string(RadiusInit init) {
  switch (init) {
    case RadiusInit::face_minimum: return "face_minimum";
    case RadiusInit::face_mean: return "face_mean";
    case RadiusInit::least_squares: return "least_squares";
  }
  return "unknown";
}

RadiusInit default_radius_init(ConformalScheme scheme) {
  return scheme == ConformalScheme::inversive_distance ? RadiusInit::face_minimum : RadiusInit::face_mean;
}

UnifiedMetric make_unified_metric(const IntrinsicTriangulation& tri, ConformalScheme scheme,
                                  std::optional<RadiusInit> requested) {
  const int nv = tri.n_vertices(), ne = tri.n_edges();
  const RadiusInit init = requested.value_or(default_radius_init(scheme));
  UnifiedMetric m;
  m.scheme = scheme;
  m.radius_init = init;
  std::vector<double> len(ne);
  for (int e = 0; e < ne; ++e) {
    len[e] = tri.length(e);
    if (!(len[e] > 0.0) || !std::isfinite(len[e])) {
      std::ostringstream s;
      s << "unified metric: " << describe_edge(tri, e) << " has length " << len[e];
      throw InvalidInput(s.str());
    }
  }
  if (scheme == ConformalScheme::vertex_scaling) {
    m.epsilon.assign(nv, 0.0);
    m.u0.assign(nv, 0.0);
    m.eta.resize(ne);
    for (int e = 0; e < ne; ++e) m.eta[e] = 0.5 * len[e] * len[e];
    return m;
  }
  m.epsilon.assign(nv, 1.0);
  // Per-corner radii r_a^f = (l_ab + l_ac − l_bc)/2; the corner at tail(h_k) lies between
  // sides h_k and h_{k+2} and faces side h_{k+1}.
  std::vector<double> rmin(nv, std::numeric_limits<double>::infinity()), rsum(nv, 0.0);
  std::vector<int> count(nv, 0);
  for (int f = 0; f < tri.n_faces(); ++f) {
    int h[3];
    h[0] = tri.face_halfedge(f);
    h[1] = tri.next(h[0]);
    h[2] = tri.next(h[1]);
    for (int k = 0; k < 3; ++k) {
      const double r = 0.5 * ((len[tri.edge(h[k])] + len[tri.edge(h[(k + 2) % 3])]) - len[tri.edge(h[(k + 1) % 3])]);
      const int v = tri.tail(h[k]);
      if (!(r > 0.0)) {
        std::ostringstream s;
        s << "unified metric: face " << f << " violates the triangle inequality at vertex " << v
          << " (corner radius " << r << ")";
        throw InvalidInput(s.str());
      }
      rmin[v] = std::min(rmin[v], r);
      rsum[v] += r;
      ++count[v];
    }
  }
  m.u0.resize(nv);
  std::vector<double> gamma(nv);
  for (int v = 0; v < nv; ++v) {
    if (count[v] == 0) throw InvalidInput("unified metric: vertex " + std::to_string(v) + " has no face");
    gamma[v] = init == RadiusInit::face_minimum ? rmin[v] : rsum[v] / count[v];
  }
  if (init == RadiusInit::least_squares) least_squares_radii(tri, len, gamma);
  for (int v = 0; v < nv; ++v) m.u0[v] = std::log(gamma[v]);
  m.eta.resize(ne);
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e);
    const double gi = gamma[tri.tail(h)], gj = gamma[tri.head(h)];
    // (l² − γ_i² − γ_j²)/(2γ_iγ_j) without forming l² − γ_i² first: ((l−γ_i)(l+γ_i) − γ_j²)/(2γ_iγ_j).
    double eta = ((len[e] - gi) * (len[e] + gi) - gj * gj) / (2.0 * gi * gj);
    if (scheme == ConformalScheme::thurston) {
      if (eta > 1.0) {
        eta = 1.0;
        ++m.n_clamped_low;
      } else if (eta < 0.0) {
        eta = 0.0;
        ++m.n_clamped_high;
      }
    }
    m.eta[e] = eta;
  }
  return m;
}

std::vector<double> unified_log_lengths(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                        const std::vector<double>& u) {
  const int ne = tri.n_edges();
  std::vector<double> lambda(ne);
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e);
    const int i = tri.tail(h), j = tri.head(h);
    const double d = u[i] - u[j];
    const double inner = metric.epsilon[i] * std::exp(d) + metric.epsilon[j] * std::exp(-d) + 2.0 * metric.eta[e];
    lambda[e] = inner > 0.0 ? u[i] + u[j] + std::log(inner) : std::numeric_limits<double>::quiet_NaN();
  }
  return lambda;
}

std::vector<double> unified_edge_lengths(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                         const std::vector<double>& u) {
  std::vector<double> l = unified_log_lengths(tri, metric, u);
  for (double& x : l) x = std::exp(0.5 * x);  // NaN stays NaN
  return l;
}

UnifiedEvaluation evaluate_unified(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                   const std::vector<double>& u, bool with_jacobian) {
  const int nv = tri.n_vertices();
  UnifiedEvaluation ev;
  const std::vector<double> lambda = unified_log_lengths(tri, metric, u);
  std::vector<double> angle_sum(nv, 0.0);
  if (with_jacobian) ev.halfedge_weight.assign(tri.n_halfedges(), 0.0);
  for (int f = 0; f < tri.n_faces(); ++f) {
    int h[3];
    h[0] = tri.face_halfedge(f);
    h[1] = tri.next(h[0]);
    h[2] = tri.next(h[1]);
    const double lam[3] = {lambda[tri.edge(h[0])], lambda[tri.edge(h[1])], lambda[tri.edge(h[2])]};
    if (!(std::isfinite(lam[0]) && std::isfinite(lam[1]) && std::isfinite(lam[2]))) {
      // l² ≤ 0 on a side: no Euclidean triangle, not even a degenerate one. Its angles are left
      // out of the sums (K is then not the curvature of any metric; the face is counted).
      ++ev.n_degenerate_faces;
      continue;
    }
    const TriangleAngles a = triangle_angles(lam[0], lam[1], lam[2]);
    // angle[k] is opposite side h_k, i.e. at tail(h_{k+2}).
    for (int k = 0; k < 3; ++k) angle_sum[tri.tail(h[(k + 2) % 3])] += a.angle[k];
    if (!a.valid) {
      ++ev.n_degenerate_faces;
      continue;
    }
    if (!with_jacobian) continue;
    // Scale by the longest side so that everything is O(1): L_k = l_k²/l_max², p = εγ²/l_max².
    const double M = std::max({lam[0], lam[1], lam[2]});
    const double L[3] = {std::exp(lam[0] - M), std::exp(lam[1] - M), std::exp(lam[2] - M)};
    double p[3];  // power at vertex v_k = tail(h_k)
    for (int k = 0; k < 3; ++k) {
      const int v = tri.tail(h[k]);
      p[k] = metric.epsilon[v] != 0.0 ? metric.epsilon[v] * std::exp(2.0 * u[v] - M) : 0.0;
    }
    const double A2 = twice_area(L[0], L[1], L[2]);
    if (!(A2 > 0.0)) continue;
    for (int k = 0; k < 3; ++k) {
      // h_k runs from a = v_k to b = v_{k+1}; c = v_{k+2}; L_ab = L[k], L_bc = L[k+1], L_ca = L[k+2].
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      ev.halfedge_weight[h[k]] = side_weight(L[k], L[k1], L[k2], p[k], p[k1], p[k2], A2);
    }
  }
  ev.curvature.resize(nv);
  for (int v = 0; v < nv; ++v) {
    ev.curvature[v] = (tri.is_boundary_vertex(v) ? 1.0 : 2.0) * std::numbers::pi - angle_sum[v];
  }
  return ev;
}

Eigen::SparseMatrix<double> assemble_curvature_jacobian(const IntrinsicTriangulation& tri,
                                                        const std::vector<double>& w) {
  const int nv = tri.n_vertices();
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(4 * static_cast<std::size_t>(tri.n_halfedges()));
  for (int h = 0; h < tri.n_halfedges(); ++h) {
    const int a = tri.tail(h), b = tri.head(h);
    if (a == b || w[h] == 0.0) continue;  // a loop moves two corners of one vertex: no net term
    trip.emplace_back(a, b, -w[h]);
    trip.emplace_back(b, a, -w[h]);
    trip.emplace_back(a, a, w[h]);
    trip.emplace_back(b, b, w[h]);
  }
  Eigen::SparseMatrix<double> H(nv, nv);
  H.setFromTriplets(trip.begin(), trip.end());
  return H;
}

Eigen::SparseMatrix<double> unified_curvature_jacobian(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                                       const std::vector<double>& u) {
  return assemble_curvature_jacobian(tri, evaluate_unified(tri, metric, u, true).halfedge_weight);
}

}  // namespace msp
