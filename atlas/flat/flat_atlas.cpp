#include "msp/atlas/flat/flat_atlas.h"

#include "msp/atlas/charts/rigid_motion.h"
#include "msp/atlas/topology/user_cut_graph.h"
#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

#include <algorithm>
#include <cstdlib>

namespace msp {

namespace {

//! max |M p − p| / diameter over the corners of the layout's bounding box.
double identity_residual(const Eigen::Matrix3d& m, const PlanarLayout& layout) {
  if (layout.copy_uv.empty()) return 0;
  Eigen::Vector2d lo = layout.copy_uv[0], hi = lo;
  for (const Eigen::Vector2d& p : layout.copy_uv) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  double r = 0;
  for (const Eigen::Vector2d& p : {lo, hi, Eigen::Vector2d(lo.x(), hi.y()), Eigen::Vector2d(hi.x(), lo.y())})
    r = std::max(r, (m.topLeftCorner<2, 2>() * p + m.topRightCorner<2, 1>() - p).norm());
  return r / std::max(layout.diameter, 1e-300);
}

}  // namespace


LoopHolonomies loop_holonomies(const DeckTransformations& deck, const PlanarLayout& layout) {
  std::vector<Eigen::Matrix3d> pairings;
  for (const DeckTransformation& d : deck.loops) pairings.push_back(d.matrix);
  HolonomyGroup rigid;
  rigid.inverse = [](const Eigen::Matrix3d& m) { return rigid_inverse(m); };
  rigid.identity_residual = [&layout](const Eigen::Matrix3d& m) { return identity_residual(m, layout); };
  return loop_holonomies(deck.boundary_word, pairings, rigid);
}


FlatAtlasResult compute_flat_atlas(const TriangleMesh& mesh, const FlatAtlasOptions& options) {
  FlatAtlasResult r;
  auto t = Clock::now();
  r.metric = compute_flat_metric(mesh, options.metric);
  r.timings.metric = seconds_since(t);
  if (!r.metric.ok) {
    r.precision.reason = "double: no layout (the flat metric did not converge)";
    r.message = "the flat metric did not converge: " + r.metric.message;
    return r;
  }
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  const auto atlas_start = Clock::now();
  int singular = -1;
  for (const SingularVertexReport& s : r.metric.singular_vertices)
    if (!s.star_removed) singular = s.vertex;
  CutGraphOptions cut_options;
  cut_options.base_vertex = singular;
  t = Clock::now();
  if (options.cut_loops.empty()) {
    r.cut = compute_cut_graph(tri, cut_options);
  } else {
    r.cut = cut_graph_from_loops(tri, options.cut_loops, options.cut_kinds);
    if (singular >= 0 && r.cut.base_vertex != singular)
      throw InvalidInput("cut graph: the loops must pass through the singular vertex " + std::to_string(singular) +
                         " (they start at " + std::to_string(r.cut.base_vertex) + ")");
    if (!r.cut.check.ok) throw InvalidInput("cut graph: " + r.cut.check.message);
  }
  r.base_vertex = r.cut.base_vertex;
  r.timings.cut = seconds_since(t);
  t = Clock::now();
  PlanarLayoutOptions layout_options = options.layout;
  layout_options.precision = options.precision;
  r.layout = layout_cut_disk(tri, r.cut.is_cut_edge, layout_options);
  r.precision = r.layout.precision;
  r.timings.layout = seconds_since(t);
  t = Clock::now();
  r.deck = compute_deck_transformations(tri, r.cut, r.layout);
  r.timings.deck = seconds_since(t);
  if (r.deck.relation_checked && r.metric.boundary_loops == 0 && !r.cut.check.boundary_word.empty()) {
    r.canonical = canonical_generators(r.cut.check.boundary_word);
    r.holonomies = loop_holonomies(r.deck, r.layout);
    if (r.canonical.ok && r.holonomies.ok) {
      Eigen::Matrix3d product = Eigen::Matrix3d::Identity();
      for (std::size_t i = 0; i < r.canonical.a.size(); ++i) {
        const Eigen::Matrix3d a = evaluate_loop_word(r.holonomies, r.canonical.a[i]);
        const Eigen::Matrix3d b = evaluate_loop_word(r.holonomies, r.canonical.b[i]);
        r.canonical_a.push_back(a);
        r.canonical_b.push_back(b);
        product = product * a * b * rigid_inverse(a) * rigid_inverse(b);
      }
      r.canonical_relation_residual = identity_residual(product, r.layout);
    }
  }
  t = Clock::now();
  ChartAtlasOptions atlas_options;
  atlas_options.singular_vertex = singular;
  r.atlas = build_chart_atlas(tri, r.cut, r.layout, atlas_options);
  r.timings.charts = seconds_since(t);
  t = Clock::now();
  r.verification = verify_chart_atlas(tri, r.atlas, options.verification);
  r.timings.verify = seconds_since(t);
  r.timings.atlas_total = seconds_since(atlas_start);
  if (!r.cut.check.ok)
    r.message = "cut graph: " + r.cut.check.message;
  else if (!r.layout.ok)
    r.message = "layout: " + r.layout.message;
  else if (r.deck.relation_checked && r.deck.relation_residual > 1e-8)
    r.message = "deck transformations: relation residual " + format_g(r.deck.relation_residual) + " (tolerance 1e-08)";
  else if (!r.canonical.a.empty() && r.canonical_relation_residual > 1e-8)
    r.message = "canonical generators: relation residual " + format_g(r.canonical_relation_residual) + " (tolerance 1e-08)";
  else if (!r.verification.ok)
    r.message = "atlas: " + r.verification.message;
  r.ok = r.message.empty();
  return r;
}

}  // namespace msp
