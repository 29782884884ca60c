#include "msp/atlas/flat/deck_transformations.h"

#include "msp/atlas/charts/rigid_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "msp/core/errors.h"

namespace msp {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

double angle_of(const Eigen::Matrix3d& m) { return std::atan2(m(1, 0), m(0, 0)); }

//! Left copy (face(h)) and right copy (face(twin h)) of the endpoints of interior halfedge h.
void add_pairs(const IntrinsicTriangulation& tri, const PlanarLayout& layout, int h, std::vector<Eigen::Vector2d>& p,
               std::vector<Eigen::Vector2d>& q) {
  const int t = tri.twin(h);
  p.push_back(layout.corner_uv[at(h)]);
  q.push_back(layout.corner_uv[at(tri.next(t))]);
  p.push_back(layout.corner_uv[at(tri.next(h))]);
  q.push_back(layout.corner_uv[at(t)]);
}

double max_misfit(const Eigen::Matrix3d& m, const std::vector<Eigen::Vector2d>& p,
                  const std::vector<Eigen::Vector2d>& q) {
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, (apply_motion(m, p[i]) - q[i]).norm());
  return worst;
}

//! The deck transformation of cut loop k, fitted on the chain of its closing edge (see the
//! header). Returns false unless k is a handle loop whose fit was done (a boundary loop that
//! fitted its own cut path returns false with d.applicable set).
bool fit_loop(const IntrinsicTriangulation& tri, const CutGraph& cut, const PlanarLayout& layout, int k,
              const std::vector<int>& degree, const DeckTransformationOptions& options, double diam, DeckTransformation& d) {
  auto interior = [&](int side) { return side >= 0 && tri.twin(side) >= 0; };
  bool handle = true;
  d.loop = k;
  const std::vector<int>& sides = cut.loops[at(k)];
  int closing = cut.loop_closing_side[at(k)];
  if (!interior(closing)) {
    // A boundary loop: its closing side is a boundary edge with one copy. Its own cut path
    // (base → boundary, run out and back) has two copies, glued by the holonomy around the
    // boundary component: fit that, on the outgoing run's first edge of its own.
    handle = false;
    closing = -1;
    for (int s : sides)
      if (interior(s) && cut.loop_count_of_edge[at(tri.edge(s))] == 1) {
        closing = s;
        break;
      }
  }
  const auto cit = std::find(sides.begin(), sides.end(), closing);
  if (closing < 0 || cit == sides.end()) return false;
  const int m = static_cast<int>(sides.size());
  const int c = static_cast<int>(cit - sides.begin());
  // The chain of the closing edge: extend while the joint vertex has cut degree 2.
  int lo = c, hi = c;
  auto chain_side = [&](int i) {
    const int s = sides[at(i)];
    return interior(s) && cut.loop_count_of_edge[at(tri.edge(s))] == 1;
  };
  while (hi + 1 < m && degree[at(tri.head(sides[at(hi)]))] == 2 && chain_side(hi + 1)) ++hi;
  while (lo > 0 && degree[at(tri.tail(sides[at(lo)]))] == 2 && chain_side(lo - 1)) --lo;
  std::vector<Eigen::Vector2d> p, q;
  for (int i = lo; i <= hi; ++i) add_pairs(tri, layout, sides[at(i)], p, q);
  d.applicable = true;
  d.fitted_edges = hi - lo + 1;
  d.fitted_points = static_cast<int>(p.size());
  d.matrix = fit_rigid_motion(p, q);
  d.angle = angle_of(d.matrix);
  d.translation = d.matrix.topRightCorner<2, 1>();
  d.is_translation = std::abs(d.angle) <= options.identity_angle_tolerance;
  d.residual = max_misfit(d.matrix, p, q) / diam;
  // Diagnostic: every edge of the loop used by this loop alone and run once by it.
  std::vector<int> runs(at(tri.n_edges()), 0);
  for (int s : sides) ++runs[at(side_edge(tri, s))];
  std::vector<Eigen::Vector2d> p1, q1;
  for (int s : sides)
    if (interior(s) && cut.loop_count_of_edge[at(tri.edge(s))] == 1 && runs[at(tri.edge(s))] == 1) {
      add_pairs(tri, layout, s, p1, q1);
      ++d.loop_count_one_edges;
    }
  d.loop_count_one_residual = p1.empty() ? 0.0 : max_misfit(d.matrix, p1, q1) / diam;
  return handle;
}

//! max |M p − p| / diam over the corners of the bounding box of the layout's copies.
double bbox_motion_residual(const Eigen::Matrix3d& m, const PlanarLayout& layout, double diam) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Vector2d& u : layout.copy_uv) {
    lo = lo.cwiseMin(u);
    hi = hi.cwiseMax(u);
  }
  if (layout.copy_uv.empty()) lo = hi = Eigen::Vector2d::Zero();
  double r = 0;
  for (const Eigen::Vector2d& corner : {lo, hi, Eigen::Vector2d(lo.x(), hi.y()), Eigen::Vector2d(hi.x(), lo.y())})
    r = std::max(r, (apply_motion(m, corner) - corner).norm() / diam);
  return r;
}

//! The relation around the base vertex (closed surfaces, every loop a fitted handle loop):
//! the boundary word, the product of the side pairings around the corner cycle, its residual.
void check_relation(const IntrinsicTriangulation& tri, const CutGraph& cut, const PlanarLayout& layout,
                    DeckTransformations& out) {
  const CutSurface s = cut_open(tri, cut.is_cut_edge);
  if (!s.is_disk) {
    out.relation_message = "the cut does not give a disk";
    return;
  }
  out.boundary_word = cut_boundary_word(tri, cut, s.boundary[0]);
  const int n = static_cast<int>(out.boundary_word.size());
  std::vector<int> partner(at(n), -1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (out.boundary_word[at(j)] == -out.boundary_word[at(i)]) partner[at(i)] = j;
  if (n != 2 * static_cast<int>(cut.loops.size()) || std::count(partner.begin(), partner.end(), -1) > 0) {
    out.relation_message = "boundary word does not pair every letter once with each sign";
    return;
  }
  Eigen::Matrix3d product = Eigen::Matrix3d::Identity();
  int i = 0, steps = 0;
  do {
    const int x = out.boundary_word[at(i)];
    const Eigen::Matrix3d& g = out.loops[at(std::abs(x) - 1)].matrix;
    product = product * (x > 0 ? rigid_inverse(g) : g);  // n(+k) = g_k⁻¹, n(−k) = g_k
    out.relation_word.push_back(-x);
    i = (partner[at(i)] + 1) % n;
    ++steps;
  } while (i != 0 && steps <= n);
  if (steps != n) {
    out.relation_message = "the schema has more than one vertex (corner cycle of length " + std::to_string(steps) +
                           " of " + std::to_string(n) + ")";
    return;
  }
  out.relation_checked = true;
  out.relation_product = product;
  out.relation_angle = angle_of(product);
  out.relation_residual = bbox_motion_residual(product, layout, out.diameter);
}

}  // namespace

DeckTransformations compute_deck_transformations(const IntrinsicTriangulation& tri, const CutGraph& cut,
                                                 const PlanarLayout& layout, const DeckTransformationOptions& options) {
  if (layout.corner_uv.size() != at(tri.n_halfedges()))
    throw InvalidInput("compute_deck_transformations: layout has " + std::to_string(layout.corner_uv.size()) +
                       " corners, triangulation " + std::to_string(tri.n_halfedges()) + " halfedges");
  if (cut.is_cut_edge.size() != at(tri.n_edges()) || cut.loop_count_of_edge.size() != at(tri.n_edges()))
    throw InvalidInput("compute_deck_transformations: cut graph does not match the triangulation's edges");
  if (cut.loop_closing_side.size() != cut.loops.size())
    throw InvalidInput("compute_deck_transformations: cut graph has no closing side per loop");

  DeckTransformations out;
  out.diameter = layout.diameter > 0 ? layout.diameter : 1.0;

  // Cut degree of each vertex (outgoing halfedges on cut interior edges; a cut self-loop counts 2).
  std::vector<int> degree(at(tri.n_vertices()), 0);
  for (int h = 0; h < tri.n_halfedges(); ++h) {
    const int e = tri.edge(h);
    if (cut.is_cut_edge[at(e)] && !tri.is_boundary_edge(e)) ++degree[at(tri.tail(h))];
  }
  const int n_loops = static_cast<int>(cut.loops.size());
  out.loops.resize(at(n_loops));
  out.all_translations = true;
  bool all_applicable = n_loops > 0;
  for (int k = 0; k < n_loops; ++k) {
    DeckTransformation& d = out.loops[at(k)];
    if (!fit_loop(tri, cut, layout, k, degree, options, out.diameter, d)) all_applicable = false;
    if (!d.applicable) continue;
    out.max_residual = std::max(out.max_residual, d.residual);
    out.all_translations = out.all_translations && d.is_translation;
  }
  if (!all_applicable) out.all_translations = false;

  if (cut.base_vertex >= 0 && cut.base_vertex < tri.n_vertices())
    out.base_cone_angle = tri.angle_sums()[at(cut.base_vertex)];
  if (tri.has_boundary() || !all_applicable) {
    out.relation_message = "not a closed surface with handle loops only";
    return out;
  }
  check_relation(tri, cut, layout, out);
  return out;
}

}  // namespace msp
