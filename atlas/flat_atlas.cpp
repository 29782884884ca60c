#include "atlas/flat_atlas.h"

#include "atlas/rigid_motion.h"
#include "atlas/user_cut_graph.h"
#include "io/errors.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

namespace msp {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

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

LoopHolonomies loop_holonomies(const std::vector<int>& w, const std::vector<Eigen::Matrix3d>& pairings,
                               const HolonomyGroup& group) {
  LoopHolonomies out;
  const int n = static_cast<int>(w.size());
  if (n == 0) return out;
  auto position = [&](int letter) {
    return static_cast<int>(std::find(w.begin(), w.end(), letter) - w.begin());
  };
  // n(x)⁻¹ with n(+k) = g_k⁻¹, n(−k) = g_k: g_k for a positive letter, g_k⁻¹ for a negative one.
  auto pairing_inverse = [&](int letter) -> Eigen::Matrix3d {
    const Eigen::Matrix3d& g = pairings.at(static_cast<std::size_t>(std::abs(letter) - 1));
    return letter > 0 ? g : group.inverse(g);
  };
  std::vector<Eigen::Matrix3d> delta(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  int i = 0;
  for (int step = 0; step < n; ++step) {
    seen[static_cast<std::size_t>(i)] = 1;
    const int partner = position(-w[static_cast<std::size_t>(i)]);
    if (partner >= n) return out;
    const int next = (partner + 1) % n;
    if (next == 0) break;
    delta[static_cast<std::size_t>(next)] = pairing_inverse(w[static_cast<std::size_t>(i)]) * delta[static_cast<std::size_t>(i)];
    i = next;
  }
  if (std::count(seen.begin(), seen.end(), 1) != n) return out;  // more than one vertex class
  auto side = [&](int p) -> Eigen::Matrix3d {
    return group.inverse(delta[static_cast<std::size_t>(p)]) * delta[static_cast<std::size_t>((p + 1) % n)];
  };
  for (std::size_t k = 0; k < pairings.size(); ++k) {
    const int plus = position(static_cast<int>(k) + 1), minus = position(-static_cast<int>(k) - 1);
    if (plus >= n || minus >= n) return out;
    const Eigen::Matrix3d m = side(plus);
    out.loop.push_back(m);
    out.loop_inverse.push_back(group.inverse(m));
    out.consistency_residual = std::max(out.consistency_residual, group.identity_residual(m * side(minus)));
  }
  out.ok = true;
  return out;
}

LoopHolonomies loop_holonomies(const DeckTransformations& deck, const PlanarLayout& layout) {
  std::vector<Eigen::Matrix3d> pairings;
  for (const DeckTransformation& d : deck.loops) pairings.push_back(d.matrix);
  HolonomyGroup rigid;
  rigid.inverse = [](const Eigen::Matrix3d& m) { return rigid_inverse(m); };
  rigid.identity_residual = [&layout](const Eigen::Matrix3d& m) { return identity_residual(m, layout); };
  return loop_holonomies(deck.boundary_word, pairings, rigid);
}

Eigen::Matrix3d evaluate_loop_word(const LoopHolonomies& h, const GroupWord& word) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  for (int x : word) {
    const std::size_t k = static_cast<std::size_t>(std::abs(x) - 1);
    m = m * (x > 0 ? h.loop.at(k) : h.loop_inverse.at(k));
  }
  return m;
}

FlatAtlasResult compute_flat_atlas(const TriangleMesh& mesh, const FlatAtlasOptions& options) {
  FlatAtlasResult r;
  auto t = std::chrono::steady_clock::now();
  r.metric = compute_flat_metric(mesh, options.metric);
  r.timings.metric = seconds_since(t);
  if (!r.metric.converged) {
    r.message = "the flat metric did not converge: " + r.metric.message;
    return r;
  }
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  const auto atlas_start = std::chrono::steady_clock::now();
  int singular = -1;
  for (const SingularVertexReport& s : r.metric.singular_vertices)
    if (!s.star_removed) singular = s.vertex;
  CutGraphOptions cut_options;
  cut_options.base_vertex = singular;
  t = std::chrono::steady_clock::now();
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
  t = std::chrono::steady_clock::now();
  r.layout = layout_cut_disk(tri, r.cut.is_cut_edge, options.layout);
  r.timings.layout = seconds_since(t);
  t = std::chrono::steady_clock::now();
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
  t = std::chrono::steady_clock::now();
  AffineAtlasOptions atlas_options;
  atlas_options.singular_vertex = singular;
  r.atlas = build_affine_atlas(tri, r.cut, r.layout, atlas_options);
  r.timings.charts = seconds_since(t);
  t = std::chrono::steady_clock::now();
  r.verification = verify_affine_atlas(tri, r.atlas, options.verification);
  r.timings.verify = seconds_since(t);
  r.timings.atlas_total = seconds_since(atlas_start);
  if (!r.cut.check.ok)
    r.message = "cut graph: " + r.cut.check.message;
  else if (!r.layout.ok)
    r.message = "layout: " + r.layout.message;
  else if (r.deck.relation_checked && r.deck.relation_residual > 1e-8)
    r.message = "deck transformations: relation residual " + std::to_string(r.deck.relation_residual);
  else if (!r.canonical.a.empty() && r.canonical_relation_residual > 1e-8)
    r.message = "canonical generators: relation residual " + std::to_string(r.canonical_relation_residual);
  else if (!r.verification.ok)
    r.message = "atlas: " + r.verification.message;
  r.ok = r.message.empty();
  return r;
}

}  // namespace msp
