#include "msp/spline/scan_fit.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "msp/atlas/metric/singular_vertex_selection.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"
#include "msp/core/stopwatch.h"
#include "msp/core/topology.h"
#include "msp/spline/dms_space.h"
#include "msp/spline/loop_space.h"
#include "msp/spline/scan_parameterization.h"
#include "msp/spline/subdivision_hole_fill.h"
#include "msp/spline/triangle_bvh.h"

namespace msp {
namespace {

//! Area-weighted vertex normals of a mesh (unit; zero for a vertex on no proper face).
std::vector<Vec3> vertex_normals(const TriangleMesh& m) {
  std::vector<Vec3> n(m.n_vertices(), Vec3::Zero());
  for (const Triangle& t : m.triangles) {
    const Vec3 a = (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
    for (int v : t) n[v] += a;
  }
  for (Vec3& v : n)
    if (v.norm() > 0) v.normalize();
  return n;
}

//! The surface the scan is projected onto: the triangulation's faces on the metric mesh's points
//! (the domain after the flow's intrinsic flips, straight in 3D), plus for genus 0 the removed
//! star as triangles (apex, a, b) appended. Faces that are not spline domain are flagged.
struct ProjectionSurface {
  TriangleMesh mesh;
  std::vector<char> excluded;
};
ProjectionSurface projection_surface(const SplineSpace& space, const std::vector<Vec3>& points, const HoleBoundary& hole) {
  const IntrinsicTriangulation& tri = space.triangulation();
  ProjectionSurface s;
  s.mesh.points = points;
  for (int f = 0; f < tri.n_faces(); ++f) {
    const std::array<int, 3> hs = tri.face_halfedges(f);
    s.mesh.triangles.push_back({tri.tail(hs[0]), tri.tail(hs[1]), tri.tail(hs[2])});
    s.excluded.push_back(!space.in_domain(f));
  }
  if (hole.star_removed && !hole.empty()) {
    const int apex = static_cast<int>(s.mesh.points.size());
    s.mesh.points.push_back(hole.apex);
    for (const HoleEdge& e : hole.edges) {
      s.mesh.triangles.push_back({apex, e.vertex_a, e.vertex_b});
      s.excluded.push_back(1);
    }
  }
  return s;
}

//! The layout is a development of valid triangles (the 1e-9 verification of the atlas may still
//! miss by rounding: that does not matter to a spline).
bool usable_layout(const FlatAtlasResult& a) {
  return a.metric.flow.triangulation.n_degenerate_faces() == 0 && a.layout.flipped_triangles == 0 &&
         a.layout.max_relative_edge_error < 1e-6;
}

//! The singular star's boundary in the domain is one loop through distinct vertices. On coarse
//! domains the star can touch itself (a link vertex reached twice around v*): then the hole's
//! boundary is not one simple loop (find_hole_boundary: "more than one loop") and that vertex's
//! domain faces form two fans (PowellSabinSpace refuses it). No hole: true. why: the reason.
bool simple_hole(const FlatAtlasResult& a, const TriangleMesh& domain_mesh, std::string* why = nullptr) {
  if (!a.metric.ok) return true;
  try {
    const HoleBoundary h = find_hole_boundary(a, domain_mesh);
    std::set<int> seen;
    for (const HoleEdge& e : h.edges)
      if (!seen.insert(e.vertex_a).second) {
        if (why) *why = "the singular star touches itself at vertex " + std::to_string(e.vertex_a);
        return false;
      }
    return true;
  } catch (const InvalidInput& e) {
    if (why) *why = e.what();
    return false;
  }
}

//! rms and max of the points' distances to a triangle mesh (closest points, through its BVH),
//! divided by diag; each point's distance / diag into `each` when given.
void distance_to_mesh(const std::vector<Vec3>& points, const TriangleBvh& bvh, double diag, double& rms, double& max,
                      std::vector<double>* each = nullptr) {
  double sum2 = 0;
  max = 0;
  if (each) each->assign(points.size(), 0.0);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double d = bvh.closest_point(points[k]).distance / diag;
    if (each) (*each)[k] = d;
    sum2 += d * d;
    max = std::max(max, d);
  }
  rms = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(1, points.size())));
}

void phase(Progress* p, const char* name, std::size_t total = 0) {
  if (p) {
    p->finish();
    p->start(name, total);
  }
}

//! The flat atlas of the domain with the boundary mode given; a converged metric whose layout is
//! unusable (a boundary face that violates a triangle inequality: a boundary edge cannot be
//! flipped; seen on genus 0 next to the removed star) has the next singular-vertex candidates
//! tried (atlas/metric/singular_vertex_selection.h's ranking), r.singular_vertex_retries counting.
//! So does a singular star that touches itself (simple_hole): another vertex's star, ranked by
//! the same prediction, is tried instead of refining the domain around it.
void build_atlas(ScanFitResult& r, BoundaryMode boundary, Progress* progress) {
  FlatAtlasOptions aopt;
  aopt.metric.flow.progress = progress;
  aopt.metric.boundary = boundary;
  r.atlas = compute_flat_atlas(r.domain.mesh, aopt);
  auto acceptable = [&](const FlatAtlasResult& a) { return usable_layout(a) && simple_hole(a, r.domain.mesh); };
  if (!r.atlas.metric.ok || acceptable(r.atlas) || r.atlas.metric.singular_vertices.empty()) return;
  const SingularVertexChoice choice =
      choose_singular_vertex(IntrinsicTriangulation::from_mesh(r.domain.mesh), aopt.metric.singular_vertex_candidates);
  std::vector<SingularVertexCandidate> ranked = choice.candidates;
  std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) {
    return x.predicted_log_area_range < y.predicted_log_area_range;
  });
  for (const SingularVertexCandidate& c : ranked) {
    if (c.vertex == r.atlas.metric.singular_vertices.front().vertex) continue;
    if (++r.singular_vertex_retries > 8) break;
    aopt.metric.singular_vertex = c.vertex;
    FlatAtlasResult retry = compute_flat_atlas(r.domain.mesh, aopt);
    if (retry.metric.ok && acceptable(retry)) {
      r.atlas = std::move(retry);
      break;
    }
  }
}

//! The metric and atlas stage of the atlas schemes. DMS needs every boundary vertex's domain angle
//! below 2π (spline/dms_space.h). With all curvature on the boundary Σ_∂ θ_v = n_∂ π − 2πχ, so a
//! surface of χ < 0 needs n_∂ > −2χ (at n_∂ = −2χ the average is exactly 2π), and the
//! free boundary concentrates the curvature at the scan's corners. So: split the domain's
//! boundary edges (spline/spline_domain.h) until n_∂ ≥ −4χ and spread 2πχ evenly over the
//! boundary vertices (BoundaryMode::fixed: θ_v = π − 2πχ/n_∂, at most 1.5π). Returns false, with
//! r.message, when the metric does not converge or leaves no usable layout.
bool atlas_stage(ScanFitResult& r, const ScanFitOptions& options) {
  build_atlas(r, BoundaryMode::free, options.progress);
  const IntrinsicTriangulation& tri = r.atlas.metric.flow.triangulation;
  const std::vector<double> theta = tri.angle_sums();
  double max_boundary_angle = 0;
  int n_boundary = 0;
  for (int v = 0; v < tri.n_vertices(); ++v)
    if (tri.is_boundary_vertex(v)) max_boundary_angle = std::max(max_boundary_angle, theta[static_cast<std::size_t>(v)]), ++n_boundary;
  if (options.scheme == SplineScheme::dms && r.atlas.metric.ok && max_boundary_angle >= 2 * std::numbers::pi) {
    while (n_boundary < -4 * r.domain.euler_characteristic && r.domain_boundary_splits < 4) {
      n_boundary += split_boundary_edges(r.domain);  // one new vertex per boundary edge
      ++r.domain_boundary_splits;
    }
    r.boundary_mode = "fixed";
    build_atlas(r, BoundaryMode::fixed, options.progress);
  }
  const std::string domain = "the flat metric of the " + std::to_string(r.domain.mesh.n_vertices()) + "-vertex domain";
  std::string why;
  if (r.atlas.metric.ok && !usable_layout(r.atlas))
    r.message = domain + " has no usable layout (" + r.atlas.layout.message + ")";
  else if (r.atlas.metric.ok && !simple_hole(r.atlas, r.domain.mesh, &why))
    r.message = domain + ": no singular vertex tried (" + std::to_string(r.singular_vertex_retries + 1) +
                ") has a star that leaves a simple hole: " + why;
  else if (!r.atlas.metric.ok)
    r.message = domain + " did not converge: " + r.atlas.metric.message;
  return r.message.empty();
}

//! The scheme's spline space on the domain, and the counts of its domain faces and vertices.
void space_stage(ScanFitResult& r, const ScanFitOptions& options) {
  if (options.scheme == SplineScheme::powell_sabin) {
    auto ps = std::make_unique<PowellSabinSpace>(r.atlas.metric.flow.triangulation, r.atlas.atlas);
    r.powell_sabin = ps.get();
    r.spline = std::move(ps);
  } else if (options.scheme == SplineScheme::dms) {
    DmsOptions o = options.dms;
    o.degree = options.degree;
    r.spline = std::make_unique<DmsSpace>(r.atlas.metric.flow.triangulation, r.atlas.atlas, o);
  } else {
    r.spline = std::make_unique<LoopSpace>(r.domain.mesh);
  }
  const SplineSpace& space = *r.spline;
  r.degree = space.degree();
  std::vector<char> used(static_cast<std::size_t>(space.triangulation().n_vertices()), 0);
  for (int f = 0; f < space.n_faces(); ++f) {
    if (!space.in_domain(f)) continue;
    ++r.domain_faces;
    for (int h : space.triangulation().face_halfedges(f)) used[static_cast<std::size_t>(space.triangulation().tail(h))] = 1;
  }
  r.domain_vertices = static_cast<int>(std::count(used.begin(), used.end(), 1));
}

//! The scan's vertices placed on the domain: samples for the fit, and the vertices that fell in
//! the singular star (fitted by the hole patch, measured).
struct PlacedScan {
  std::vector<SplineSample> samples;
  std::vector<int> hole_vertices;
};
PlacedScan projection_stage(ScanFitResult& r, const TriangleMesh& scan, const std::vector<Vec3>& points,
                            const ScanFitOptions& options) {
  const ProjectionSurface surface = projection_surface(*r.spline, points, r.hole);
  ScanProjectionOptions popt;
  popt.max_normal_angle_deg = options.max_normal_angle_deg;
  popt.excluded_face = surface.excluded;
  const ScanParameterization param = project_scan_onto_domain(scan, surface.mesh, popt);
  const std::vector<Vec3> normals = vertex_normals(scan);
  PlacedScan placed;
  for (std::size_t v = 0; v < scan.n_vertices(); ++v) {
    const ScanPoint& p = param.points[v];
    if (p.face < 0) continue;
    if (surface.excluded[static_cast<std::size_t>(p.face)]) {
      placed.hole_vertices.push_back(static_cast<int>(v));
      continue;
    }
    SplineSample s;
    s.face = p.face;
    s.barycentric = p.barycentric;
    s.target = scan.points[v];
    s.normal = normals[v];
    placed.samples.push_back(s);
  }
  r.points_unplaced = static_cast<int>(param.unplaced);
  r.hole_points = static_cast<int>(placed.hole_vertices.size());
  return placed;
}

void fit_stage(ScanFitResult& r, std::vector<SplineSample> samples, const std::vector<Vec3>& points,
               const ScanFitOptions& options) {
  const SplineSpace& space = *r.spline;
  SplineFitOptions fopt = options.fit;
  if (options.scheme == SplineScheme::dms) fopt.control_ridge = options.dms_control_ridge;
  if (Progress* progress = options.progress; progress && !fopt.on_round)
    fopt.on_round = [progress](int round, double rms, double max) {
      char line[160];
      std::snprintf(line, sizeof line, "fit round %d: rms %.3g, max %.3g of the diagonal", round, rms, max);
      progress->line(line);
    };
  r.fit = fit_spline(space, space.initial_controls(points), std::move(samples),
                     face_areas_3d(space.triangulation(), points), r.diagonal, fopt);
}

//! The output surface (spline and hole patches) and its watertightness: a closed, consistently
//! oriented manifold for a closed scan; for an open scan the same with exactly the scan's
//! boundary loops (no crack anywhere else). A hole left open fails.
void tessellation_stage(ScanFitResult& r, const ScanFitOptions& options) {
  SplineTessellationOptions topt;
  topt.subdivisions = options.tessellation;
  const bool atlas_scheme = options.scheme != SplineScheme::loop;
  r.surface = tessellate_spline(*r.spline, r.fit.control, r.hole_filled ? &r.hole_fill : nullptr,
                                atlas_scheme ? &r.atlas.atlas : nullptr, topt);
  const Topology top = compute_topology(r.surface.mesh);
  r.output_boundary_loops = static_cast<int>(top.components.empty() ? 0 : top.components.front().boundary_loops);
  r.watertight = top.components.size() == 1 && top.manifold && top.orientable && r.surface.non_manifold_edges == 0 &&
                 r.surface.misoriented_edges == 0 &&
                 static_cast<std::size_t>(r.output_boundary_loops) == r.domain.boundary_loops;
}

//! Continuity and the distances between scan and output (spline/scan_fit.h, ScanFitResult).
void measure_stage(ScanFitResult& r, const TriangleMesh& scan, const TriangleBvh& scan_bvh,
                   const std::vector<int>& hole_vertices) {
  const SplineSpace& space = *r.spline;
  const std::vector<char> no_cut;
  const std::vector<char>& cut = r.scheme != scheme_name(SplineScheme::loop) ? r.atlas.cut.is_cut_edge : no_cut;
  r.continuity = r.powell_sabin ? measure_continuity(*r.powell_sabin, r.fit.control, cut)
                                : measure_continuity(space, r.fit.control, cut);
  double spline_sum2 = 0;
  int spline_n = 0;
  for (const SplineSample& s : r.fit.samples) {
    if (s.face < 0) continue;
    const double d = (space.evaluate(r.fit.control, s.face, s.barycentric).position - s.target).norm() / r.diagonal;
    spline_sum2 += d * d;
    r.spline_max_error = std::max(r.spline_max_error, d);
    ++spline_n;
  }
  double hole_sum2 = 0;
  if (!hole_vertices.empty()) {
    // Distances to the hole patches; with the hole left open, to the whole output surface.
    TriangleMesh patches;
    patches.points = r.surface.mesh.points;
    for (std::size_t k = 0; k < r.surface.mesh.triangles.size(); ++k)
      if (!r.hole_filled || r.surface.triangle_patch[k] >= 0) patches.triangles.push_back(r.surface.mesh.triangles[k]);
    const TriangleBvh bvh(patches);
    for (int v : hole_vertices) {
      const double d = bvh.closest_point(scan.points[static_cast<std::size_t>(v)]).distance / r.diagonal;
      hole_sum2 += d * d;
      r.hole_max_error = std::max(r.hole_max_error, d);
    }
  }
  r.spline_rms_error = spline_n > 0 ? std::sqrt(spline_sum2 / spline_n) : 0;
  r.hole_rms_error = r.hole_points > 0 ? std::sqrt(hole_sum2 / r.hole_points) : 0;
  const int placed = spline_n + r.hole_points;
  r.rms_error = placed > 0 ? std::sqrt((spline_sum2 + hole_sum2) / placed) : 0;
  r.max_error = std::max(r.spline_max_error, r.hole_max_error);
  // The same measure as the linear baseline's: closest points on the output triangle mesh.
  distance_to_mesh(scan.points, TriangleBvh(r.surface.mesh), r.diagonal, r.surface_rms_error, r.surface_max_error);
  distance_to_mesh(r.surface.mesh.points, scan_bvh, r.diagonal, r.output_rms_deviation, r.output_max_deviation,
                   &r.output_vertex_deviation);
}

//! The piecewise-linear baseline: the scan decimated to (about) the spline's control points.
void baseline_stage(ScanFitResult& r, const PreparedScan& scan) {
  DomainOptions bopt;
  bopt.target_vertices = std::max(r.spline->n_control_points(), minimum_domain_vertices(r.domain.euler_characteristic, r.domain.boundary_loops));
  const SplineDomain pl = decimate_to_domain(scan, bopt);
  r.baseline_vertices = static_cast<int>(pl.mesh.n_vertices());
  distance_to_mesh(scan.mesh->points, TriangleBvh(pl.mesh), r.diagonal, r.baseline_rms_error, r.baseline_max_error);
}


}  // namespace

std::string scheme_name(SplineScheme s) {
  switch (s) {
    case SplineScheme::powell_sabin: return "powell-sabin";
    case SplineScheme::dms: return "dms";
    case SplineScheme::loop: return "loop";
  }
  return "?";
}

int domain_vertices_for(SplineScheme scheme, int degree, int control_points, int euler_characteristic) {
  switch (scheme) {
    case SplineScheme::powell_sabin: return std::max(4, control_points / 3);
    case SplineScheme::loop: return std::max(4, control_points);
    case SplineScheme::dms: {  // N = F (n+1)(n+2)/2 with F ≈ 2V − 2χ
      const double per_face = (degree + 1) * (degree + 2) / 2.0;
      return std::max(4, static_cast<int>(std::lround(control_points / per_face / 2.0 + euler_characteristic)));
    }
  }
  return control_points;
}

bool ScanFitOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (domain_vertices < 4) return fail("domain_vertices must be >= 4");
  if (control_points < 0) return fail("control_points must be >= 0");
  if (!(dms_control_ridge >= 0) || !std::isfinite(dms_control_ridge)) return fail("dms_control_ridge must be >= 0 and finite");
  if (scheme == SplineScheme::dms && (degree < 2 || degree > 5)) return fail("the DMS degree must be in [2, 5]");
  if (tessellation < 1 || tessellation > 64) return fail("tessellation must be in [1, 64]");
  if (!(max_normal_angle_deg > 0 && max_normal_angle_deg <= 180)) return fail("max_normal_angle_deg must be in (0, 180]");
  std::string w;
  if (!fit.is_valid(&w)) return fail(w);
  return true;
}

ScanFitResult fit_scan(const TriangleMesh& scan, const ScanFitOptions& options) {
  const auto start = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("fit_scan: " + why);
  Progress* progress = options.progress;
  ScanFitResult r;
  const bool atlas_scheme = options.scheme != SplineScheme::loop;
  r.scheme = scheme_name(options.scheme);
  r.scan_points = static_cast<int>(scan.n_vertices());

  auto t = Clock::now();
  phase(progress, "domain");
  const PreparedScan prepared = prepare_scan(scan);  // checked once; its topology and diagonal reused
  r.diagonal = prepared.diagonal;
  DomainOptions dopt;
  dopt.target_vertices = options.domain_vertices;
  if (options.control_points > 0)  // the domain keeps the scan's topology, hence its χ
    dopt.target_vertices = domain_vertices_for(options.scheme, options.degree, options.control_points,
                                               static_cast<int>(prepared.topology.euler_characteristic));
  r.domain = decimate_to_domain(prepared, dopt);
  r.timings.domain = seconds_since(t);

  t = Clock::now();
  if (atlas_scheme) {
    phase(progress, "metric and atlas");
    if (!atlas_stage(r, options)) {
      if (progress) progress->finish();
      r.timings.atlas = seconds_since(t);
      r.timings.total = seconds_since(start);
      return r;
    }
  }
  r.timings.atlas = seconds_since(t);

  t = Clock::now();
  phase(progress, "spline space");
  space_stage(r, options);
  if (atlas_scheme) r.hole = find_hole_boundary(r.atlas, r.domain.mesh);
  // The domain's 3D points, one per triangulation vertex.
  const std::vector<Vec3>& points = atlas_scheme ? r.atlas.metric.mesh.points : r.domain.mesh.points;
  r.timings.space = seconds_since(t);

  t = Clock::now();
  phase(progress, "projection", scan.n_vertices());
  PlacedScan placed = projection_stage(r, scan, points, options);
  r.timings.projection = seconds_since(t);

  t = Clock::now();
  phase(progress, "fit");
  fit_stage(r, std::move(placed.samples), points, options);
  r.timings.fit = seconds_since(t);

  t = Clock::now();
  phase(progress, "hole");
  if (!r.hole.empty()) {  // the Hermite fill (exact seam pieces for Powell–Sabin, evaluated for DMS)
    r.hole_fill = options.subdivision_hole_fill ? build_subdivision_hole_fill(*r.spline, r.fit.control, r.hole, points)
                                                : build_hole_fill(*r.spline, r.fit.control, r.hole, options.hole);
    r.hole_filled = true;
  }
  r.timings.hole = seconds_since(t);

  t = Clock::now();
  phase(progress, "tessellation");
  tessellation_stage(r, options);
  r.timings.tessellation = seconds_since(t);

  t = Clock::now();
  phase(progress, "measure");
  measure_stage(r, scan, TriangleBvh(scan), placed.hole_vertices);
  r.timings.measure = seconds_since(t);

  // The baseline needs fewer vertices than the scan has, else it is the scan itself (error 0).
  if (options.baseline && static_cast<std::size_t>(r.spline->n_control_points()) < scan.n_vertices()) {
    t = Clock::now();
    phase(progress, "baseline");
    baseline_stage(r, prepared);
    r.timings.baseline = seconds_since(t);
  }
  if (progress) progress->finish();

  r.ok = r.fit.ok && std::isfinite(r.rms_error) && std::isfinite(r.max_error);
  if (!r.fit.ok) r.message = r.fit.message;
  r.timings.total = seconds_since(start);
  return r;
}

}  // namespace msp
