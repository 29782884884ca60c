#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"

#include "msp/core/stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/topology/user_cut_graph.h"
#include "msp/core/errors.h"

namespace msp {

namespace {

//! The automatic start gives up on the mesh's own triangles after this many short steps
//! without progress (FlowControl::stall_window): a scan's slivers stall it early.
constexpr int automatic_stall_window = 8;


//! tri's connectivity (same vertex, edge and face ids) with the given per-edge lengths.
IntrinsicTriangulation with_lengths(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths) {
  std::vector<Triangle> face_vertices(tri.n_faces()), face_edges(tri.n_faces());
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto h = tri.face_halfedges(f);
    for (int c = 0; c < 3; ++c) {
      face_vertices[f][c] = tri.tail(h[c]);
      face_edges[f][c] = tri.edge(h[c]);
    }
  }
  return IntrinsicTriangulation::from_gluing(tri.n_vertices(), face_vertices, face_edges, edge_lengths);
}

//! A boundary vertex in a single face ("ear") has geodesic curvature π − θ ∈ (0, π) for every
//! metric, so no geodesic boundary exists on that triangulation. Flipping the interior edge
//! opposite it (with its Euclidean diagonal: the same polyhedral surface) puts the vertex into
//! two faces. Returns the number of flips; ears whose opposite edge is a boundary edge or cannot
//! be flipped are left (the flow then says which vertex).
std::size_t flip_ears(IntrinsicTriangulation& tri) {
  std::vector<int> corners(static_cast<std::size_t>(tri.n_vertices()), 0), corner(corners.size(), -1);
  for (int h = 0; h < tri.n_halfedges(); ++h) {
    ++corners[static_cast<std::size_t>(tri.tail(h))];
    corner[static_cast<std::size_t>(tri.tail(h))] = h;
  }
  std::size_t flips = 0;
  for (int v = 0; v < tri.n_vertices(); ++v) {
    if (!tri.is_boundary_vertex(v) || corners[static_cast<std::size_t>(v)] != 1) continue;
    const int h = corner[static_cast<std::size_t>(v)];
    if (tri.tail(h) != v) continue;  // moved by an earlier flip (two ears on one quad)
    const int opposite = tri.edge(tri.next(h));
    if (!tri.is_boundary_edge(opposite) && tri.flip(opposite, FlipKind::euclidean)) ++flips;
  }
  return flips;
}

OpenSurfaceGroup open_surface_group(const IntrinsicTriangulation& tri, const std::vector<double>& lengths,
                                    const CutGraph& cut) {
  OpenSurfaceGroup g;
  try {
    g.developed = develop_loop_holonomies(tri, lengths, cut, cut.check.boundary_word, LoopSide::left);
  } catch (const InvalidInput& e) {
    g.message = e.what();
    return g;
  }
  g.ok = true;
  g.relation_residual = static_cast<double>(g.developed.boundary_word_residual);
  g.all_hyperbolic = true;
  for (const Matrix2ld& h : g.developed.loop) g.all_hyperbolic = g.all_hyperbolic && std::abs(h.trace()) > 2;
  const std::vector<BoundaryLoopSides> boundaries = boundary_loops(tri);
  std::vector<int> boundary_letters;
  for (std::size_t k = 0; k < cut.loops.size(); ++k)
    if (cut.loop_kind[k] == CutLoopKind::boundary) boundary_letters.push_back(static_cast<int>(k) + 1);
  g.canonical = canonical_generators(cut.check.boundary_word, boundary_letters);
  for (std::size_t k = 0; k < cut.loops.size(); ++k) {
    if (cut.loop_kind[k] != CutLoopKind::boundary) continue;
    const BoundaryLoopSides& b = boundaries.at(static_cast<std::size_t>(cut.loop_boundary_index[k]));
    double length = 0;
    for (int h : b.halfedges) length += lengths[static_cast<std::size_t>(tri.edge(h))];
    const double translation =
        translation_length_from_trace(static_cast<double>(std::abs(g.developed.loop[k].trace())));
    g.boundary_loop.push_back(static_cast<int>(k));
    g.boundary_length.push_back(length);
    g.boundary_translation_length.push_back(translation);
    g.max_boundary_length_error = std::max(g.max_boundary_length_error, std::abs(translation / length - 1));
  }
  return g;
}

//! The hyperbolic metric K̄ ≡ 0 (geodesic curvature 0 on the boundary) on `input`, which is
//! flipped (ears; the intrinsic Delaunay start, also as the automatic retry) as the options say.
void compute_metric(IntrinsicTriangulation& input, const HyperbolicAtlasOptions& options, HyperbolicAtlasResult& r) {
  auto run_flow = [&](const HyperbolicFlowOptions& flow) {
    r.metric = make_hyperbolic_metric(input, options.scheme, uniformization_length_scale(input));
    r.flow = hyperbolic_flow(input, r.metric, std::vector<double>(input.n_vertices(), 0.0), flow);
  };
  auto flip_to_delaunay = [&] {
    r.delaunay_flips = input.flip_to_delaunay(FlipKind::euclidean).flips;
    r.start_triangulation = HyperbolicStart::intrinsic_delaunay;
  };
  r.start_triangulation = HyperbolicStart::mesh;
  if (input.has_boundary()) r.ear_flips = flip_ears(input);
  if (options.start == HyperbolicStart::intrinsic_delaunay) flip_to_delaunay();
  const bool may_retry = options.start == HyperbolicStart::automatic && options.cut_loops.empty();
  HyperbolicFlowOptions first = options.flow;
  if (may_retry && first.stall_window == 0) first.stall_window = automatic_stall_window;
  const bool flips = options.delaunay_flips && options.scheme == HyperbolicScheme::vertex_scaling &&
                     options.cut_loops.empty();
  // Vertex scaling with Ptolemy flips inside Newton (hyperbolic_delaunay_flow), on `input` as it
  // is now; the flipped connectivity (same vertices) carries the metric from here on.
  auto run_flipping_flow = [&] {
    const double scale = uniformization_length_scale(input);
    r.metric = make_hyperbolic_metric(input, options.scheme, scale);
    HyperbolicDelaunayFlowResult flow =
        hyperbolic_delaunay_flow(input, scale, std::vector<double>(input.n_vertices(), 0.0), options.flow);
    r.flow_flips = flow.n_flips;
    input = with_lengths(flow.triangulation, flow.edge_lengths);
    r.flow = std::move(flow);
  };
  if (flips && !may_retry) {  // an explicit start: flips inside Newton from there
    run_flipping_flow();
    return;
  }
  run_flow(first);
  if (!r.flow.ok && may_retry) {
    r.mesh_attempt = "on the mesh's own triangulation: " + r.flow.message;
    flip_to_delaunay();
    run_flow(options.flow);
    // Automatic start, last: where the fixed intrinsic Delaunay triangulation stalls too, the
    // flow with flips inside Newton (the same surface), which no triangle inequality stops.
    if (!r.flow.ok && flips) {
      r.mesh_attempt += "; on the intrinsic Delaunay triangulation: " + r.flow.message;
      run_flipping_flow();
    }
  }
}

//! The user's cut graph, or tree–cotree shortest in the hyperbolic lengths.
//! \throw InvalidInput if the user's cut graph is not valid.
CutGraph hyperbolic_cut_graph(const IntrinsicTriangulation& tri, const HyperbolicAtlasOptions& options) {
  if (options.cut_loops.empty()) {
    CutGraphOptions co;
    co.base_vertex = options.base_vertex;
    return compute_cut_graph(tri, co);
  }
  CutGraph cut = cut_graph_from_loops(tri, options.cut_loops, options.cut_kinds);
  if (!cut.check.ok) throw InvalidInput("cut graph: " + cut.check.message);
  return cut;
}

//! The real projective atlas in the Klein model (r.klein, r.atlas, r.chart_frames). Returns why
//! it was not built, empty if it was.
std::string build_projective_atlas(const IntrinsicTriangulation& tri, HyperbolicAtlasResult& r) {
  r.klein = klein_planar_layout(r.layout);
  ChartAtlasOptions ao;
  ao.model = MotionModel::projective;
  ao.chain_motion_fitter = fit_klein_isometry;
  // The charts are grown on the domain's Klein coordinates, which saturate (1 − |k| below
  // rounding) where the domain reaches r ≈ 18: the atlas is then not built, and ok says why.
  try {
    r.atlas = build_chart_atlas(tri, r.cut, r.klein, ao);
    KleinChartFrames frames = develop_klein_charts_in_own_frames(tri, r.flow.edge_lengths, r.layout, r.atlas);
    r.atlas = std::move(frames.atlas);
    r.chart_frames = frames.stats;
  } catch (const InvalidInput& e) {
    r.atlas = ChartAtlas{};
    return "the fundamental domain reaches hyperbolic distance " + format_g(r.layout.max_distance_from_origin) +
           " from its root face (1 - |z| = " + format_g(r.layout.min_one_minus_radius) +
           "), where its Klein coordinates saturate in double precision: " + e.what();
  }
  return {};
}

//! The length spectrum and the Teichmüller coordinates. The spectrum from the side pairings
//! with their vertex-cycle relation (well conditioned); the coordinates need the canonical
//! generators (see the header).
void compute_descriptors(const HyperbolicAtlasOptions& options, HyperbolicAtlasResult& r) {
  // Gated on a usable group, not on r.group.ok: the spectrum checks its own input (relation to
  // LengthSpectrumOptions::relation_tolerance), and a relation residual just above the group's
  // 1e-8 still gives lengths accurate to far better than the discretisation.
  if (r.group.applicable && r.group.all_hyperbolic && r.group.holonomies.ok) {
    try {
      if (options.compute_spectrum) {
        std::vector<Eigen::Matrix2d> pairings;
        for (const FuchsianGenerator& g : r.group.generators) pairings.push_back(g.element.sl2r);
        LengthSpectrumOptions so = options.spectrum;
        so.relator = r.group.relation_word;
        r.spectrum = length_spectrum(pairings, so);
        r.spectrum_ok = true;
      }
    } catch (const Error& e) {
      r.teichmuller_message = std::string("length spectrum: ") + e.what();
    }
    try {
      r.coordinates = teichmuller_coordinates_from_loops(r.group.developed, r.group.developed_right, r.group.canonical);
      r.teichmuller_ok = true;
    } catch (const Error& e) {
      if (!r.teichmuller_message.empty()) r.teichmuller_message += "; ";
      r.teichmuller_message += std::string("length coordinates: ") + e.what();
    }
  } else if (r.boundary_loops > 0 && r.open_group.ok) {
    // The spectrum is of closed surfaces (msp teichmuller uses the double); the coordinates of
    // the bordered surface from its loop holonomies.
    r.teichmuller_message = "length spectrum: not computed for surfaces with boundary (see their double)";
    try {
      r.coordinates = bordered_teichmuller_coordinates_from_loops(r.open_group.developed, r.open_group.canonical);
      r.teichmuller_ok = true;
    } catch (const Error& e) {
      r.teichmuller_message += std::string("; length coordinates: ") + e.what();
    }
  } else {
    r.teichmuller_message = r.boundary_loops > 0 ? "no loop holonomies: " + r.open_group.message
                                                 : "no verified Fuchsian group";
  }
}

//! The first failed check of HyperbolicAtlasResult::ok, empty if none.
std::string first_failure(const HyperbolicAtlasResult& r, const HyperbolicAtlasOptions& options, double area_error,
                          double area_target, const std::string& atlas_failure) {
  if (!(area_error <= 1e-8))
    return "hyperbolic area " + format_g(r.flow.hyperbolic_area) + " differs from -2 pi chi = " +
           format_g(area_target) + " by " + format_g(area_error) + " (relative)";
  if (!r.cut.check.ok) return "cut graph: " + r.cut.check.message;
  if (!r.layout.ok) return "layout: " + r.layout.message;
  if (r.boundary_loops == 0 && !r.group.ok) return "Fuchsian group: " + r.group.message;
  if (r.boundary_loops > 0 && !r.open_group.ok) return "loop holonomies: " + r.open_group.message;
  if (r.boundary_loops > 0 && !(r.open_group.relation_residual <= options.group.tolerance))
    return "loop holonomies: the cut-disk relation fails by " + format_g(r.open_group.relation_residual);
  if (r.boundary_loops > 0 && !(r.open_group.max_boundary_length_error <= options.group.tolerance))
    return "loop holonomies: a boundary's translation length differs from its length by " +
           format_g(r.open_group.max_boundary_length_error) + " (relative)";
  if (r.boundary_loops > 0 && !r.open_group.all_hyperbolic) return "loop holonomies: a loop's holonomy is not hyperbolic";
  if (!atlas_failure.empty()) return "projective atlas: " + atlas_failure;
  if (!r.verification.ok) return "projective atlas: " + r.verification.message;
  return {};
}

}  // namespace

const char* to_string(HyperbolicStart start) {
  switch (start) {
    case HyperbolicStart::mesh: return "mesh";
    case HyperbolicStart::intrinsic_delaunay: return "intrinsic Delaunay";
    case HyperbolicStart::automatic: return "automatic";
  }
  return "?";
}

PlanarLayout klein_planar_layout(const HyperbolicLayout& layout) {
  PlanarLayout k;
  k.corner_copy = layout.corner_copy;
  k.copy_vertex = layout.copy_vertex;
  k.copy_uv = layout.copy_klein;
  k.corner_uv.resize(layout.corner_copy.size());
  for (std::size_t h = 0; h < layout.corner_copy.size(); ++h) k.corner_uv[h] = layout.copy_klein[layout.corner_copy[h]];
  k.face_order = layout.face_order;
  k.parent_halfedge = layout.parent_halfedge;
  k.root_face = layout.root_face;
  k.euler_characteristic = layout.euler_characteristic;
  k.is_disk = layout.is_disk;
  k.max_relative_edge_error = layout.max_relative_edge_error;  // hyperbolic lengths
  k.flipped_triangles = layout.flipped_triangles;
  if (!k.copy_uv.empty()) {
    Eigen::Vector2d lo = k.copy_uv[0], hi = lo;
    for (const Eigen::Vector2d& p : k.copy_uv) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    k.diameter = (hi - lo).norm();
  }
  k.ok = layout.ok;
  k.message = layout.message;
  return k;
}

HyperbolicAtlasResult compute_hyperbolic_atlas(const TriangleMesh& mesh, const HyperbolicAtlasOptions& options) {
  return compute_hyperbolic_atlas(IntrinsicTriangulation::from_mesh(mesh), options);
}

HyperbolicAtlasResult compute_hyperbolic_atlas(const IntrinsicTriangulation& mesh_triangulation,
                                               const HyperbolicAtlasOptions& options) {
  const auto t_total = Clock::now();
  HyperbolicAtlasResult r;
  IntrinsicTriangulation input = mesh_triangulation;
  r.vertices = input.n_vertices();
  r.faces = input.n_faces();
  r.euler_characteristic = input.euler_characteristic();
  r.boundary_loops = static_cast<int>(boundary_loops(input).size());
  r.genus = (2 - r.euler_characteristic - r.boundary_loops) / 2;  // one component (cut graph checks)
  if (r.euler_characteristic >= 0)
    throw InvalidInput("hyperbolic structure: the surface has Euler characteristic " +
                       std::to_string(r.euler_characteristic) +
                       " (genus " + std::to_string(r.genus) + ", " + std::to_string(r.boundary_loops) +
                       " boundary loops); a hyperbolic metric needs χ < 0");

  auto t = Clock::now();
  compute_metric(input, options, r);
  r.timings.metric = seconds_since(t);
  if (!r.flow.ok) {
    r.message = "the hyperbolic metric did not converge: " + r.flow.message;
    if (options.scheme == HyperbolicScheme::circle_packing)
      r.message += " (circle packing keeps its triangulation: its metrics are not flip-compatible, so a triangle "
                   "inequality can stop it; vertex scaling flips to Delaunay inside Newton)";
    r.timings.total = seconds_since(t_total);
    return r;
  }
  const double area_target = -2.0 * std::numbers::pi * r.euler_characteristic;
  const double area_error = std::abs(r.flow.hyperbolic_area - area_target) / area_target;
  r.triangulation = with_lengths(input, r.flow.edge_lengths);
  const IntrinsicTriangulation& tri = r.triangulation;

  t = Clock::now();
  r.cut = hyperbolic_cut_graph(tri, options);
  r.timings.cut = seconds_since(t);

  // ---- development in H², Fuchsian group ----
  t = Clock::now();
  r.layout = layout_hyperbolic_disk(tri, r.flow.edge_lengths, r.cut.is_cut_edge, options.layout);
  r.timings.layout = seconds_since(t);
  t = Clock::now();
  if (r.boundary_loops == 0) {
    r.group = compute_fuchsian_group(tri, r.flow.edge_lengths, r.cut, r.layout, options.group);
  } else {
    r.group.applicable = false;
    r.group.message = "surface with boundary: see open_group (a free group)";
    r.open_group = open_surface_group(tri, r.flow.edge_lengths, r.cut);
  }
  r.timings.group = seconds_since(t);

  t = Clock::now();
  const std::string atlas_failure = build_projective_atlas(tri, r);
  r.timings.charts = seconds_since(t);
  t = Clock::now();
  if (atlas_failure.empty()) r.verification = verify_chart_atlas(tri, r.atlas, options.verification);
  r.timings.verify = seconds_since(t);

  t = Clock::now();
  compute_descriptors(options, r);
  r.timings.teichmuller = seconds_since(t);

  r.message = first_failure(r, options, area_error, area_target, atlas_failure);
  r.ok = r.message.empty();
  r.timings.total = seconds_since(t_total);
  return r;
}

}  // namespace msp
