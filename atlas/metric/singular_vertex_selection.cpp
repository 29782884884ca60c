#include "msp/atlas/metric/singular_vertex_selection.h"

#include "msp/atlas/metric/vertex_scaling_energy.h"
#include "msp/core/errors.h"

#include <Eigen/CholmodSupport>

#include <algorithm>
#include <limits>
#include <numbers>
#include <queue>

namespace msp {

namespace {

//! Dijkstra distances (edge lengths of the current metric) from a set of sources.
std::vector<double> distances_from(const IntrinsicTriangulation& tri, const std::vector<int>& sources) {
  std::vector<double> d(static_cast<std::size_t>(tri.n_vertices()), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (int s : sources) d[static_cast<std::size_t>(s)] = 0;
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<std::size_t>(tri.n_vertices()));
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e);
    const int a = tri.tail(h), b = tri.head(h);
    adj[static_cast<std::size_t>(a)].emplace_back(b, tri.length(e));
    adj[static_cast<std::size_t>(b)].emplace_back(a, tri.length(e));
  }
  for (int s : sources) q.emplace(0.0, s);
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[static_cast<std::size_t>(v)]) continue;
    for (const auto& [w, l] : adj[static_cast<std::size_t>(v)])
      if (dv + l < d[static_cast<std::size_t>(w)]) {
        d[static_cast<std::size_t>(w)] = dv + l;
        q.emplace(dv + l, w);
      }
  }
  return d;
}

}  // namespace

SingularVertexChoice choose_singular_vertex(const IntrinsicTriangulation& input, int candidates) {
  IntrinsicTriangulation tri = input;
  tri.flip_to_delaunay(FlipKind::euclidean);  // same metric, non-negative cotan weights
  const int n = tri.n_vertices();

  // Farthest-point samples among interior vertices.
  std::vector<int> samples;
  std::vector<int> sources{0};
  std::vector<double> d = distances_from(tri, sources);
  for (int k = 0; k < candidates; ++k) {
    int best = -1;
    for (int v = 0; v < n; ++v)
      if (!tri.is_boundary_vertex(v) && std::isfinite(d[static_cast<std::size_t>(v)]) &&
          (best < 0 || d[static_cast<std::size_t>(v)] > d[static_cast<std::size_t>(best)]))
        best = v;
    if (best < 0 || (k > 0 && d[static_cast<std::size_t>(best)] == 0)) break;
    samples.push_back(best);
    if (k == 0) sources.clear();
    sources.push_back(best);
    d = distances_from(tri, sources);
  }
  if (samples.empty()) throw InvalidInput("no interior vertex can carry the singular point");

  // Reduced Laplacian (vertex `pin` removed: its u is 0), factorised once.
  const Eigen::SparseMatrix<double> L = vertex_scaling_hessian(tri);
  const int pin = tri.is_boundary_vertex(0) ? samples.front() : 0;
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  int m = 0;
  for (int v = 0; v < n; ++v)
    if (v != pin) index[static_cast<std::size_t>(v)] = m++;
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < L.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, c); it; ++it) {
      const int i = index[static_cast<std::size_t>(it.row())], j = index[static_cast<std::size_t>(it.col())];
      if (i >= 0 && j >= 0) t.emplace_back(i, j, it.value());
    }
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> chol;
  chol.cholmod().print = 0;  // failure is reported in the result
  chol.compute(A);
  if (chol.info() != Eigen::Success) {
    SingularVertexChoice failed;
    failed.message = "choose_singular_vertex: the cotan Laplacian is not positive definite";
    return failed;
  }

  const std::vector<double> k0 = tri.curvatures();
  const double total = 2 * std::numbers::pi * tri.euler_characteristic();
  auto reduced = [&](const std::vector<double>& full) {
    Eigen::VectorXd r(m);
    for (int v = 0; v < n; ++v)
      if (index[static_cast<std::size_t>(v)] >= 0) r[index[static_cast<std::size_t>(v)]] = full[static_cast<std::size_t>(v)];
    return r;
  };
  // ∂K/∂u = L (SSP 2008 Eq. (10)), so the Newton step from u = 0 solves L u = K̄ − K⁰.
  const Eigen::VectorXd w0 = chol.solve(reduced(k0));
  SingularVertexChoice choice;
  for (int c : samples) {
    Eigen::VectorXd u = -w0;
    if (index[static_cast<std::size_t>(c)] >= 0) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
      e[index[static_cast<std::size_t>(c)]] = total;
      u += chol.solve(e);
    }
    const double hi = std::max(0.0, u.maxCoeff()), lo = std::min(0.0, u.minCoeff());  // the pinned vertex has u = 0
    choice.candidates.push_back({c, hi - lo});
  }
  const auto best = std::min_element(choice.candidates.begin(), choice.candidates.end(),
                                     [](const auto& a, const auto& b) { return a.predicted_log_area_range < b.predicted_log_area_range; });
  choice.vertex = best->vertex;
  choice.ok = true;
  return choice;
}

}  // namespace msp
