#include "msp/io/cad_shell.h"

#ifdef MSP_HAVE_OCCT
#include <BRep_Builder.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Curve.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <algorithm>
#include <tuple>
#include <unordered_map>

#include "msp/core/errors.h"

namespace msp {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TColStd_Array1OfReal real_array(const std::vector<double>& v) {
  TColStd_Array1OfReal a(1, static_cast<int>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a.SetValue(static_cast<int>(i) + 1, v[i]);
  return a;
}
TColStd_Array1OfInteger int_array(const std::vector<int>& v) {
  TColStd_Array1OfInteger a(1, static_cast<int>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a.SetValue(static_cast<int>(i) + 1, v[i]);
  return a;
}

Handle(Geom_BSplineSurface) bspline_surface(const StepPatch& s) {
  const int nu = s.poles_u(), nv = s.poles_v();
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const Vec3& x = s.points[static_cast<std::size_t>(i * nv + j)];
      poles.SetValue(i + 1, j + 1, gp_Pnt(x.x(), x.y(), x.z()));
    }
  const std::vector<double> ku = s.knots_u.empty() ? std::vector<double>{0, 1} : s.knots_u;
  const std::vector<double> kv = s.knots_v.empty() ? std::vector<double>{0, 1} : s.knots_v;
  const std::vector<int> mu = s.knots_u.empty() ? std::vector<int>{s.degree_u + 1, s.degree_u + 1} : s.mults_u;
  const std::vector<int> mv = s.knots_v.empty() ? std::vector<int>{s.degree_v + 1, s.degree_v + 1} : s.mults_v;
  return new Geom_BSplineSurface(poles, real_array(ku), real_array(kv), int_array(mu), int_array(mv), s.degree_u,
                                 s.degree_v);
}

//! Removes inner knots of multiplicity = degree down to the lowest multiplicity the surface
//! allows within tol (OCCT checks the removal against tol). Returns the knots removed.
int reduce_knots(const Handle(Geom_BSplineSurface)& s, double tol) {
  int removed = 0;
  for (int k = s->NbUKnots() - 1; k >= 2; --k)
    for (int m = 1; m < s->UMultiplicity(k); ++m)
      if (s->RemoveUKnot(k, m, tol)) { ++removed; break; }
  for (int k = s->NbVKnots() - 1; k >= 2; --k)
    for (int m = 1; m < s->VMultiplicity(k); ++m)
      if (s->RemoveVKnot(k, m, tol)) { ++removed; break; }
  return removed;
}

//! The unit square's side k in wire order (counter-clockwise in (u, v)): from corner k to corner
//! k + 1, corners (0,0), (1,0), (1,1), (0,1).
constexpr std::array<std::array<double, 2>, 4> kCorner = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
gp_Pnt2d corner_uv(int k) { return gp_Pnt2d(kCorner[static_cast<std::size_t>(k % 4)][0], kCorner[static_cast<std::size_t>(k % 4)][1]); }
Vec3 to_vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

//! Vertices by position: a hash grid of cell `cell`, a corner joins a vertex within tol.
class VertexGrid {
 public:
  explicit VertexGrid(double tol) : tol_(tol), cell_(4 * tol) {}
  int find_or_add(const Vec3& x, double* moved) {
    const std::array<std::int64_t, 3> c = key(x);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(hash({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (int v : it->second)
            if ((points[static_cast<std::size_t>(v)] - x).norm() <= tol_) {
              *moved = (points[static_cast<std::size_t>(v)] - x).norm();
              return v;
            }
        }
    points.push_back(x);
    cells_[hash(c)].push_back(static_cast<int>(points.size()) - 1);
    *moved = 0;
    return static_cast<int>(points.size()) - 1;
  }
  std::vector<Vec3> points;

 private:
  std::array<std::int64_t, 3> key(const Vec3& x) const {
    return {static_cast<std::int64_t>(std::floor(x.x() / cell_)), static_cast<std::int64_t>(std::floor(x.y() / cell_)),
            static_cast<std::int64_t>(std::floor(x.z() / cell_))};
  }
  static std::uint64_t hash(const std::array<std::int64_t, 3>& c) {
    return static_cast<std::uint64_t>(c[0]) * 73856093ULL ^ static_cast<std::uint64_t>(c[1]) * 19349663ULL ^
           static_cast<std::uint64_t>(c[2]) * 83492791ULL;
  }
  double tol_, cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

//! One use of an edge by a face side.
struct EdgeUse {
  int face = -1, side = -1;
  bool forward = true;  //!< the side runs from the edge's first vertex to its last
};
struct EdgeRecord {
  int v0 = -1, v1 = -1;
  Handle(Geom_Curve) curve;  //!< the first face's side, parameter t ∈ [0, 1] from v0 to v1
  std::vector<EdgeUse> uses;
  double gap = 0;
};

//! The side's curve as t ∈ [0, 1] from corner `side` to corner side + 1.
Vec3 side_point(const Handle(Geom_BSplineSurface)& s, int side, double t) {
  const gp_Pnt2d a = corner_uv(side), b = corner_uv(side + 1);
  return to_vec(s->Value(a.X() + t * (b.X() - a.X()), a.Y() + t * (b.Y() - a.Y())));
}

//! The side's curve as a Geom_Curve in t (an iso-curve, reversed for sides 2 and 3).
Handle(Geom_Curve) side_curve(const Handle(Geom_BSplineSurface)& s, int side) {
  Handle(Geom_Curve) c = side % 2 == 0 ? s->VIso(side == 0 ? 0.0 : 1.0) : s->UIso(side == 1 ? 1.0 : 0.0);
  if (side >= 2) c = c->Reversed();  // Reversed() maps t to (first + last) − t: still [0, 1]
  return c;
}

struct Topology {
  std::vector<Handle(Geom_BSplineSurface)> surfaces;
  std::vector<std::array<int, 4>> corner;  //!< vertex per corner
  std::vector<std::array<int, 4>> edge;    //!< edge per side, −1: degenerated
  std::vector<EdgeRecord> edges;
  VertexGrid grid;
  double vertex_gap = 0;
  explicit Topology(double tol) : grid(tol) {}
};

//! Vertices, edges and their uses from the patches' corners and sides (see the header).
void build_topology(const std::vector<StepPatch>& patches, double tol, bool knots, Topology& t, StepWriteReport& rep) {
  const std::size_t n = patches.size();
  t.surfaces.resize(n);
  t.corner.resize(n);
  t.edge.resize(n);
  struct Side {
    int face, side, a, b;
    Vec3 mid;
  };
  std::vector<Side> sides;
  std::unordered_map<std::uint64_t, std::vector<int>> groups;
  constexpr int kSamples = 9;
  for (std::size_t p = 0; p < n; ++p) {
    t.surfaces[p] = bspline_surface(patches[p]);
    if (knots) rep.knots_removed += reduce_knots(t.surfaces[p], 1e-3 * tol);
    const Handle(Geom_BSplineSurface)& s = t.surfaces[p];
    for (int k = 0; k < 4; ++k) {
      double moved = 0;
      t.corner[p][static_cast<std::size_t>(k)] = t.grid.find_or_add(to_vec(s->Value(corner_uv(k).X(), corner_uv(k).Y())), &moved);
      t.vertex_gap = std::max(t.vertex_gap, moved);
    }
    for (int k = 0; k < 4; ++k) {
      const int a = t.corner[p][static_cast<std::size_t>(k)], b = t.corner[p][static_cast<std::size_t>((k + 1) % 4)];
      double extent = 0;
      for (int i = 1; i <= kSamples; ++i) extent = std::max(extent, (side_point(s, k, double(i) / (kSamples + 1)) - t.grid.points[static_cast<std::size_t>(a)]).norm());
      if (a == b && extent <= tol) {
        t.edge[p][static_cast<std::size_t>(k)] = -1;
        ++rep.degenerated_edges;
        continue;
      }
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
      sides.push_back({static_cast<int>(p), k, a, b, side_point(s, k, 0.5)});
      groups[key].push_back(static_cast<int>(sides.size()) - 1);
    }
  }
  // Sides between the same two vertices are one edge; where more than two (rare: a side of the
  // hole along a domain edge), they pair up by the distance of their midpoints, nearest first.
  std::vector<char> done(sides.size(), 0);
  auto new_edge = [&](const std::vector<int>& members) {
    const Side& first = sides[static_cast<std::size_t>(members[0])];
    EdgeRecord e;
    e.v0 = first.a;
    e.v1 = first.b;
    e.curve = side_curve(t.surfaces[static_cast<std::size_t>(first.face)], first.side);
    const int id = static_cast<int>(t.edges.size());
    for (int m : members) {
      const Side& sd = sides[static_cast<std::size_t>(m)];
      const Handle(Geom_BSplineSurface)& s = t.surfaces[static_cast<std::size_t>(sd.face)];
      const bool forward = sd.a == e.v0 && (sd.a != sd.b || (side_point(s, sd.side, 0.25) - to_vec(e.curve->Value(0.25))).norm() <=
                                                                 (side_point(s, sd.side, 0.75) - to_vec(e.curve->Value(0.25))).norm());
      e.uses.push_back({sd.face, sd.side, forward});
      for (int i = 0; i <= kSamples + 1; ++i) {
        const double u = double(i) / (kSamples + 1);
        e.gap = std::max(e.gap, (side_point(s, sd.side, forward ? u : 1 - u) - to_vec(e.curve->Value(u))).norm());
      }
      t.edge[static_cast<std::size_t>(sd.face)][static_cast<std::size_t>(sd.side)] = id;
      done[static_cast<std::size_t>(m)] = 1;
    }
    t.edges.push_back(e);
  };
  for (std::size_t i = 0; i < sides.size(); ++i) {
    if (done[i]) continue;
    const Side& sd = sides[i];
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(sd.a, sd.b)) << 32) | static_cast<std::uint32_t>(std::max(sd.a, sd.b));
    const std::vector<int>& g = groups[key];
    if (g.size() <= 2) {
      new_edge(g);
      continue;
    }
    std::vector<std::tuple<double, int, int>> pairs;
    for (std::size_t x = 0; x < g.size(); ++x)
      for (std::size_t y = x + 1; y < g.size(); ++y)
        pairs.emplace_back((sides[static_cast<std::size_t>(g[x])].mid - sides[static_cast<std::size_t>(g[y])].mid).norm(), g[x], g[y]);
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [d, x, y] : pairs)
      if (!done[static_cast<std::size_t>(x)] && !done[static_cast<std::size_t>(y)]) new_edge({x, y});
    for (int x : g)
      if (!done[static_cast<std::size_t>(x)]) new_edge({x});
  }
}

//! flip[f] so that each shared edge is used once forwards, once backwards (breadth first over
//! the faces); returns the edges still used twice in one direction.
int orient_faces(const Topology& t, std::vector<char>& flip) {
  const std::size_t n = t.surfaces.size();
  flip.assign(n, 0);
  std::vector<char> seen(n, 0);
  int conflicts = 0;
  for (std::size_t root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    std::vector<int> queue = {static_cast<int>(root)};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int f = queue[q];
      for (int e : t.edge[static_cast<std::size_t>(f)]) {
        if (e < 0) continue;
        const EdgeRecord& rec = t.edges[static_cast<std::size_t>(e)];
        if (rec.uses.size() != 2) continue;
        const EdgeUse& mine = rec.uses[0].face == f ? rec.uses[0] : rec.uses[1];
        const EdgeUse& other = rec.uses[0].face == f ? rec.uses[1] : rec.uses[0];
        const bool want = (mine.forward != static_cast<bool>(flip[static_cast<std::size_t>(f)])) ? other.forward : !other.forward;
        const char f_other = static_cast<char>(want);  // flip other so its direction opposes mine
        if (!seen[static_cast<std::size_t>(other.face)]) {
          seen[static_cast<std::size_t>(other.face)] = 1;
          flip[static_cast<std::size_t>(other.face)] = f_other;
          queue.push_back(other.face);
        }
      }
    }
  }
  for (const EdgeRecord& rec : t.edges)
    if (rec.uses.size() == 2 && rec.uses[0].face != rec.uses[1].face &&
        (rec.uses[0].forward != static_cast<bool>(flip[static_cast<std::size_t>(rec.uses[0].face)])) ==
            (rec.uses[1].forward != static_cast<bool>(flip[static_cast<std::size_t>(rec.uses[1].face)])))
      ++conflicts;
  return conflicts;
}

//! The volume enclosed by the faces (flipped as `flip` says), from an 8 × 8 grid of triangles
//! per face: the divergence theorem on a watertight polyhedron (shared sides are sampled at the
//! same edge parameters on both faces). Only its sign is used: positive = outward normals.
double signed_volume(const Topology& t, const std::vector<char>& flip) {
  constexpr int n = 8;
  double v6 = 0;
  for (std::size_t f = 0; f < t.surfaces.size(); ++f) {
    std::array<Vec3, (n + 1) * (n + 1)> x;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) x[static_cast<std::size_t>(i * (n + 1) + j)] = to_vec(t.surfaces[f]->Value(double(i) / n, double(j) / n));
    auto at = [&](int i, int j) -> const Vec3& { return x[static_cast<std::size_t>(i * (n + 1) + j)]; };
    double face = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        face += at(i, j).dot(at(i + 1, j).cross(at(i + 1, j + 1))) + at(i, j).dot(at(i + 1, j + 1).cross(at(i, j + 1)));
    v6 += flip[f] ? -face : face;
  }
  return v6 / 6;
}

//! The OpenCASCADE shape of the topology: shared vertices and edges, one face per patch, one
//! shell, a solid around it when closed.
TopoDS_Shape make_shape(const Topology& t, double tol, const StepWriteOptions& options, StepWriteReport& rep) {
  BRep_Builder b;
  const double tmin = Precision::Confusion();
  std::vector<double> vtol(t.grid.points.size(), std::max(tmin, 2 * t.vertex_gap));
  std::vector<double> etol(t.edges.size());
  for (std::size_t e = 0; e < t.edges.size(); ++e) {
    const EdgeRecord& r = t.edges[e];
    etol[e] = std::max(tmin, 1.5 * r.gap);
    rep.max_edge_gap = std::max(rep.max_edge_gap, r.gap);
    if (r.gap > tol) ++rep.edges_over_tolerance;
    if (r.uses.size() == 1) ++rep.free_edges;
    if (r.uses.size() > 2) ++rep.multiple_edges;
    for (int v : {r.v0, r.v1}) vtol[static_cast<std::size_t>(v)] = std::max(vtol[static_cast<std::size_t>(v)], etol[e]);
  }
  std::vector<TopoDS_Vertex> vs(t.grid.points.size());
  for (std::size_t v = 0; v < vs.size(); ++v) {
    const Vec3& x = t.grid.points[v];
    b.MakeVertex(vs[v], gp_Pnt(x.x(), x.y(), x.z()), vtol[v]);
  }
  std::vector<TopoDS_Edge> es(t.edges.size());
  for (std::size_t e = 0; e < es.size(); ++e) {
    const EdgeRecord& r = t.edges[e];
    b.MakeEdge(es[e], r.curve, etol[e]);
    b.Add(es[e], vs[static_cast<std::size_t>(r.v0)].Oriented(TopAbs_FORWARD));
    b.Add(es[e], vs[static_cast<std::size_t>(r.v1)].Oriented(TopAbs_REVERSED));
  }
  std::vector<char> flip;
  rep.orientation_conflicts = orient_faces(t, flip);
  TopoDS_Shell shell;
  b.MakeShell(shell);
  for (std::size_t f = 0; f < t.surfaces.size(); ++f) {
    TopoDS_Face face;
    b.MakeFace(face, t.surfaces[f], tmin);
    TopoDS_Wire wire;
    b.MakeWire(wire);
    for (int k = 0; k < 4; ++k) {
      const gp_Pnt2d a = corner_uv(k), c = corner_uv(k + 1);
      const int e = t.edge[f][static_cast<std::size_t>(k)];
      if (e < 0) {  // a collapsed side: a degenerated edge with its parameter curve only
        TopoDS_Edge d;
        b.MakeEdge(d);
        b.UpdateEdge(d, new Geom2d_Line(a, gp_Dir2d(c.X() - a.X(), c.Y() - a.Y())), face, tmin);
        b.Degenerated(d, Standard_True);
        const TopoDS_Vertex& v = vs[static_cast<std::size_t>(t.corner[f][static_cast<std::size_t>(k)])];
        b.Add(d, v.Oriented(TopAbs_FORWARD));
        b.Add(d, v.Oriented(TopAbs_REVERSED));
        b.Range(d, 0.0, 1.0);
        b.Add(wire, d);
        continue;
      }
      const EdgeRecord& r = t.edges[static_cast<std::size_t>(e)];
      bool forward = true;
      for (const EdgeUse& u : r.uses)
        if (u.face == static_cast<int>(f) && u.side == k) forward = u.forward;
      // The parameter curve runs with the edge (t = 0 at v0): from the side's start if forward.
      const gp_Pnt2d from = forward ? a : c, to = forward ? c : a;
      b.UpdateEdge(es[static_cast<std::size_t>(e)], new Geom2d_Line(from, gp_Dir2d(to.X() - from.X(), to.Y() - from.Y())), face,
                   etol[static_cast<std::size_t>(e)]);
      b.Add(wire, es[static_cast<std::size_t>(e)].Oriented(forward ? TopAbs_FORWARD : TopAbs_REVERSED));
    }
    wire.Closed(Standard_True);
    b.Add(face, wire);
    if (flip[f]) face.Reverse();
    b.Add(shell, face);
  }
  for (TopoDS_Edge& e : es) {
    b.Range(e, 0.0, 1.0);
    b.SameRange(e, Standard_True);
    b.SameParameter(e, Standard_True);
  }
  rep.faces = static_cast<int>(t.surfaces.size());
  rep.edges = static_cast<int>(es.size());
  rep.vertices = static_cast<int>(vs.size());
  rep.shells = 1;
  rep.closed = rep.free_edges == 0 && rep.multiple_edges == 0 && rep.orientation_conflicts == 0;
  shell.Closed(rep.closed);
  if (!rep.closed || !options.solid) return shell;
  // Outward normals (BRepLib::OrientClosedSolid classifies a point instead: 1.3 ms a face).
  const auto t0 = Clock::now();
  if (signed_volume(t, flip) < 0) shell.Reverse();
  const double orient_seconds = since(t0);
  TopoDS_Solid solid;
  b.MakeSolid(solid);
  b.Add(solid, shell);
  rep.orient_seconds = orient_seconds;
  rep.solid = true;
  return solid;
}

//! The checks, the topology and the shape: what write_step and write_iges share.
TopoDS_Shape build_shape_impl(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                         const StepWriteOptions& options, StepWriteReport& rep) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const StepPatch& s : patches)
    for (const Vec3& x : s.points) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  rep.diagonal = (hi - lo).norm();
  rep.tolerance = options.relative_tolerance * std::max(rep.diagonal, 1e-300);
  const auto t0 = Clock::now();
  try {
    Topology t(rep.tolerance);
    build_topology(patches, rep.tolerance, options.reduce_knots, t, rep);
    rep.topology_seconds = since(t0);
    TopoDS_Shape shape = make_shape(t, rep.tolerance, options, rep);
    rep.build_seconds = since(t0);
    return shape;
  } catch (const Standard_Failure& e) {
    throw IOError(path.string() + ": OpenCASCADE cannot build the shell: " + std::string(e.GetMessageString()));
  }
}
}  // namespace

TopoDS_Shape build_cad_shell(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                             const StepWriteOptions& options, StepWriteReport& rep) {
  return build_shape_impl(path, patches, options, rep);
}

}  // namespace msp
#endif
