#include "msp/atlas/metric/flat_metric.h"

#include "msp/core/stopwatch.h"

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/metric/circle_packing_flow.h"
#include "msp/atlas/mesh/cone_refinement.h"
#include "msp/atlas/metric/singular_vertex_selection.h"
#include "msp/atlas/metric/uniform_flat_metric.h"
#include "msp/core/errors.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>

namespace msp {

const char* to_string(BoundaryMode mode) {
  switch (mode) {
    case BoundaryMode::free: return "free";
    case BoundaryMode::fixed: return "fixed";
    case BoundaryMode::circle: return "circle";
    case BoundaryMode::straight: return "straight";
  }
  return "?";
}

namespace {


//! Coincident vertices are no obstacle to the flow (it sees only the combinatorial surface and
//! its edge lengths), and a repaired mesh has them on purpose: the fan split of
//! core/manifold_repair.h copies a vertex per fan. So, as spline_domain.cpp does, they are not
//! refused here; the CLI refuses unrepaired duplicates before (apps/load_mesh.cpp).
void require_surface(const TriangleMesh& mesh, const Topology& topo) {
  ValidationReport r = validate_mesh(mesh, topo);
  r.duplicate_vertices = DefectSample{};
  if (r.has_errors() || r.has_repairable()) {
    std::string why;
    for (const std::string& m : r.messages("mesh")) why += "\n  " + m;
    throw InvalidInput("the mesh must be a clean manifold, oriented surface (run msp inspect --repair):" + why);
  }
  if (topo.components.size() != 1)
    throw InvalidInput("the mesh has " + std::to_string(topo.components.size()) +
                       " connected components; the flow needs exactly one surface");
}

//! Thurston's condition for a single vertex (Chow, Luo 2003, the existence theorem with
//! I = {v}: K̄_v > −Σ_{(e,v)∈Lk(v)} (π − Φ_e) + 2π χ({v})), i.e. the cone angle must be less than
//! the sum of (π − Φ_e) over the edges opposite v. Necessary (not sufficient) for the Thurston
//! flow to have a solution; checked so that a hopeless target is an error, not a stall.
void check_thurston_vertices(const IntrinsicTriangulation& tri, const UnifiedMetric& metric, const std::vector<double>& target) {
  constexpr double pi = std::numbers::pi;
  std::vector<double> capacity(static_cast<std::size_t>(tri.n_vertices()), 0.0);
  for (int h = 0; h < tri.n_halfedges(); ++h) {  // the corner at tail(prev(h)) is opposite edge(h)
    const double phi = std::acos(std::clamp(metric.eta[static_cast<std::size_t>(tri.edge(h))], -1.0, 1.0));
    capacity[static_cast<std::size_t>(tri.tail(tri.prev(h)))] += pi - phi;
  }
  for (int v = 0; v < tri.n_vertices(); ++v) {
    const double angle = (tri.is_boundary_vertex(v) ? pi : 2 * pi) - target[static_cast<std::size_t>(v)];
    if (angle >= capacity[static_cast<std::size_t>(v)])
      throw InvalidInput("the thurston scheme cannot reach the target at vertex " + std::to_string(v) + ": its angle " +
                         std::to_string(angle) + " is not below Σ(π − Φ) = " + std::to_string(capacity[static_cast<std::size_t>(v)]) +
                         " over its opposite edges (Thurston's condition; use --scheme yamabe)");
  }
}

//! Runs the circle-packing flow and reports it in the vertex-scaling result's terms: the final
//! metric as an (unflipped) intrinsic triangulation with the final lengths. If the flow ended
//! without positive finite lengths the result is not ok and its triangulation is empty.
RicciFlowResult circle_packing_as_flow_result(const IntrinsicTriangulation& tri, ConformalScheme scheme,
                                              const std::vector<double>& target, const RicciFlowOptions& flow,
                                              std::string& stop_reason, std::vector<double>& log_scale) {
  const UnifiedMetric metric = make_unified_metric(tri, scheme);
  if (scheme == ConformalScheme::thurston) check_thurston_vertices(tri, metric, target);
  CirclePackingFlowOptions o;
  static_cast<FlowControl&>(o) = flow;
  o.initial_u.clear();  // start from the scheme's own u0
  const CirclePackingFlowResult cp = circle_packing_flow(tri, metric, target, o);
  RicciFlowResult r;
  r.ok = cp.ok;
  r.message = cp.message;
  r.iterations = cp.iterations;
  r.error_history = cp.error_history;
  r.max_curvature_error = cp.max_curvature_error;
  r.u = cp.u;
  r.edge_lengths = cp.edge_lengths;
  stop_reason = to_string(cp.stop);
  // Length scale at a vertex: the radius ratio e^{u − u0}.
  log_scale.resize(cp.u.size());
  for (std::size_t v = 0; v < cp.u.size(); ++v) log_scale[v] = cp.u[v] - metric.u0[v];
  std::vector<Triangle> faces;
  std::vector<double> sides;
  bool finite = r.edge_lengths.size() == static_cast<std::size_t>(tri.n_edges());
  for (int f = 0; f < tri.n_faces() && finite; ++f) {
    int h = tri.face_halfedge(f);
    Triangle t{};
    for (int k = 0; k < 3; ++k, h = tri.next(h)) {
      t[static_cast<std::size_t>(k)] = tri.tail(h);
      const double l = r.edge_lengths[static_cast<std::size_t>(tri.edge(h))];
      finite = finite && std::isfinite(l) && l > 0;
      sides.push_back(l);
    }
    faces.push_back(t);
  }
  if (!finite) {
    r.ok = false;
    r.message = std::string("the ") + to_string(scheme) + " flow ended without a valid metric: " + cp.message;
    return r;
  }
  r.triangulation = IntrinsicTriangulation::from_lengths(tri.n_vertices(), faces, sides);
  return r;
}

//! Closed surfaces of genus 0 or >= 2: choose v* (or take the user's), then remove its star
//! (genus 0) or refine it to valence >= 4g (genus >= 2). Fills r.mesh, r.input_vertex,
//! r.singular_vertices, r.connectivity_changed and the selection / modification timings.
//! Returns false (r.message says why) if the automatic choice failed.
bool place_singular_vertex(const TriangleMesh& input, const Topology& topo, const FlatMetricOptions& options,
                         FlatMetricResult& r) {
  constexpr double pi = std::numbers::pi;
  const auto t = Clock::now();
  SingularVertexReport s;
  if (options.singular_vertex) {
    s.vertex = *options.singular_vertex;
    if (s.vertex < 0 || static_cast<std::size_t>(s.vertex) >= input.n_vertices() || topo.vertex_component[static_cast<std::size_t>(s.vertex)] < 0)
      throw InvalidInput("singular vertex " + std::to_string(s.vertex) + " is not a vertex of the surface (it has " +
                         std::to_string(input.n_vertices()) + " vertices)");
  } else {
    const SingularVertexChoice choice = choose_singular_vertex(IntrinsicTriangulation::from_mesh(input), options.singular_vertex_candidates);
    if (!choice.ok) {
      r.message = choice.message;
      return false;
    }
    s.vertex = choice.vertex;
  }
  r.timings.select = seconds_since(t);
  const auto t2 = Clock::now();
  s.target_curvature = 2 * pi * r.euler_characteristic;
  s.valence_before = vertex_face_count(input, s.vertex);
  if (r.euler_characteristic > 0) {  // the sphere: remove the star, flatten the disk
    StarRemoval removal = remove_vertex_star(input, s.vertex);
    if (removal.mesh.n_faces() == 0 || removal.mesh.n_vertices() <= static_cast<std::size_t>(s.valence_before))
      throw InvalidInput("the mesh is too coarse for the single-point construction: removing the star of vertex " +
                         std::to_string(s.vertex) + " leaves no interior vertex");
    r.mesh = std::move(removal.mesh);
    r.input_vertex = std::move(removal.new_to_old);
    s.star_removed = true;
    s.valence_after = 0;
  } else {  // genus >= 2: one cone of angle 2π(2g − 1) needs valence >= 4g
    StarRefinement refined = refine_vertex_star(input, s.vertex, 4 * r.genus);
    s.valence_after = refined.valence_after;
    r.mesh = std::move(refined.mesh);
    r.input_vertex.resize(r.mesh.n_vertices(), -1);
  }
  r.connectivity_changed = r.mesh.n_faces() != input.n_faces() || r.mesh.n_vertices() != input.n_vertices();
  r.singular_vertices.push_back(s);
  r.timings.modify = seconds_since(t2);
  return true;
}

struct Targets {
  std::vector<double> target;
  std::vector<int> multiplicities;  //!< circle mode: m_k per boundary loop
};

//! K̄ for the surface r.mesh (as `tri`): the cones, or zero inside and the boundary mode's
//! boundary; the free boundary marks the boundary vertices fixed in flow_options instead.
Targets assign_targets(const IntrinsicTriangulation& tri, const FlatMetricOptions& options, bool needs_cone,
                       FlatMetricResult& r, RicciFlowOptions& flow_options) {
  const bool has_boundary = tri.has_boundary();
  std::vector<double> target;
  std::vector<int> multiplicities;
  if (options.cones == ConeMode::user) {
    target = cone_targets(tri, options.user_cones);
    check_targets(tri, target, "cone file");
    for (const ConeSpec& c : options.user_cones)
      if (c.curvature != 0) r.singular_vertices.push_back({c.vertex, c.curvature, false, 0, 0});
  } else if (!has_boundary) {
    target = needs_cone ? single_cone_targets(tri, r.singular_vertices.front().vertex)
                        : std::vector<double>(static_cast<std::size_t>(tri.n_vertices()), 0.0);
    check_targets(tri, target, "target curvature");
  } else {
    switch (options.boundary) {
      case BoundaryMode::free:
        target.assign(static_cast<std::size_t>(tri.n_vertices()), 0.0);
        flow_options.fixed_vertices.assign(static_cast<std::size_t>(tri.n_vertices()), 0);
        for (int v = 0; v < tri.n_vertices(); ++v) flow_options.fixed_vertices[static_cast<std::size_t>(v)] = tri.is_boundary_vertex(v);
        break;
      case BoundaryMode::fixed:
        target = uniform_boundary_targets(tri);
        break;
      case BoundaryMode::straight:
        if (tri.euler_characteristic() != 0)
          throw InvalidInput("straight boundaries need Euler characteristic 0 (an annulus); this surface has χ = " +
                             std::to_string(tri.euler_characteristic()));
        target.assign(static_cast<std::size_t>(tri.n_vertices()), 0.0);
        break;
      case BoundaryMode::circle: {
        const std::vector<BoundaryLoopSides> loops = boundary_loops(tri);
        multiplicities = default_circle_multiplicities(tri, loops);
        target = circle_boundary_targets(tri, loops, multiplicities);
        break;
      }
    }
    if (options.boundary != BoundaryMode::free) check_targets(tri, target, std::string(to_string(options.boundary)) + " boundary");
  }

  return {std::move(target), std::move(multiplicities)};
}

//! Circle mode after the first flow: the paper's fixed-point iteration or Newton on the circle
//! condition (atlas/metric/uniform_flat_metric.h); updates r.flow, the iteration counts and target.
void solve_circle_boundaries(const IntrinsicTriangulation& tri, const FlatMetricOptions& options, const std::vector<int>& multiplicities,
                             RicciFlowOptions& flow_options, std::vector<double>& target, FlatMetricResult& r) {
  if (options.circle_solver == CircleSolver::fixed_point) {
    // The paper's iteration (Jin, Kim, Luo, Gu 2008, §5.1, steps 4-6).
    for (r.circle_iterations = 1; r.flow.ok && r.circle_iterations < options.max_circle_iterations; ++r.circle_iterations) {
      std::vector<double> updated = circle_boundary_targets(r.flow.triangulation, boundary_loops(r.flow.triangulation), multiplicities);
      double change = 0;
      for (std::size_t v = 0; v < updated.size(); ++v) change = std::max(change, std::abs(updated[v] - target[v]));
      target = std::move(updated);
      if (change < options.circle_tolerance) break;
      flow_options.initial_u = r.flow.u;
      r.flow = vertex_scaling_flow(tri, target, flow_options);
      r.total_iterations += r.flow.iterations;
    }
  } else {
    // Newton on the circle condition itself, from the first flow's metric.
    UniformFlatMetricOptions uo;
    uo.tolerance = options.flow.tolerance;
    uo.initial_u = r.flow.u;
    uo.progress = options.flow.progress;
    UniformFlatMetricResult uniform = uniform_flat_metric(tri, multiplicities, uo);
    r.circle_iterations = uniform.iterations;
    r.total_iterations += uniform.iterations;
    r.flow.ok = uniform.ok;
    r.flow.message = uniform.message;
    r.flow.u = uniform.u;
    r.flow.n_flips += uniform.n_flips;
    r.flow.error_history.insert(r.flow.error_history.end(), uniform.error_history.begin(), uniform.error_history.end());
    r.flow.triangulation = std::move(uniform.triangulation);
    r.flow.edge_lengths = r.flow.triangulation.edge_lengths();
    target = std::move(uniform.target_curvature);
  }
}

//! Curvature error, Gauss–Bonnet residual, area-normalised length scales, converged flag.
void diagnose(const IntrinsicTriangulation& tri, const FlatMetricOptions& options, bool circle_packing, bool fixed_point_circle,
              std::vector<double> target, std::vector<char> fixed_vertices, FlatMetricResult& r) {
  constexpr double pi = std::numbers::pi;
  r.target_curvature = std::move(target);
  r.fixed_vertices = std::move(fixed_vertices);
  const std::vector<double> k = r.flow.triangulation.curvatures();
  double sum = 0;
  for (std::size_t v = 0; v < k.size(); ++v) {
    sum += k[v];
    if (r.fixed_vertices.empty() || !r.fixed_vertices[v]) r.max_curvature_error = std::max(r.max_curvature_error, std::abs(k[v] - r.target_curvature[v]));
  }
  r.gauss_bonnet_residual = sum - 2 * pi * tri.euler_characteristic();
  // ln of the length scale per vertex: u/2 for vertex scaling, ln(γ/γ⁰) for circle packings;
  // shifted so that the total area is the input's.
  if (!circle_packing) {
    r.log_scale_offset.resize(r.flow.u.size());
    for (std::size_t v = 0; v < r.flow.u.size(); ++v) r.log_scale_offset[v] = 0.5 * r.flow.u[v];
  }
  const double area_ratio = tri.total_area() / r.flow.triangulation.total_area();
  const double c = std::isfinite(area_ratio) && area_ratio > 0 ? 0.5 * std::log(area_ratio) : 0.0;
  const auto [lo, hi] = std::minmax_element(r.log_scale_offset.begin(), r.log_scale_offset.end());
  r.log_scale_min = *lo + c;
  r.log_scale_max = *hi + c;
  r.ok = r.flow.ok && std::isfinite(r.max_curvature_error) && r.max_curvature_error < options.flow.tolerance;
  if (fixed_point_circle && r.circle_iterations >= options.max_circle_iterations) {
    r.ok = false;
    r.message = "circle boundary targets did not settle in " + std::to_string(options.max_circle_iterations) + " updates";
  } else {
    r.message = r.flow.message;
  }
}

}  // namespace

FlatMetricResult compute_flat_metric(const TriangleMesh& input, const FlatMetricOptions& options) {
  const auto t_start = Clock::now();
  FlatMetricResult r;
  const Topology topo = compute_topology(input);
  require_surface(input, topo);
  r.genus = topo.genus.value_or(0);
  r.boundary_loops = static_cast<int>(topo.boundary_loops.size());
  r.euler_characteristic = static_cast<int>(topo.euler_characteristic);
  r.timings.validate = seconds_since(t_start);
  const bool closed = r.boundary_loops == 0;

  r.mesh = input;
  r.input_vertex.resize(input.n_vertices());
  std::iota(r.input_vertex.begin(), r.input_vertex.end(), 0);

  // ---- the singular vertex (closed surfaces other than tori) ----
  const bool needs_cone = closed && r.euler_characteristic != 0 && options.cones == ConeMode::automatic;
  if (closed && r.euler_characteristic != 0 && options.cones == ConeMode::none)
    throw InvalidInput("a closed surface of genus " + std::to_string(r.genus) +
                       " has no flat metric without cones (Gauss-Bonnet: total curvature 2πχ = " +
                       std::to_string(2 * std::numbers::pi * r.euler_characteristic) + "); use --cones auto or a cone file");
  if (options.singular_vertex && !needs_cone)
    throw InvalidInput("--singular-vertex applies to closed surfaces of genus 0 or >= 2 with automatic cones");
  if (needs_cone && !place_singular_vertex(input, topo, options, r)) {
    r.timings.total = seconds_since(t_start);
    return r;
  }

  // ---- targets and the flow ----
  const auto t_flow = Clock::now();
  const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(r.mesh);
  const bool has_boundary = tri.has_boundary();
  RicciFlowOptions flow_options = options.flow;
  Targets targets = assign_targets(tri, options, needs_cone, r, flow_options);
  const bool circle_packing = options.scheme != ConformalScheme::vertex_scaling;
  if (circle_packing) {
    if (has_boundary && options.cones != ConeMode::user &&
        (options.boundary == BoundaryMode::free || options.boundary == BoundaryMode::circle))
      throw InvalidInput(std::string("the ") + to_string(options.scheme) +
                         " scheme supports closed surfaces, cone files and --boundary fixed|straight; free and circle "
                         "boundaries need the yamabe scheme");
    r.flow = circle_packing_as_flow_result(tri, options.scheme, targets.target, options.flow, r.stop_reason, r.log_scale_offset);
  } else {
    r.flow = vertex_scaling_flow(tri, targets.target, flow_options);
    r.stop_reason = to_string(r.flow.stop);
  }
  r.total_iterations = r.flow.iterations;
  if (r.flow.triangulation.n_faces() == 0) {  // the circle-packing flow left no valid metric
    r.message = r.flow.message;
    r.max_curvature_error = r.flow.max_curvature_error;
    r.timings.flow = seconds_since(t_flow);
    r.timings.total = seconds_since(t_start);
    return r;
  }
  const bool circle = options.boundary == BoundaryMode::circle && has_boundary && options.cones != ConeMode::user;
  if (circle) solve_circle_boundaries(tri, options, targets.multiplicities, flow_options, targets.target, r);
  r.timings.flow = seconds_since(t_flow);

  diagnose(tri, options, circle_packing, circle && options.circle_solver == CircleSolver::fixed_point, std::move(targets.target),
           std::move(flow_options.fixed_vertices), r);
  r.timings.total = seconds_since(t_start);
  return r;
}

}  // namespace msp
