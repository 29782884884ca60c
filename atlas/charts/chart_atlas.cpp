#include "msp/atlas/charts/chart_atlas.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <map>

#include "msp/core/errors.h"
#include "msp/core/extended_real.h"
#include "msp/core/stopwatch.h"

namespace msp {

namespace {

using ::dd_real;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

//! Everything the chart construction needs about the triangulation, computed once.
struct AtlasContext {
  const IntrinsicTriangulation& tri;
  const CutGraph& cut;
  const PlanarLayout& layout;
  const ChartAtlasOptions& options;
  std::vector<char> excluded;            // per face
  std::vector<int> out_begin, out_half;  // CSR: outgoing halfedges per vertex
  std::vector<char> cut_edge;            // per edge: interior edge on the cut
  // scratch, reset after every chart
  std::vector<char> in_centre;   // per vertex
  std::vector<int> region_slot;  // per face: local index in the chart being grown, −1

  // per cut edge: its chain and the halfedge that runs in the chain's walk direction
  std::vector<int> chain_of_edge, walk_half;
  std::vector<Eigen::Matrix3d> chain_motion;          // per chain: M for its walk halfedges
  std::vector<Eigen::Matrix3d> chain_motion_inverse;  // per chain: M⁻¹ (projective model only)
  bool extended = false;                              // layout lo parts present, rigid model
  std::vector<xr::DdRigid> chain_dd;                  // per chain: M in double-double (extended)

  bool is_cut(int e) const { return cut_edge[at(e)] != 0; }

  //! M_e for the interior halfedge h on the cut (face(h) → face(twin h)) is the motion carrying
  //! face(h)'s copy of the edge onto face(twin h)'s copy (see deck_transformations.h). Every
  //! edge of a chain is glued by the same motion (its inner vertices have two copies each), so
  //! it is fitted once per chain over all of the chain's edges: far better conditioned than two
  //! end points of one short edge, whose rotation error the chart's extent would amplify.
  //! Returns M_e⁻¹, the factor of crossing h: T(face(twin h)) = T(face(h)) · M_e⁻¹.
  Eigen::Matrix3d crossing_motion(int h) const {
    const int e = tri.edge(h);
    const std::size_t k = at(chain_of_edge[at(e)]);
    const bool forward = h == walk_half[at(e)];
    if (options.model == MotionModel::rigid) return rigid_inverse(forward ? chain_motion[k] : rigid_inverse(chain_motion[k]));
    return forward ? chain_motion_inverse[k] : chain_motion[k];
  }
  xr::DdRigid crossing_dd(int h) const {  //!< the same in double-double (extended)
    const std::size_t k = at(chain_of_edge[at(tri.edge(h))]);
    return h == walk_half[at(tri.edge(h))] ? xr::inverse(chain_dd[k]) : chain_dd[k];
  }
  xr::DD2 corner(int h) const { return xr::dd2(layout.corner_uv[at(h)], layout.corner_uv_lo[at(h)]); }
};

xr::DdRigid face_dd(const AtlasChart& chart, std::size_t i) {
  return xr::dd_rigid(chart.face_motion[i], chart.face_motion_lo[i]);
}

Eigen::Matrix3d inverse_motion(MotionModel model, const Eigen::Matrix3d& m) {
  return model == MotionModel::rigid ? rigid_inverse(m) : projective_inverse(m);
}

//! Point pairs (face(h)'s copy → face(twin h)'s copy) of cut halfedge h.
void add_edge_pairs(const AtlasContext& c, int h, std::vector<Eigen::Vector2d>& p, std::vector<Eigen::Vector2d>& q) {
  const int t = c.tri.twin(h);
  p.push_back(c.layout.corner_uv[at(h)]);
  q.push_back(c.layout.corner_uv[at(c.tri.next(t))]);
  p.push_back(c.layout.corner_uv[at(c.tri.next(h))]);
  q.push_back(c.layout.corner_uv[at(t)]);
}

AtlasContext make_context(const IntrinsicTriangulation& tri, const CutGraph& cut, const PlanarLayout& layout,
                          const ChartAtlasOptions& options) {
  AtlasContext c{tri, cut, layout, options, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, false, {}};
  c.extended = options.model == MotionModel::rigid && layout.corner_uv_lo.size() == layout.corner_uv.size() &&
               !layout.corner_uv_lo.empty();
  c.excluded.assign(at(tri.n_faces()), 0);
  c.out_begin.assign(at(tri.n_vertices() + 1), 0);
  for (int h = 0; h < tri.n_halfedges(); ++h) ++c.out_begin[at(tri.tail(h) + 1)];
  for (int v = 0; v < tri.n_vertices(); ++v) c.out_begin[at(v + 1)] += c.out_begin[at(v)];
  c.out_half.resize(at(tri.n_halfedges()));
  std::vector<int> fill(c.out_begin.begin(), c.out_begin.end() - 1);
  for (int h = 0; h < tri.n_halfedges(); ++h) c.out_half[at(fill[at(tri.tail(h))]++)] = h;
  if (options.singular_vertex >= 0)
    for (int k = c.out_begin[at(options.singular_vertex)]; k < c.out_begin[at(options.singular_vertex + 1)]; ++k)
      c.excluded[at(tri.face(c.out_half[at(k)]))] = 1;
  c.cut_edge.assign(at(tri.n_edges()), 0);
  for (int e = 0; e < tri.n_edges(); ++e) c.cut_edge[at(e)] = cut.is_cut_edge[at(e)] && !tri.is_boundary_edge(e);
  c.in_centre.assign(at(tri.n_vertices()), 0);
  c.region_slot.assign(at(tri.n_faces()), -1);
  return c;
}

void set_corners(const AtlasContext& c, AtlasChart& chart, int f, const Eigen::Matrix3d& motion) {
  const std::array<int, 3> hs = c.tri.face_halfedges(f);
  std::array<Eigen::Vector2d, 3> uv;
  for (int k = 0; k < 3; ++k) uv[at(k)] = apply_motion(motion, c.layout.corner_uv[at(hs[at(k)])]);
  chart.faces.push_back(f);
  chart.face_motion.push_back(motion);
  chart.corner_uv.push_back(uv);
  chart.interior_edge.push_back({0, 0, 0});
}

//! The same in double-double (extended atlas): T(f) = motion, corners and lo parts mapped exactly.
void set_corners(const AtlasContext& c, AtlasChart& chart, int f, const xr::DdRigid& motion) {
  const std::array<int, 3> hs = c.tri.face_halfedges(f);
  std::array<Eigen::Vector2d, 3> uv, uv_lo;
  for (int k = 0; k < 3; ++k) {
    const xr::DD2 p = xr::apply(motion, c.corner(hs[at(k)]));
    uv[at(k)] = xr::hi(p);
    uv_lo[at(k)] = xr::lo(p);
  }
  chart.faces.push_back(f);
  chart.face_motion.push_back(xr::hi_matrix(motion));
  chart.face_motion_lo.push_back(xr::lo(motion.b));
  chart.corner_uv.push_back(uv);
  chart.corner_uv_lo.push_back(uv_lo);
  chart.interior_edge.push_back({0, 0, 0});
}

void set_identity_corners(const AtlasContext& c, AtlasChart& chart, int f) {
  if (c.extended)
    set_corners(c, chart, f, xr::DdRigid{});
  else
    set_corners(c, chart, f, Eigen::Matrix3d::Identity());
}

AtlasChart central_chart(const AtlasContext& c) {
  AtlasChart chart;
  chart.kind = ChartKind::central;
  for (int f : c.layout.face_order)
    if (!c.excluded[at(f)]) set_identity_corners(c, chart, f);
  std::vector<int> local(at(c.tri.n_faces()), -1);
  for (std::size_t i = 0; i < chart.faces.size(); ++i) local[at(chart.faces[i])] = static_cast<int>(i);
  for (std::size_t i = 0; i < chart.faces.size(); ++i) {
    const std::array<int, 3> hs = c.tri.face_halfedges(chart.faces[i]);
    for (int k = 0; k < 3; ++k) {
      const int t = c.tri.twin(hs[at(k)]);
      chart.interior_edge[i][at(k)] = t >= 0 && !c.is_cut(c.tri.edge(t)) && local[at(c.tri.face(t))] >= 0;
    }
  }
  chart.diameter = chart_bounding_box_diagonal(chart);
  return chart;
}

//! Grow the chart made of the stars of `centre` (minus excluded faces) from its first face.
//! Returns false if the chart closes up with a deck transformation (not simply connected).
bool grow_star_chart(AtlasContext& c, const std::vector<int>& centre, AtlasChart& chart) {
  const IntrinsicTriangulation& tri = c.tri;
  std::vector<int> region;
  for (int v : centre) c.in_centre[at(v)] = 1;
  for (int v : centre)
    for (int k = c.out_begin[at(v)]; k < c.out_begin[at(v + 1)]; ++k) {
      const int f = tri.face(c.out_half[at(k)]);
      if (c.excluded[at(f)] || c.region_slot[at(f)] != -1) continue;
      c.region_slot[at(f)] = -2;  // in the region, not reached yet
      region.push_back(f);
    }
  auto interior = [&](int h) {
    const int t = tri.twin(h);
    return t >= 0 && c.region_slot[at(tri.face(t))] != -1 &&
           (c.in_centre[at(tri.tail(h))] || c.in_centre[at(tri.head(h))]);
  };
  const double tol = c.options.split_tolerance * c.layout.diameter;
  bool simply_connected = true;
  std::deque<int> queue;
  if (!region.empty()) {
    c.region_slot[at(region.front())] = 0;
    set_identity_corners(c, chart, region.front());
    queue.push_back(region.front());
  }
  while (!queue.empty()) {
    const int f = queue.front();
    queue.pop_front();
    const int i = c.region_slot[at(f)];
    const std::array<int, 3> hs = tri.face_halfedges(f);
    for (int k = 0; k < 3; ++k) {
      const int h = hs[at(k)];
      if (!interior(h)) continue;
      chart.interior_edge[at(i)][at(k)] = 1;
      const int t = tri.twin(h), g = tri.face(t);
      const Eigen::Matrix3d motion = c.is_cut(tri.edge(h))
                                         ? Eigen::Matrix3d(chart.face_motion[at(i)] * c.crossing_motion(h))
                                         : chart.face_motion[at(i)];
      if (c.region_slot[at(g)] == -2) {
        c.region_slot[at(g)] = static_cast<int>(chart.faces.size());
        if (c.extended)
          set_corners(c, chart, g,
                      c.is_cut(tri.edge(h)) ? xr::compose(face_dd(chart, at(i)), c.crossing_dd(h)) : face_dd(chart, at(i)));
        else
          set_corners(c, chart, g, motion);
        queue.push_back(g);
      } else {  // reached before: its coordinates of the shared edge must agree
        const Eigen::Matrix3d& reached = chart.face_motion[at(c.region_slot[at(g)])];
        for (int corner : {t, tri.next(t)})
          if ((apply_motion(reached, c.layout.corner_uv[at(corner)]) - apply_motion(motion, c.layout.corner_uv[at(corner)])).norm() >
              tol)
            simply_connected = false;
      }
    }
  }
  for (int f : region) c.region_slot[at(f)] = -1;
  for (int v : centre) c.in_centre[at(v)] = 0;
  chart.centre_vertices = centre;
  chart.diameter = chart_bounding_box_diagonal(chart);
  return simply_connected;
}

//! Vertices of cut degree 2 between two nodes, for every chain of the cut graph.
struct ChainDecomposition {
  std::vector<std::vector<int>> chains;  // inner vertices (may be empty: one edge node–node)
  std::vector<int> chain_loop;           // loop_of_edge of the chain's first edge
  std::vector<int> nodes;                // cut degree ≠ 2 (and vertices forced to be nodes)
  std::vector<std::vector<int>> walk;    // per chain: its halfedges in walk order
};

//! M for one chain: options.chain_motion_fitter on the chain's walk-ordered edge end points.
Eigen::Matrix3d fitted_chain_motion(const AtlasContext& c, const std::vector<int>& walk, std::size_t chain) {
  std::vector<Eigen::Vector2d> p, q;
  for (int h : walk) add_edge_pairs(c, h, p, q);
  Eigen::Matrix3d m = c.options.chain_motion_fitter(p, q);
  const std::string where = "build_chart_atlas: chain " + std::to_string(chain) + " (" +
                            std::to_string(walk.size()) + " edges from vertex " +
                            std::to_string(c.tri.tail(walk.front())) + "): ";
  if (!m.allFinite() || !(std::abs(m.determinant()) > 0))
    throw InvalidInput(where + "the fitter returned a singular or non-finite matrix");
  if (c.options.model == MotionModel::projective) return normalize_homography(m);
  if (classify_transition(m, c.layout.diameter) > TransitionKind::rigid || m.row(2) != Eigen::RowVector3d(0, 0, 1))
    throw InvalidInput(where + "the fitter returned a motion that is not rigid, with the rigid model");
  return m;
}

//! Extended atlas: the chain motions refitted in double-double, in the same edge order. Kabsch on
//! the double-double-centred points (small vectors, exact in double) gives R to rounding; the
//! translation q̄ − R p̄ is formed in double-double. Replaces c.chain_motion by the hi parts.
void fit_chain_motions_dd(AtlasContext& c, std::size_t n_chains) {
  std::vector<std::vector<xr::DD2>> p(n_chains), q(n_chains);
  for (int e = 0; e < c.tri.n_edges(); ++e) {
    if (c.chain_of_edge[at(e)] < 0) continue;
    const std::size_t k = at(c.chain_of_edge[at(e)]);
    const int h = c.walk_half[at(e)], t = c.tri.twin(h);
    p[k].push_back(c.corner(h));
    q[k].push_back(c.corner(c.tri.next(t)));
    p[k].push_back(c.corner(c.tri.next(h)));
    q[k].push_back(c.corner(t));
  }
  c.chain_dd.assign(n_chains, xr::DdRigid{});
  for (std::size_t k = 0; k < n_chains; ++k) {
    if (p[k].empty()) continue;
    const xr::DD2 pc = xr::centroid(p[k]), qc = xr::centroid(q[k]);
    const Eigen::Matrix3d m0 = fit_rigid_motion(xr::centred(p[k], pc), xr::centred(q[k], qc));
    xr::DdRigid m;
    m.r = m0.topLeftCorner<2, 2>();
    const xr::DD2 rp = xr::apply(xr::DdRigid{m.r, {dd_real(0.0), dd_real(0.0)}}, pc);
    m.b = {qc.x - rp.x + m0(0, 2), qc.y - rp.y + m0(1, 2)};
    c.chain_dd[k] = m;
    c.chain_motion[k] = xr::hi_matrix(m);
  }
}

//! Also fills c.chain_of_edge, c.walk_half and c.chain_motion.
ChainDecomposition decompose_cut_graph(AtlasContext& c) {
  const IntrinsicTriangulation& tri = c.tri;
  c.chain_of_edge.assign(at(tri.n_edges()), -1);
  c.walk_half.assign(at(tri.n_edges()), -1);
  std::vector<std::vector<int>> cut_out(at(tri.n_vertices()));  // outgoing halfedges on cut edges
  for (int v = 0; v < tri.n_vertices(); ++v)
    for (int k = c.out_begin[at(v)]; k < c.out_begin[at(v + 1)]; ++k) {
      const int h = c.out_half[at(k)];
      if (c.is_cut(tri.edge(h))) cut_out[at(v)].push_back(h);
    }
  std::vector<char> is_node(at(tri.n_vertices()), 0), edge_done(at(tri.n_edges()), 0);
  ChainDecomposition d;
  for (int v = 0; v < tri.n_vertices(); ++v)
    // A boundary vertex on the cut is a node even with two cut edges: its fan is split into
    // three sectors, so its two cut edges are not glued by one motion.
    if (!cut_out[at(v)].empty() &&
        (cut_out[at(v)].size() != 2 || v == c.options.singular_vertex || tri.is_boundary_vertex(v)))
      is_node[at(v)] = 1;
  auto walk_from = [&](int start) {
    for (int h0 : cut_out[at(start)]) {
      if (edge_done[at(tri.edge(h0))]) continue;
      std::vector<int> inner, walk;
      int h = h0;
      const int chain = static_cast<int>(d.chains.size());
      auto take = [&](int half) {
        edge_done[at(tri.edge(half))] = 1;
        c.chain_of_edge[at(tri.edge(half))] = chain;
        c.walk_half[at(tri.edge(half))] = half;
        walk.push_back(half);
      };
      take(h);
      while (!is_node[at(tri.head(h))]) {
        const int w = tri.head(h);
        inner.push_back(w);
        const auto& outs = cut_out[at(w)];
        const int next = tri.edge(outs[0]) == tri.edge(h) ? outs[1] : outs[0];
        if (edge_done[at(tri.edge(next))]) break;  // a degree-2 cycle closed (cannot happen past a node)
        take(next);
        h = next;
      }
      d.chains.push_back(std::move(inner));
      d.walk.push_back(std::move(walk));
      d.chain_loop.push_back(c.cut.loop_of_edge[at(tri.edge(h0))]);
    }
  };
  for (int v = 0; v < tri.n_vertices(); ++v)
    if (is_node[at(v)]) walk_from(v);
  // Components of the cut graph that are cycles of degree-2 vertices: make one vertex a node.
  for (int v = 0; v < tri.n_vertices(); ++v)
    if (!cut_out[at(v)].empty() && !edge_done[at(tri.edge(cut_out[at(v)][0]))]) {
      is_node[at(v)] = 1;
      walk_from(v);
    }
  for (int v = 0; v < tri.n_vertices(); ++v)
    if (is_node[at(v)] && v != c.options.singular_vertex) d.nodes.push_back(v);
  if (!c.options.chain_motion_fitter) {  // the rigid default, in edge-index order as it always was
    std::vector<std::vector<Eigen::Vector2d>> p(d.chains.size()), q(d.chains.size());
    for (int e = 0; e < tri.n_edges(); ++e)
      if (c.chain_of_edge[at(e)] >= 0) add_edge_pairs(c, c.walk_half[at(e)], p[at(c.chain_of_edge[at(e)])], q[at(c.chain_of_edge[at(e)])]);
    for (std::size_t k = 0; k < d.chains.size(); ++k) c.chain_motion.push_back(fit_rigid_motion(p[k], q[k]));
    if (c.extended) fit_chain_motions_dd(c, d.chains.size());
  } else {
    for (std::size_t k = 0; k < d.chains.size(); ++k) c.chain_motion.push_back(fitted_chain_motion(c, d.walk[k], k));
  }
  if (c.options.model == MotionModel::projective)
    for (const Eigen::Matrix3d& m : c.chain_motion) c.chain_motion_inverse.push_back(projective_inverse(m));
  return d;
}

//! Chain chart from `inner`; split in halves while it is not simply connected.
void add_chain_charts(AtlasContext& c, const std::vector<int>& inner, int loop, ChartAtlas& atlas, bool split) {
  AtlasChart chart;
  chart.kind = ChartKind::chain;
  chart.loop = loop;
  const bool ok = grow_star_chart(c, inner, chart);
  if (ok || inner.size() < 2) {
    if (!chart.faces.empty()) atlas.charts.push_back(std::move(chart));
    if (split) ++atlas.stats.split_chains;
    return;
  }
  const std::size_t half = inner.size() / 2;
  add_chain_charts(c, std::vector<int>(inner.begin(), inner.begin() + static_cast<std::ptrdiff_t>(half)), loop,
                   atlas, true);
  add_chain_charts(c, std::vector<int>(inner.begin() + static_cast<std::ptrdiff_t>(half), inner.end()), loop, atlas,
                   true);
}

void index_faces(ChartAtlas& atlas, int n_faces) {
  atlas.face_charts.assign(at(n_faces), {});
  for (std::size_t ci = 0; ci < atlas.charts.size(); ++ci)
    for (std::size_t i = 0; i < atlas.charts[ci].faces.size(); ++i)
      atlas.face_charts[at(atlas.charts[ci].faces[i])].push_back({static_cast<int>(ci), static_cast<int>(i)});
}

//! Overlap components of every chart pair and their transition maps.
void build_transitions(const IntrinsicTriangulation& tri, ChartAtlas& atlas) {
  std::map<std::pair<int, int>, std::vector<int>> common;
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto& fc = atlas.face_charts[at(f)];
    for (std::size_t i = 0; i < fc.size(); ++i)
      for (std::size_t j = i + 1; j < fc.size(); ++j) common[{fc[i][0], fc[j][0]}].push_back(f);
  }
  atlas.face_transitions.assign(at(tri.n_faces()), {});
  std::vector<char> seen(at(tri.n_faces()), 0), member(at(tri.n_faces()), 0);
  for (const auto& [pair, faces] : common) {
    const auto [a, b] = pair;
    const AtlasChart &ca = atlas.charts[at(a)], &cb = atlas.charts[at(b)];
    for (int f : faces) member[at(f)] = 1;
    for (int f0 : faces) {
      if (seen[at(f0)]) continue;
      AtlasTransition t;
      t.chart_a = a;
      t.chart_b = b;
      const int la = atlas.local_face(a, f0), lb = atlas.local_face(b, f0);
      if (atlas.extended) {
        const xr::DdRigid m = xr::compose(face_dd(cb, at(lb)), xr::inverse(face_dd(ca, at(la))));
        t.matrix = xr::hi_matrix(m);
        t.translation_lo = xr::lo(m.b);
      } else if (atlas.model == MotionModel::rigid)
        t.matrix = cb.face_motion[at(lb)] * rigid_inverse(ca.face_motion[at(la)]);
      else
        t.matrix = normalize_homography(cb.face_motion[at(lb)] * projective_inverse(ca.face_motion[at(la)]));
      std::deque<int> queue{f0};
      seen[at(f0)] = 1;
      while (!queue.empty()) {
        const int f = queue.front();
        queue.pop_front();
        t.faces.push_back(f);
        const int ia = atlas.local_face(a, f), ib = atlas.local_face(b, f);
        const std::array<int, 3> hs = tri.face_halfedges(f);
        for (int k = 0; k < 3; ++k) {
          if (!ca.interior_edge[at(ia)][at(k)] || !cb.interior_edge[at(ib)][at(k)]) continue;
          const int g = tri.face(tri.twin(hs[at(k)]));
          if (member[at(g)] && !seen[at(g)]) {
            seen[at(g)] = 1;
            queue.push_back(g);
          }
        }
      }
      t.kind = classify_transition(t.matrix, std::max(ca.diameter, cb.diameter));
      const int index = static_cast<int>(atlas.transitions.size());
      for (int f : t.faces) atlas.face_transitions[at(f)].push_back(index);
      atlas.transitions.push_back(std::move(t));
    }
    for (int f : faces) member[at(f)] = seen[at(f)] = 0;
  }
}

}  // namespace

double chart_bounding_box_diagonal(const AtlasChart& chart) {
  if (chart.corner_uv.empty()) return 0;
  Eigen::Vector2d lo = chart.corner_uv[0][0], hi = lo;
  for (const auto& face : chart.corner_uv)
    for (const Eigen::Vector2d& p : face) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  return (hi - lo).norm();
}

bool ChartAtlasOptions::is_valid(std::string* why) const {
  if (!(split_tolerance > 0) || !std::isfinite(split_tolerance)) {
    if (why) *why = "split_tolerance must be positive and finite";
    return false;
  }
  if (model == MotionModel::projective && !chain_motion_fitter) {
    if (why) *why = "the projective model needs a chain_motion_fitter (e.g. the hyperbolic isometry of a Klein layout)";
    return false;
  }
  return true;
}


TransitionKind classify_transition(const Eigen::Matrix3d& matrix, double scale, double tol) {
  if (matrix(2, 2) == 0) return TransitionKind::projective;
  const Eigen::Matrix3d m = matrix(2, 2) == 1 ? matrix : Eigen::Matrix3d(matrix / matrix(2, 2));
  if (Eigen::Vector2d(m(2, 0), m(2, 1)).norm() * scale > tol) return TransitionKind::projective;
  const Eigen::Matrix2d l = m.topLeftCorner<2, 2>();
  const double shift = m.topRightCorner<2, 1>().norm() / std::max(scale, 1e-300);
  if ((l - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff() <= tol)
    return shift <= tol ? TransitionKind::identity : TransitionKind::translation;
  if ((l.transpose() * l - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff() <= tol && l.determinant() > 0)
    return TransitionKind::rigid;
  return TransitionKind::affine;
}

std::vector<int> ChartAtlas::charts_of_face(int face) const {
  std::vector<int> out;
  if (face < 0 || at(face) >= face_charts.size()) return out;
  for (const auto& p : face_charts[at(face)]) out.push_back(p[0]);
  return out;
}

int ChartAtlas::local_face(int chart, int face) const {
  if (face < 0 || at(face) >= face_charts.size()) return -1;
  for (const auto& p : face_charts[at(face)])
    if (p[0] == chart) return p[1];
  return -1;
}

Eigen::Vector2d ChartAtlas::coordinates(int chart, int face, const Eigen::Vector3d& barycentric) const {
  const int i = local_face(chart, face);
  if (i < 0)
    throw InvalidInput("affine atlas: face " + std::to_string(face) + " is not in chart " + std::to_string(chart));
  const auto& uv = charts[at(chart)].corner_uv[at(i)];
  return barycentric[0] * uv[0] + barycentric[1] * uv[1] + barycentric[2] * uv[2];
}

int ChartAtlas::transition_index(int chart_a, int chart_b, int face) const {
  if (chart_a == chart_b || face < 0 || at(face) >= face_transitions.size()) return -1;
  const int a = std::min(chart_a, chart_b), b = std::max(chart_a, chart_b);
  for (int t : face_transitions[at(face)])
    if (transitions[at(t)].chart_a == a && transitions[at(t)].chart_b == b) return t;
  return -1;
}

Eigen::Matrix3d ChartAtlas::transition(int chart_from, int chart_to, int face) const {
  if (local_face(chart_from, face) < 0 || local_face(chart_to, face) < 0)
    throw InvalidInput("affine atlas: face " + std::to_string(face) + " is not in both charts " +
                       std::to_string(chart_from) + " and " + std::to_string(chart_to));
  if (chart_from == chart_to) return Eigen::Matrix3d::Identity();
  const AtlasTransition& t = transitions[at(transition_index(chart_from, chart_to, face))];
  return chart_from == t.chart_a ? t.matrix : inverse_motion(model, t.matrix);
}

ChartAtlas build_chart_atlas(const IntrinsicTriangulation& tri, const CutGraph& cut, const PlanarLayout& layout,
                               const ChartAtlasOptions& options) {
  const auto start = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("build_chart_atlas: " + why);
  if (layout.corner_uv.size() != at(tri.n_halfedges()) || cut.is_cut_edge.size() != at(tri.n_edges()) ||
      cut.loop_of_edge.size() != at(tri.n_edges()))
    throw InvalidInput("build_chart_atlas: layout or cut graph does not belong to this triangulation");
  if (options.singular_vertex >= tri.n_vertices())
    throw InvalidInput("build_chart_atlas: singular vertex " + std::to_string(options.singular_vertex) +
                       " out of range");
  AtlasContext c = make_context(tri, cut, layout, options);
  ChartAtlas atlas;
  atlas.model = options.model;
  atlas.singular_vertex = options.singular_vertex;
  atlas.excluded_face = c.excluded;
  atlas.layout_diameter = layout.diameter;
  atlas.extended = c.extended;
  atlas.stats.excluded_faces = static_cast<int>(std::count(c.excluded.begin(), c.excluded.end(), 1));
  atlas.charts.push_back(central_chart(c));
  const ChainDecomposition d = decompose_cut_graph(c);
  for (std::size_t k = 0; k < d.chains.size(); ++k)
    if (!d.chains[k].empty()) {
      ++atlas.stats.chains;
      add_chain_charts(c, d.chains[k], d.chain_loop[k], atlas, false);
    }
  for (int v : d.nodes) {
    AtlasChart chart;
    chart.kind = ChartKind::node;
    // A star closes up unless v is a cone (user cones): then its seam shows in the verification.
    grow_star_chart(c, {v}, chart);
    if (!chart.faces.empty()) {
      atlas.charts.push_back(std::move(chart));
      ++atlas.stats.nodes;
    }
  }
  index_faces(atlas, tri.n_faces());
  build_transitions(tri, atlas);
  atlas.stats.seconds = seconds_since(start);
  return atlas;
}

const char* to_string(ChartKind kind) {
  switch (kind) {
    case ChartKind::central: return "central";
    case ChartKind::chain: return "chain";
    case ChartKind::node: return "node";
  }
  return "?";
}

const char* to_string(TransitionKind kind) {
  switch (kind) {
    case TransitionKind::identity: return "identity";
    case TransitionKind::translation: return "translation";
    case TransitionKind::rigid: return "rigid";
    case TransitionKind::affine: return "affine";
    case TransitionKind::projective: return "projective";
  }
  return "?";
}

const char* to_string(MotionModel model) {
  switch (model) {
    case MotionModel::rigid: return "rigid";
    case MotionModel::projective: return "projective";
  }
  return "?";
}

}  // namespace msp
