#include "msp/atlas/metric/vertex_scaling_energy.h"

#include "msp/atlas/metric/lobachevsky.h"
#include "msp/atlas/mesh/triangle_geometry.h"
#include "msp/core/errors.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace msp {

std::vector<double> target_angle_sums(const IntrinsicTriangulation& tri, const std::vector<double>& target_curvature) {
  if (static_cast<int>(target_curvature.size()) != tri.n_vertices()) {
    throw InvalidInput("target curvatures: " + std::to_string(target_curvature.size()) + " values for " +
                       std::to_string(tri.n_vertices()) + " vertices");
  }
  std::vector<double> theta(target_curvature.size());
  for (int v = 0; v < tri.n_vertices(); ++v) {
    if (!std::isfinite(target_curvature[v])) {
      throw InvalidInput("target curvature of vertex " + std::to_string(v) + " is not finite");
    }
    theta[v] = (tri.is_boundary_vertex(v) ? 1.0 : 2.0) * std::numbers::pi - target_curvature[v];
  }
  return theta;
}

VertexScalingEvaluation evaluate_vertex_scaling(const IntrinsicTriangulation& tri, const std::vector<double>& theta,
                                                bool with_energy, std::vector<double>& gradient,
                                                std::vector<double>* halfedge_cot) {
  VertexScalingEvaluation ev;
  const int nv = tri.n_vertices();
  gradient.resize(nv);
  const std::vector<double>& u = tri.conformal_factors();
  for (int v = 0; v < nv; ++v) gradient[v] = theta[v];
  if (halfedge_cot) halfedge_cot->resize(tri.n_halfedges());
  NeumaierSum energy;
  double magnitude = 0.0;
  constexpr double half_pi = 0.5 * std::numbers::pi;
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h[3] = {tri.face_halfedge(f), tri.next(tri.face_halfedge(f)), tri.prev(tri.face_halfedge(f))};
    const double lam[3] = {tri.log_length(tri.edge(h[0])), tri.log_length(tri.edge(h[1])),
                           tri.log_length(tri.edge(h[2]))};
    const TriangleAngles a = triangle_angles(lam[0], lam[1], lam[2]);
    if (!a.valid) ++ev.n_degenerate_faces;
    // The angle opposite h_k sits at tail(h_{k+2}).
    for (int k = 0; k < 3; ++k) gradient[tri.tail(h[(k + 2) % 3])] -= a.angle[k];
    if (halfedge_cot) {
      for (int k = 0; k < 3; ++k) (*halfedge_cot)[h[k]] = a.cot[k];
    }
    if (with_energy) {
      for (int k = 0; k < 3; ++k) {
        const double term = (a.angle[k] - half_pi) * lam[k] + 2.0 * lobachevsky(a.angle[k]);
        energy.add(term);
        magnitude += std::abs(term) + std::abs(lam[k]);
      }
    }
  }
  if (with_energy) {
    for (int v = 0; v < nv; ++v) {
      energy.add(theta[v] * u[v]);
      magnitude += std::abs(theta[v] * u[v]);
    }
    // The sum is compensated, so what remains is each term's own rounding: a few ulp of its
    // size and of λ (through the angles, which sum to π per face to one rounding).
    ev.energy = energy.value();
    ev.energy_rounding = 8.0 * std::numeric_limits<double>::epsilon() * magnitude;
  }
  return ev;
}

double vertex_scaling_energy(const IntrinsicTriangulation& tri, const std::vector<double>& theta) {
  std::vector<double> g;
  return evaluate_vertex_scaling(tri, theta, true, g).energy;
}

std::vector<double> vertex_scaling_gradient(const IntrinsicTriangulation& tri, const std::vector<double>& theta) {
  std::vector<double> g;
  evaluate_vertex_scaling(tri, theta, false, g);
  return g;
}

Eigen::SparseMatrix<double> vertex_scaling_hessian(const IntrinsicTriangulation& tri) {
  std::vector<double> g, cot;
  std::vector<double> theta(tri.n_vertices(), 0.0);
  evaluate_vertex_scaling(tri, theta, false, g, &cot);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(4 * tri.n_edges());
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e), t = tri.twin(h);
    const int i = tri.tail(h), j = tri.head(h);
    if (i == j) continue;
    const double w = 0.5 * (cot[h] + (t >= 0 ? cot[t] : 0.0));
    trip.emplace_back(i, j, -w);
    trip.emplace_back(j, i, -w);
    trip.emplace_back(i, i, w);
    trip.emplace_back(j, j, w);
  }
  Eigen::SparseMatrix<double> H(tri.n_vertices(), tri.n_vertices());
  H.setFromTriplets(trip.begin(), trip.end());
  return H;
}

}  // namespace msp
