#include "msp/atlas/hyperbolic/fuchsian_group.h"

#include "msp/atlas/hyperbolic/dd_development.h"

#include "msp/core/stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "msp/core/errors.h"

namespace msp {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

double max_entry_from_identity(const Eigen::Matrix3d& m) {
  return (m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
}

//! The loop holonomies as words in the side pairings (letter ±(k+1): g_k^{±1}), by the recursion
//! of loop_holonomies (atlas/flat/flat_atlas.h): δ_0 = 1, δ_σ(i) = n(x_i)⁻¹ δ_i, where n(x_i)⁻¹ is the
//! pairing letter x_i itself; the holonomy of loop k is δ_p⁻¹ δ_{p+1} at the position p of +(k+1).
//! Empty when the word is not a one-vertex schema with every letter once each way.
std::vector<GroupWord> holonomy_words(const std::vector<int>& w, int n_loops) {
  const int n = static_cast<int>(w.size());
  if (n != 2 * n_loops || n == 0) return {};
  auto position = [&](int letter) { return static_cast<int>(std::find(w.begin(), w.end(), letter) - w.begin()); };
  std::vector<GroupWord> delta(at(n));
  std::vector<char> seen(at(n), 0);
  int i = 0;
  for (int steps = 0; steps < n; ++steps) {
    seen[at(i)] = 1;
    const int partner = position(-w[at(i)]);
    if (partner >= n) return {};
    const int next = (partner + 1) % n;
    if (next == 0) break;
    delta[at(next)] = reduce_word(concatenate(GroupWord{w[at(i)]}, delta[at(i)]));
    i = next;
  }
  if (std::count(seen.begin(), seen.end(), 1) != n) return {};
  std::vector<GroupWord> hol;
  for (int k = 0; k < n_loops; ++k) {
    const int plus = position(k + 1);
    if (plus >= n) return {};
    hol.push_back(reduce_word(concatenate(inverse_word(delta[at(plus)]), delta[at((plus + 1) % n)])));
  }
  return hol;
}

//! A word in loop letters rewritten in the side pairings.
GroupWord in_pairings(const GroupWord& loop_word, const std::vector<GroupWord>& hol) {
  GroupWord out;
  for (int x : loop_word) {
    const GroupWord& h = hol.at(at(std::abs(x) - 1));
    out = concatenate(out, x > 0 ? h : inverse_word(h));
  }
  return reduce_word(out);
}

//! trace, hyperbolic and translation_length from e.sl2r.
void set_trace(FuchsianElement& e) {
  e.trace = std::abs(e.sl2r.trace());
  e.hyperbolic = e.trace > 2;
  e.translation_length = translation_length_from_trace(e.trace);
}

//! The element of an SL(2,R) matrix (its Lorentz and SU(1,1) forms derived from it).
FuchsianElement element_from_sl2r(const Eigen::Matrix2d& a) {
  FuchsianElement e = fuchsian_element(lorentz_matrix(su11_from_sl2r(a)));
  e.sl2r = a;
  set_trace(e);
  return e;
}

//! \throw InvalidInput as compute_fuchsian_group documents.
void check_fuchsian_group_input(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                const CutGraph& cut, const HyperbolicLayout& layout,
                                const FuchsianGroupOptions& options) {
  const std::string who = "compute_fuchsian_group";
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(who + ": invalid options: " + why);
  if (edge_lengths.size() != at(tri.n_edges()))
    throw InvalidInput(who + ": " + std::to_string(edge_lengths.size()) + " edge lengths, triangulation " +
                       std::to_string(tri.n_edges()) + " edges");
  if (layout.corner_copy.size() != at(tri.n_halfedges()))
    throw InvalidInput(who + ": layout has " + std::to_string(layout.corner_copy.size()) + " corners, triangulation " +
                       std::to_string(tri.n_halfedges()) + " halfedges");
  if (cut.is_cut_edge.size() != at(tri.n_edges()) || cut.loop_count_of_edge.size() != at(tri.n_edges()) ||
      cut.loop_closing_side.size() != cut.loops.size())
    throw InvalidInput(who + ": cut graph does not match the triangulation");
  if (!tri.has_boundary() && tri.euler_characteristic() >= 0)
    throw InvalidInput(who + ": a closed surface with Euler characteristic " + std::to_string(tri.euler_characteristic()) +
                       " has no hyperbolic structure (χ < 0 needed)");
}

//! The placement of every face of the layout (its frame, atlas/hyperbolic/dd_development.h, in the
//! layout's frame: the root face's first halfedge from the origin along the positive real axis,
//! as layout_hyperbolic_disk puts it), composed chart to chart along the layout's gluing tree in
//! double-double: a face glued across h (h in the new face) is P_{face(twin h)} · across(twin h).
std::vector<dd::Sl2> face_placements(const IntrinsicTriangulation& tri, const dd::Frames& frames,
                                     const HyperbolicLayout& layout) {
  std::vector<dd::Sl2> P(at(tri.n_faces()));
  for (int f : layout.face_order) {
    const int h = layout.parent_halfedge[at(f)];
    if (h >= 0) P[at(f)] = P[at(tri.face(tri.twin(h)))] * frames.across(tri.twin(h));
  }
  return P;
}

//! Generator g of cut loop k, chart to chart: with h its closing side (left copy face(h), right
//! copy face(twin h)), a point y of the edge sits at P_{face h} y on the left and at
//! P_{face twin h} across(h)⁻¹ y on the right, so g = P_{face twin h} across(h)⁻¹ P_{face h}⁻¹
//! (double-double). side_residual then measures g on every vertex copy of the chain of the
//! closing side (the maximal run of the loop's sides through it whose inner vertices have cut
//! degree 2, the chains compute_deck_transformations picks), also in double-double: the closure
//! of the developed metric across the cut, free of the domain's distance from the origin.
//! Returns the pairing; none when the loop has no interior closing side.
std::optional<dd::Sl2> fit_side_pairing(const IntrinsicTriangulation& tri, const dd::Frames& frames,
                                        const std::vector<dd::Sl2>& P,
                                        const CutGraph& cut, const std::vector<int>& degree, int k,
                                        FuchsianGenerator& g) {
  g.loop = k;
  const std::vector<int>& sides = cut.loops[at(k)];
  const int closing = cut.loop_closing_side[at(k)];
  const auto cit = std::find(sides.begin(), sides.end(), closing);
  if (closing < 0 || tri.twin(closing) < 0 || cit == sides.end()) return std::nullopt;
  const int m = static_cast<int>(sides.size()), c = static_cast<int>(cit - sides.begin());
  auto chain_side = [&](int i) {
    const int s = sides[at(i)];
    return s >= 0 && tri.twin(s) >= 0 && cut.loop_count_of_edge[at(tri.edge(s))] == 1;
  };
  int lo = c, hi = c;
  while (hi + 1 < m && degree[at(tri.head(sides[at(hi)]))] == 2 && chain_side(hi + 1)) ++hi;
  while (lo > 0 && degree[at(tri.tail(sides[at(lo)]))] == 2 && chain_side(lo - 1)) --lo;
  const dd::Sl2 G = dd::normalised(P[at(tri.face(tri.twin(closing)))] *
                                   dd::inverse(frames.across(closing)) *
                                   dd::inverse(P[at(tri.face(closing))]));
  g.element = element_from_sl2r(dd::to_matrix<double>(G));
  g.side_edges = hi - lo + 1;
  // The corner at tail(x) in face(x): frame P_{face x} E_x (its origin is the corner).
  auto corner = [&](int x) { return P[at(tri.face(x))] * frames.edge_in_face(x); };
  dd_real residual = 0.0;
  for (int i = lo; i <= hi; ++i) {
    const int h = sides[at(i)], o = tri.twin(h);
    const dd_real a = dd::distance(G * corner(h), corner(tri.next(o)));  // tail(h)
    const dd_real b = dd::distance(G * corner(tri.next(h)), corner(o));  // head(h)
    if (a > residual) residual = a;
    if (b > residual) residual = b;
  }
  g.side_residual = to_double(residual);
  const int h_lo = sides[at(lo)], h_hi = sides[at(hi)];
  g.end_point_distance_mismatch =
      std::abs(to_double(dd::distance(corner(h_lo), corner(tri.next(h_hi))) -
                         dd::distance(corner(tri.next(tri.twin(h_lo))), corner(tri.twin(h_hi)))));
  return G;
}

//! The generators of every cut loop (out.generators, applicable, all_hyperbolic, min_trace,
//! max_side_residual); returns their Lorentz matrices, the identity for a loop not fitted.
std::vector<Eigen::Matrix3d> fit_side_pairings(const IntrinsicTriangulation& tri, const std::vector<double>& lengths,
                                               const CutGraph& cut, const HyperbolicLayout& layout, FuchsianGroup& out,
                                               std::vector<dd::Sl2>& exact) {
  std::vector<int> degree(at(tri.n_vertices()), 0);  // cut degree
  for (int h = 0; h < tri.n_halfedges(); ++h)
    if (cut.is_cut_edge[at(tri.edge(h))]) ++degree[at(tri.tail(h))];
  const dd::Frames frames(tri, lengths, "compute_fuchsian_group");
  const std::vector<dd::Sl2> P = face_placements(tri, frames, layout);
  const int n_loops = static_cast<int>(cut.loops.size());
  out.generators.resize(at(n_loops));
  out.applicable = n_loops > 0;
  out.all_hyperbolic = n_loops > 0;
  out.min_trace = n_loops > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  std::vector<Eigen::Matrix3d> pairings(at(n_loops), Eigen::Matrix3d::Identity());
  exact.assign(at(n_loops), dd::Sl2{});
  for (int k = 0; k < n_loops; ++k) {
    FuchsianGenerator& g = out.generators[at(k)];
    const std::optional<dd::Sl2> G = fit_side_pairing(tri, frames, P, cut, degree, k, g);
    if (!G) {
      out.applicable = false;
      continue;
    }
    exact[at(k)] = *G;
    pairings[at(k)] = g.element.lorentz;
    out.max_side_residual = std::max(out.max_side_residual, g.side_residual);
    out.all_hyperbolic = out.all_hyperbolic && g.element.hyperbolic;
    out.min_trace = std::min(out.min_trace, g.element.trace);
  }
  return pairings;
}

//! The cut disk's boundary word in the loop letters (DeckTransformations' convention), and the
//! copy of the base vertex at corner 0 of the word (on the disk's boundary between the last
//! closing side and the first: the lift where the holonomies are based); −1 if none.
int read_boundary_word(const IntrinsicTriangulation& tri, const CutGraph& cut, const HyperbolicLayout& layout,
                       std::vector<int>& word) {
  const CutSurface s = cut_open(tri, cut.is_cut_edge);
  std::vector<int> letter_of_edge(at(tri.n_edges()), 0);
  for (std::size_t k = 0; k < cut.loops.size(); ++k)
    letter_of_edge[at(side_edge(tri, cut.loop_closing_side[k]))] = static_cast<int>(k) + 1;
  if (!s.is_disk) return -1;
  for (int h : s.boundary[0]) {
    const int l = letter_of_edge[at(tri.edge(h))];
    if (l != 0) word.push_back(h == cut.loop_closing_side[at(l - 1)] ? l : -l);
  }
  if (word.empty()) return -1;
  const std::vector<int>& bd = s.boundary[0];
  const int nb = static_cast<int>(bd.size());
  int j0 = 0;
  while (j0 < nb && letter_of_edge[at(tri.edge(bd[at(j0)]))] == 0) ++j0;
  for (int step = 0; step < nb && j0 < nb; ++step) {
    const int h = bd[at(((j0 - step) % nb + nb) % nb)];
    if (step > 0 && letter_of_edge[at(tri.edge(h))] != 0) break;  // reached the previous closing side
    if (tri.tail(h) == cut.base_vertex) return layout.corner_copy[at(h)];
  }
  return -1;
}

//! The boost taking the origin to the hyperboloid point b. Conjugating by its inverse (the base
//! frame) puts a loop holonomy's entries at ~cosh(length) instead of ~cosh(length + 2r) in the
//! layout's frame, so the products of the relation lose that much less to rounding.
Eigen::Matrix3d boost_from_origin(const Eigen::Vector3d& b) {
  Eigen::Matrix3d B = Eigen::Matrix3d::Identity();
  const Eigen::Vector2d xy(b.x(), b.y());
  B.topLeftCorner<2, 2>() += xy * xy.transpose() / (1 + b.z());
  B.topRightCorner<2, 1>() = xy;
  B.bottomLeftCorner<1, 2>() = xy.transpose();
  B(2, 2) = b.z();
  return B;
}

//! α_i, β_i from the loop holonomies developed along the loops (long double, reference-face
//! frame): accurate to ~1e-14, where products of the side pairings lose e^(domain diameter)
//! per factor; their words in the pairings, and the canonical relation in SO⁺(2,1) and SL(2,R).
//! \pre out.holonomies.ok and out.canonical.ok.
void canonical_elements(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                        const CutGraph& cut, FuchsianGroup& out) {
  const std::vector<GroupWord> hol = holonomy_words(out.boundary_word, static_cast<int>(cut.loops.size()));
  for (std::size_t i = 0; i < out.canonical.a.size() && !hol.empty(); ++i) {
    out.alpha_words.push_back(in_pairings(out.canonical.a[i], hol));
    out.beta_words.push_back(in_pairings(out.canonical.b[i], hol));
  }
  out.developed = develop_loop_holonomies(tri, edge_lengths, cut, out.boundary_word, LoopSide::left);
  out.developed_right = develop_loop_holonomies(tri, edge_lengths, cut, out.boundary_word, LoopSide::right);
  out.developed_relation_residual =
      static_cast<double>(std::max(out.developed.boundary_word_residual, out.developed_right.boundary_word_residual));
  Matrix2ld P = Matrix2ld::Identity();
  Eigen::Matrix3d L = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < out.canonical.a.size(); ++i) {
    const Matrix2ld a = evaluate_holonomy_word(out.developed.loop, out.canonical.a[i]);
    const Matrix2ld b = evaluate_holonomy_word(out.developed.loop, out.canonical.b[i]);
    P = P * a * b * inverse_sl2(a) * inverse_sl2(b);
    out.alpha.push_back(element_from_sl2r(a.cast<double>()));
    out.beta.push_back(element_from_sl2r(b.cast<double>()));
    const FuchsianElement &x = out.alpha.back(), &y = out.beta.back();
    L = L * x.lorentz * y.lorentz * lorentz_inverse(x.lorentz) * lorentz_inverse(y.lorentz);
  }
  out.canonical_relation_product = L;
  out.canonical_relation_residual = max_entry_from_identity(L);
  out.sl2r_relation_product = P.cast<double>();
  const long double plus = (P - Matrix2ld::Identity()).cwiseAbs().maxCoeff();
  const long double minus = (P + Matrix2ld::Identity()).cwiseAbs().maxCoeff();
  out.sl2r_relation_sign = plus <= minus ? 1 : -1;
  out.sl2r_relation_residual = static_cast<double>(std::min(plus, minus));
}

//! The vertex-cycle relation in the side pairings (layout frame): relation_word, its products
//! and residuals (FuchsianGroup); left at their defaults when the word is no one-vertex schema.
void vertex_cycle_relation(const std::vector<Eigen::Matrix3d>& pairings, const std::vector<dd::Sl2>& exact,
                           FuchsianGroup& out) {
  const int n = static_cast<int>(out.boundary_word.size());
  if (n != 2 * static_cast<int>(pairings.size()) || n == 0) return;
  std::vector<int> partner(at(n), -1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (out.boundary_word[at(j)] == -out.boundary_word[at(i)]) partner[at(i)] = j;
  if (std::count(partner.begin(), partner.end(), -1) != 0) return;
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  dd::Sl2 Q;  // in double-double from the chart-to-chart pairings, then rounded
  int i = 0, steps = 0;
  do {
    const int x = out.boundary_word[at(i)];
    const Eigen::Matrix3d& g = pairings[at(std::abs(x) - 1)];
    const dd::Sl2& a = exact[at(std::abs(x) - 1)];
    P = P * (x > 0 ? lorentz_inverse(g) : g);
    Q = Q * (x > 0 ? dd::inverse(a) : a);
    out.relation_word.push_back(-x);
    i = (partner[at(i)] + 1) % n;
    ++steps;
  } while (i != 0 && steps <= n);
  out.lorentz_relation_product = P;
  out.relation_product = dd::to_matrix<double>(Q);
  out.relation_residual =
      steps == n ? to_double(dd::distance_from_plus_minus_identity(Q)) : std::numeric_limits<double>::infinity();
  out.lorentz_relation_residual = steps == n ? max_entry_from_identity(P) : std::numeric_limits<double>::infinity();
}

}  // namespace

bool FuchsianGroupOptions::is_valid(std::string* why) const {
  if (!(tolerance > 0) || !std::isfinite(tolerance)) {
    if (why) *why = "tolerance must be positive and finite";
    return false;
  }
  return true;
}

FuchsianElement fuchsian_element(const Eigen::Matrix3d& lorentz) {
  FuchsianElement e;
  e.lorentz = lorentz;
  e.su11 = su11_from_lorentz(lorentz);
  e.sl2r = sl2r_from_su11(e.su11);
  set_trace(e);
  return e;
}

FuchsianGroup compute_fuchsian_group(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                     const CutGraph& cut, const HyperbolicLayout& layout,
                                     const FuchsianGroupOptions& options) {
  const auto t_total = Clock::now();
  check_fuchsian_group_input(tri, edge_lengths, cut, layout, options);
  FuchsianGroup out;
  if (tri.has_boundary()) {
    out.message = "surfaces with boundary: not done (the group of a geodesic-boundary surface is free)";
    out.timings.total = seconds_since(t_total);
    return out;
  }
  if (!layout.is_disk) {
    out.message = "the layout is not of a disk";
    return out;
  }

  auto t = Clock::now();
  std::vector<dd::Sl2> exact;
  const std::vector<Eigen::Matrix3d> pairings = fit_side_pairings(tri, edge_lengths, cut, layout, out, exact);
  out.timings.generators = seconds_since(t);
  if (!out.applicable) {
    out.message = "a cut loop has no interior closing side";
    out.timings.total = seconds_since(t_total);
    return out;
  }

  // ---- canonical generators and the relation ----
  t = Clock::now();
  const int base_copy = read_boundary_word(tri, cut, layout, out.boundary_word);
  if (base_copy >= 0) out.base_frame = lorentz_inverse(boost_from_origin(layout.copy_point[at(base_copy)]));
  std::vector<Eigen::Matrix3d> based(pairings.size());
  for (std::size_t k = 0; k < pairings.size(); ++k)
    based[k] = out.base_frame * pairings[k] * lorentz_inverse(out.base_frame);
  HolonomyGroup lorentz;
  lorentz.inverse = [](const Eigen::Matrix3d& m) { return lorentz_inverse(m); };
  lorentz.identity_residual = max_entry_from_identity;
  out.holonomies = loop_holonomies(out.boundary_word, based, lorentz);
  out.canonical = canonical_generators(out.boundary_word);
  if (out.holonomies.ok && out.canonical.ok) canonical_elements(tri, edge_lengths, cut, out);
  vertex_cycle_relation(pairings, exact, out);
  out.timings.canonical = seconds_since(t);

  if (!out.holonomies.ok || !out.canonical.ok)
    out.message = "the boundary word is not a one-vertex schema: " + out.canonical.message;
  else if (!out.all_hyperbolic)
    out.message = "a generator is not hyperbolic (|tr| = " + format_g(out.min_trace) + ")";
  else if (out.max_side_residual > options.tolerance)
    out.message = "side residual " + format_g(out.max_side_residual);
  else if (out.relation_residual > options.tolerance)
    out.message = "relation residual " + format_g(out.relation_residual);
  out.ok = out.message.empty();
  out.timings.total = seconds_since(t_total);
  return out;
}

}  // namespace msp
