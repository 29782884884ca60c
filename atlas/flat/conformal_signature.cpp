#include "msp/atlas/flat/conformal_signature.h"

#include "msp/core/stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/core/errors.h"

namespace msp {
namespace {

using Complex = std::complex<double>;
std::size_t at(int i) { return static_cast<std::size_t>(i); }
Complex complex_of(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

SignatureType classify(int genus, int boundary_loops) {
  if (boundary_loops == 0)
    return genus == 0 ? SignatureType::sphere : genus == 1 ? SignatureType::torus : SignatureType::polygon;
  if (genus == 0) return boundary_loops == 1 ? SignatureType::disk : SignatureType::circle_domain;
  return SignatureType::polygon;
}

void torus_signature(const ConformalSignatureOptions& options, ConformalSignature& s) {
  const std::vector<DeckTransformation>& g = s.deck.loops;
  if (g.size() != 2 || !g[0].applicable || !g[1].applicable) {
    s.message = "the torus cut graph does not have two handle loops with deck transformations";
    return;
  }
  s.lattice = reduce_lattice(complex_of(g[0].translation), complex_of(g[1].translation));
  s.max_translation_angle = std::max(std::abs(g[0].angle), std::abs(g[1].angle));
  s.translations = s.max_translation_angle <= options.translation_angle_tolerance;
  if (!s.translations) s.message = "the deck transformations are not translations (the metric is not flat enough)";
  s.ok = true;
}

void circle_domain_signature(const ConformalSignatureOptions& options, ConformalSignature& s) {
  const IntrinsicTriangulation& tri = s.metric.flow.triangulation;
  const PlanarLayout& layout = s.layout;
  const std::vector<BoundaryLoopSides> loops = boundary_loops(tri);
  // The loops' multiplicities from the solved targets: Σ K̄ over loop k is 2π m_k.
  std::vector<int> order;  // outer first, then the inner loops in boundary_loops order
  std::vector<int> multiplicity;
  for (const BoundaryLoopSides& loop : loops) {
    double total = 0;
    for (int v : loop.vertices) total += s.metric.target_curvature[at(v)];
    multiplicity.push_back(static_cast<int>(std::lround(total / (2 * std::numbers::pi))));
  }
  for (std::size_t k = 0; k < loops.size(); ++k)
    if (multiplicity[k] == 1) order.push_back(static_cast<int>(k));
  if (order.size() != 1) {
    s.message =
        "the uniform flat metric has " + std::to_string(order.size()) + " loops of total curvature 2pi (1 expected)";
    return;
  }
  for (std::size_t k = 0; k < loops.size(); ++k)
    if (static_cast<int>(k) != order[0]) order.push_back(static_cast<int>(k));

  // Copies of one vertex coincide when the holonomy is trivial.
  std::vector<int> first_copy(at(tri.n_vertices()), -1);
  for (std::size_t c = 0; c < layout.copy_vertex.size(); ++c) {
    int& f = first_copy[at(layout.copy_vertex[c])];
    if (f < 0) f = static_cast<int>(c);
    s.max_copy_mismatch = std::max(s.max_copy_mismatch, (layout.copy_uv[c] - layout.copy_uv[at(f)]).norm());
  }
  s.max_copy_mismatch /= layout.diameter > 0 ? layout.diameter : 1.0;

  std::vector<Circle> fitted;
  for (int k : order) {
    const BoundaryLoopSides& loop = loops[at(k)];
    std::vector<Complex> points;
    for (int h : loop.halfedges) points.push_back(complex_of(layout.corner_uv[at(h)]));
    const CircleFit fit = fit_circle(points, options.circle_fit_iterations);
    SignatureCircle c;
    c.boundary_loop = k;
    c.multiplicity = multiplicity[at(k)];
    c.vertices = loop.vertices;
    c.layout_circle = fit.circle;
    c.fit_residual = fit.max_residual;
    s.circles.push_back(std::move(c));
    fitted.push_back(fit.circle);
  }
  const NormalizedCircleDomain normalized = normalize_circle_domain(fitted);
  s.normalization = normalized.automorphism;
  for (std::size_t i = 0; i < s.circles.size(); ++i) {
    SignatureCircle& c = s.circles[i];
    c.circle = normalized.circles[i];
    c.fit_residual /= normalized.outer_radius;
    s.max_circle_fit_residual = std::max(s.max_circle_fit_residual, c.fit_residual);
  }
  if (s.circles.size() == 2) s.annulus_radius_ratio = s.circles[1].circle.radius;
  s.ok = true;
}

}  // namespace

const char* to_string(SignatureType type) {
  switch (type) {
    case SignatureType::torus:
      return "torus";
    case SignatureType::circle_domain:
      return "circle_domain";
    case SignatureType::polygon:
      return "polygon";
    case SignatureType::disk:
      return "disk";
    case SignatureType::sphere:
      return "sphere";
  }
  return "unknown";
}

bool ConformalSignatureOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "conformal signature: " + m;
    return false;
  };
  if (!flow.is_valid(why)) return false;
  if (!flow.fixed_vertices.empty()) return fail("fixed vertices do not apply (the metric is the uniform flat metric)");
  if (circle_fit_iterations < 0) return fail("circle_fit_iterations " + std::to_string(circle_fit_iterations) + " < 0");
  if (!(translation_angle_tolerance >= 0) || !std::isfinite(translation_angle_tolerance))
    return fail("translation_angle_tolerance " + format_g(translation_angle_tolerance) + " is not >= 0");
  return true;
}

LatticeModulus reduce_lattice(Complex omega1, Complex omega2) {
  for (const Complex w : {omega1, omega2})
    if (!std::isfinite(w.real()) || !std::isfinite(w.imag()) || std::abs(w) == 0)
      throw InvalidInput("reduce_lattice: generator (" + std::to_string(w.real()) + ", " + std::to_string(w.imag()) +
                         ") is zero or not finite");
  if (std::abs((omega2 * std::conj(omega1)).imag()) <= 1e-12 * std::abs(omega1) * std::abs(omega2))
    throw InvalidInput("reduce_lattice: the generators are parallel (no lattice)");
  LatticeModulus m;
  m.omega1 = omega1;
  m.omega2 = omega2;
  // u1 = c ω₂ + d ω₁, u2 = a ω₂ + b ω₁.
  Complex u1 = omega1, u2 = omega2;
  long long a = 1, b = 0, c = 0, d = 1;
  if ((u2 / u1).imag() < 0) {
    u2 = -u2;
    a = -a;
    b = -b;
  }
  for (int guard = 0; guard < 10000; ++guard) {
    const double n = std::round((u2 / u1).real());  // T^{−n}: τ ↦ τ − n
    if (n != 0) {
      u2 -= n * u1;
      a -= static_cast<long long>(n) * c;
      b -= static_cast<long long>(n) * d;
      ++m.steps;
    }
    if (std::abs(u2) >= std::abs(u1)) break;
    // S: (u1, u2) ↦ (u2, −u1), τ ↦ −1/τ; keeps the orientation.
    const Complex t = u1;
    u1 = u2;
    u2 = -t;
    const long long ta = a, tb = b;
    a = -c;
    b = -d;
    c = ta;
    d = tb;
    ++m.steps;
  }
  m.reduced1 = u1;
  m.reduced2 = u2;
  m.tau = u2 / u1;
  m.integer_matrix = {a, b, c, d};
  return m;
}

ConformalSignature compute_conformal_signature(const TriangleMesh& mesh, const ConformalSignatureOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  const auto t_start = Clock::now();
  ConformalSignature s;
  FlatMetricOptions fo;
  fo.boundary = BoundaryMode::circle;  // the uniform flat metric on every open surface (§5.1)
  fo.singular_vertex = options.singular_vertex;
  fo.flow = options.flow;
  s.metric = compute_flat_metric(mesh, fo);
  s.timings.metric = s.timings.total = seconds_since(t_start);
  s.genus = s.metric.genus;
  s.boundary_loops = s.metric.boundary_loops;
  s.type = classify(s.genus, s.boundary_loops);
  if (!s.metric.ok) {
    s.message = "the flat metric did not converge (" + s.metric.message + "): no signature";
    return s;
  }
  if (s.type == SignatureType::disk || s.type == SignatureType::sphere) {
    s.message = std::string("a ") + to_string(s.type) + " is conformally trivial: there is no signature";
    s.ok = true;
    return s;
  }

  const IntrinsicTriangulation& tri = s.metric.flow.triangulation;
  auto t = Clock::now();
  CutGraphOptions co;
  if (!s.metric.singular_vertices.empty() && !s.metric.singular_vertices[0].star_removed)
    co.base_vertex = s.metric.singular_vertices[0].vertex;  // refinement keeps the input indices
  s.cut = compute_cut_graph(tri, co);
  s.timings.cut = seconds_since(t);
  if (!s.cut.check.ok) {
    s.message = "the cut graph is not a valid system of loops: " + s.cut.check.message;
    s.timings.total = seconds_since(t_start);
    return s;
  }
  t = Clock::now();
  s.layout = layout_cut_disk(tri, s.cut.is_cut_edge);
  s.timings.layout = seconds_since(t);
  t = Clock::now();
  s.deck = compute_deck_transformations(tri, s.cut, s.layout);
  s.timings.deck = seconds_since(t);

  t = Clock::now();
  switch (s.type) {
    case SignatureType::torus:
      torus_signature(options, s);
      break;
    case SignatureType::circle_domain:
      circle_domain_signature(options, s);
      break;
    case SignatureType::polygon:
      s.polygon = fundamental_polygon(tri, s.cut, s.layout);
      s.ok = true;
      break;
    case SignatureType::disk:
    case SignatureType::sphere:
      break;
  }
  s.timings.signature = seconds_since(t);
  s.timings.total = seconds_since(t_start);
  return s;
}

}  // namespace msp
