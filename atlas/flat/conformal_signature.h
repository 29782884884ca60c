#pragma once
//! Conformal signatures (Jin, Kim, Luo, Lee, Gu, "Conformal surface
//! parameterization using Euclidean Ricci flow", §5.2 "Intrinsic conformal mesh signature"): numbers
//! read off a canonical flat metric that tell conformally different surfaces apart.
//!   torus (closed, genus 1): the flat metric's deck translations ω₁, ω₂ generate a lattice; its
//!     modulus τ = ω₂/ω₁, reduced by SL(2, Z) to the standard fundamental domain
//!     Im τ > 0, |Re τ| ≤ 1/2, |τ| ≥ 1 (Gauss–Lagrange reduction), is a complete invariant.
//!   circle domain (genus 0, b ≥ 2 boundary loops): the uniform flat metric (§5.1, boundary mode
//!     circle) develops into the unit disk minus b − 1 disks; the circles, normalised by the disk
//!     automorphisms (atlas/flat/circle_domain.h), and for b = 2 the annulus radius ratio e^{−2π Mod}.
//!     The uniform flat metric itself is unique only up to those automorphisms (each maps a circle
//!     domain to a circle domain); the normalised circles do not depend on which one is found.
//!   polygon (closed genus g ≥ 2 with its one-cone metric, open surfaces other than the above): the
//!     fundamental polygon's side lengths and corner angles (atlas/flat/fundamental_polygon.h).
//!   disk (genus 0, b = 1) and sphere (closed genus 0): conformally trivial (Riemann mapping,
//!     uniformisation), nothing to report.
//! Pipeline: compute_flat_metric → compute_cut_graph (base: the singular vertex, if any) →
//! layout_cut_disk → compute_deck_transformations, then the type's own step.
#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "msp/atlas/flat/circle_domain.h"
#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/flat/deck_transformations.h"
#include "msp/atlas/metric/flat_metric.h"
#include "msp/atlas/flat/fundamental_polygon.h"
#include "msp/atlas/charts/planar_layout.h"
#include "msp/core/triangle_mesh.h"

namespace msp {

enum class SignatureType { torus, circle_domain, polygon, disk, sphere };
const char* to_string(SignatureType type);  //!< "torus", "circle_domain", "polygon", "disk", "sphere"

struct ConformalSignatureOptions {
  //! The flat metric's flow: tolerance (radians), iteration budget, progress. Boundary mode and
  //! cones are not options: open surfaces always get the uniform flat metric (circle mode), closed
  //! ones the automatic cone (none for tori).
  RicciFlowOptions flow;
  std::optional<int> singular_vertex;  //!< closed genus ≥ 2: force the cone vertex (input index)
  int circle_fit_iterations = 20;      //!< Gauss–Newton iterations of each circle fit
  //! Torus: LatticeModulus is meaningful only if both generators are translations, i.e. rotate by
  //! at most this (radians); ConformalSignature::translations says whether they do.
  double translation_angle_tolerance = 1e-8;
  bool is_valid(std::string* why = nullptr) const;
};

//! A lattice basis and its reduction. reduced1 = c ω₂ + d ω₁, reduced2 = a ω₂ + b ω₁ with
//! integer_matrix = {a, b, c, d}, det = ±1 (−1 when the input basis was negatively oriented).
struct LatticeModulus {
  std::complex<double> omega1, omega2;      //!< as given
  std::complex<double> reduced1, reduced2;  //!< shortest vector first, Im(reduced2/reduced1) > 0
  std::complex<double> tau;                 //!< reduced2 / reduced1, in the standard domain
  std::array<long long, 4> integer_matrix{1, 0, 0, 1};
  int steps = 0;  //!< reduction steps (swaps and translations)
};

//! Gauss–Lagrange reduction of the lattice Z ω₁ + Z ω₂: orient the basis (ω₂ ↦ −ω₂ if
//! Im(ω₂/ω₁) < 0), then repeat τ ↦ τ − round(Re τ) and, while |τ| < 1, τ ↦ −1/τ (the SL(2, Z)
//! generators T, S acting on the basis). On the boundary of the domain the representative is not
//! unique (τ ~ τ − 1 for Re τ = ±1/2, τ ~ −1/τ for |τ| = 1); rounding decides there.
//! \throw InvalidInput if a generator is zero or not finite, or they are (numerically) parallel.
LatticeModulus reduce_lattice(std::complex<double> omega1, std::complex<double> omega2);

//! One boundary circle of a circle domain.
struct SignatureCircle {
  int boundary_loop = -1;     //!< index in boundary_loops(metric.flow.triangulation)
  int multiplicity = 0;       //!< m_k: total geodesic curvature 2π m_k (+1 outer, −1 inner)
  std::vector<int> vertices;  //!< the loop's vertices (metric.mesh indices = input indices)
  Circle layout_circle;       //!< fitted in the layout (flat-metric units)
  Circle circle;              //!< after the normalisation (outer = unit circle)
  double fit_residual = 0;    //!< max distance of a loop vertex from layout_circle / outer radius
};

struct ConformalSignatureTimings {  //!< seconds, wall clock
  double metric = 0, cut = 0, layout = 0, deck = 0, signature = 0, total = 0;
};

struct ConformalSignature {
  SignatureType type = SignatureType::disk;
  //! The type's fields below hold the signature (true for disk and sphere, which have none);
  //! false when the metric did not converge (metric.ok) or a step could not be done.
  bool ok = false;
  std::string message;  //!< why not, when !ok; the note on disk and sphere
  int genus = 0, boundary_loops = 0;
  FlatMetricResult metric;
  CutGraph cut;
  PlanarLayout layout;
  DeckTransformations deck;

  // ---- torus ----
  LatticeModulus lattice;
  double max_translation_angle = 0;  //!< max |rotation angle| of the two generators (radians)
  bool translations = false;         //!< max_translation_angle ≤ translation_angle_tolerance

  // ---- circle domain ----
  //! Outer circle first (the loop of multiplicity +1: the longest in the input metric, as
  //! default_circle_multiplicities chooses), then the inner ones in the order of
  //! boundary_loops(metric.flow.triangulation) (the first of them is made concentric, the second
  //! gets its centre on the positive real axis).
  std::vector<SignatureCircle> circles;
  std::optional<double> annulus_radius_ratio;  //!< b = 2: inner / outer radius after normalisation
  DiskAutomorphism normalization;              //!< applied after z ↦ (z − c₀)/r₀
  //! Max distance between two copies of one vertex in the layout / layout diameter. The smooth
  //! uniform flat metric has trivial holonomy (copies coincide); the discrete circle condition
  //! turns each boundary vertex by m_k π (ℓ_{i−1,i} + ℓ_{i,i+1}) / L_k, a midpoint rule, so a
  //! boundary polygon closes only up to O(ℓ³/ρ²) per edge: tiny on uniformly sampled circles,
  //! large on coarse holes of irregular edges (docs/benchmarks.md).
  double max_copy_mismatch = 0;
  double max_circle_fit_residual = 0;  //!< max of SignatureCircle::fit_residual

  // ---- polygon ----
  FundamentalPolygon polygon;

  ConformalSignatureTimings timings;
};

//! \pre mesh is one connected, oriented, manifold surface (as compute_flat_metric requires).
//! \throw InvalidInput for invalid options or a mesh compute_flat_metric refuses.
ConformalSignature compute_conformal_signature(const TriangleMesh& mesh, const ConformalSignatureOptions& options = {});

}  // namespace msp
