#include "msp/atlas/metric/target_curvature.h"

#include "msp/core/errors.h"
#include "msp/core/tolerances.h"
#include "msp/core/stopwatch.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace msp {

namespace {
constexpr double pi = std::numbers::pi;

void check_vertex(const IntrinsicTriangulation& tri, int v, const std::string& what) {
  if (v < 0 || v >= tri.n_vertices())
    throw InvalidInput(what + ": vertex " + std::to_string(v) + " does not exist (the mesh has " +
                       std::to_string(tri.n_vertices()) + " vertices)");
}
}  // namespace

std::vector<double> single_cone_targets(const IntrinsicTriangulation& tri, int v) {
  check_vertex(tri, v, "singular vertex");
  std::vector<double> k(static_cast<std::size_t>(tri.n_vertices()), 0.0);
  k[static_cast<std::size_t>(v)] = 2 * pi * tri.euler_characteristic();
  return k;
}

std::vector<double> cone_targets(const IntrinsicTriangulation& tri, const std::vector<ConeSpec>& cones) {
  std::vector<double> k(static_cast<std::size_t>(tri.n_vertices()), 0.0);
  for (const ConeSpec& c : cones) {
    check_vertex(tri, c.vertex, "cone");
    k[static_cast<std::size_t>(c.vertex)] = c.curvature;
  }
  return k;
}

std::vector<double> uniform_boundary_targets(const IntrinsicTriangulation& tri) {
  std::vector<double> k(static_cast<std::size_t>(tri.n_vertices()), 0.0);
  int nb = 0;
  for (int v = 0; v < tri.n_vertices(); ++v) nb += tri.is_boundary_vertex(v);
  if (nb == 0) throw InvalidInput("the surface has no boundary: a boundary mode does not apply");
  for (int v = 0; v < tri.n_vertices(); ++v)
    if (tri.is_boundary_vertex(v)) k[static_cast<std::size_t>(v)] = 2 * pi * tri.euler_characteristic() / nb;
  return k;
}

std::vector<int> default_circle_multiplicities(const IntrinsicTriangulation& tri, const std::vector<BoundaryLoopSides>& loops) {
  if (loops.empty()) throw InvalidInput("the surface has no boundary: a boundary mode does not apply");
  std::size_t longest = 0;
  for (std::size_t k = 1; k < loops.size(); ++k)
    if (loop_length(tri, loops[k]) > loop_length(tri, loops[longest])) longest = k;
  std::vector<int> m(loops.size(), -1);
  m[longest] = tri.euler_characteristic() + static_cast<int>(loops.size()) - 1;
  return m;
}

std::vector<double> circle_boundary_targets(const IntrinsicTriangulation& tri, const std::vector<BoundaryLoopSides>& loops,
                                            const std::vector<int>& multiplicities) {
  std::vector<double> k(static_cast<std::size_t>(tri.n_vertices()), 0.0);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& h = loops[l].halfedges;
    const double total = loop_length(tri, loops[l]);
    const std::size_t n = h.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double before = tri.length(tri.edge(h[(i + n - 1) % n])), after = tri.length(tri.edge(h[i]));
      k[static_cast<std::size_t>(tri.tail(h[i]))] += multiplicities[l] * pi * (before + after) / total;
    }
  }
  return k;
}

void check_targets(const IntrinsicTriangulation& tri, const std::vector<double>& targets, const std::string& what) {
  if (targets.size() != static_cast<std::size_t>(tri.n_vertices()))
    throw InvalidInput(what + ": " + std::to_string(targets.size()) + " targets for " + std::to_string(tri.n_vertices()) +
                       " vertices");
  double sum = 0;
  for (int v = 0; v < tri.n_vertices(); ++v) {
    const double k = targets[static_cast<std::size_t>(v)];
    const bool boundary = tri.is_boundary_vertex(v);
    if (!std::isfinite(k)) throw InvalidInput(what + ": vertex " + std::to_string(v) + " has a non-finite target curvature");
    if (k >= (boundary ? pi : 2 * pi))
      throw InvalidInput(what + ": vertex " + std::to_string(v) + " has target curvature " + std::to_string(k) +
                         ", so its " + (boundary ? "boundary angle π − K̄" : "cone angle 2π − K̄") +
                         " is not positive (not admissible)");
    sum += k;
  }
  const double residual = sum - 2 * pi * tri.euler_characteristic();
  if (std::abs(residual) > tolerance::gauss_bonnet)
    throw InvalidInput(what + ": the target curvatures sum to " + std::to_string(sum) + " but Gauss-Bonnet requires 2πχ = " +
                       std::to_string(2 * pi * tri.euler_characteristic()) + " (χ = " +
                       std::to_string(tri.euler_characteristic()) + "; residual " + format_g(residual) + ")");
}

}  // namespace msp
