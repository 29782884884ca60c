#include "msp/atlas/charts/uv_atlas_check.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <set>

#include "msp/atlas/charts/atlas_verification.h"
#include "msp/atlas/charts/homography_fit.h"
#include "msp/atlas/charts/rigid_motion.h"
#include "msp/core/edge_table.h"
#include "msp/core/errors.h"

namespace msp {

namespace {

using Vec2 = Eigen::Vector2d;
std::size_t at(int i) { return static_cast<std::size_t>(i); }
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

constexpr const char* class_names[seam_class_count] = {"translation", "rotation",   "rigid", "similarity",
                                                       "affine",      "projective", "none"};

//! Face adjacency of an oriented manifold: per corner slot 3 f + k (the edge from corner k to
//! corner k + 1), the face and corner slot across it (−1 on the boundary).
struct Adjacency {
  EdgeTable edges;
  std::vector<int> twin;  //!< per corner slot: the slot of the same edge in the other face, or −1
};

Adjacency build_adjacency(const TriangleMesh& mesh) {
  Adjacency a;
  a.edges = build_edge_table(mesh);
  a.twin.assign(3 * mesh.n_faces(), -1);
  for (std::size_t e = 0; e < a.edges.n_edges(); ++e) {
    const std::string name =
        "edge (" + std::to_string(a.edges.vertices[e][0]) + ", " + std::to_string(a.edges.vertices[e][1]) + ")";
    if (a.edges.n_uses(e) > 2) throw InvalidInput(name + " is in more than two faces (non-manifold)");
    if (a.edges.n_uses(e) < 2) continue;
    const EdgeUse &u = a.edges.uses_begin(e)[0], &v = a.edges.uses_begin(e)[1];
    if (u.forward == v.forward) throw InvalidInput(name + ": its two faces are oriented inconsistently");
    a.twin[at(3 * u.face + u.corner)] = 3 * v.face + v.corner;
    a.twin[at(3 * v.face + v.corner)] = 3 * u.face + u.corner;
  }
  for (std::size_t f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (a.edges.face_edge[3 * f + at(k)] < 0) throw InvalidInput("face " + std::to_string(f) + " repeats a vertex");
  return a;
}

std::string sci(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

int find(std::vector<int>& parent, int i) {
  while (parent[at(i)] != i) i = parent[at(i)] = parent[at(parent[at(i)])];
  return i;
}

struct Layout {
  const TriangleMesh& mesh;
  const std::vector<Vec2>& uv;
  Adjacency adj;
  std::vector<char> seam_slot;  //!< per corner slot: its edge is a seam
  const Vec2& corner(int slot) const { return uv[at(slot)]; }
  int vertex(int slot) const { return mesh.triangles[at(slot / 3)][at(slot % 3)]; }
  static int next(int slot) { return slot / 3 * 3 + (slot % 3 + 1) % 3; }
  static int prev(int slot) { return slot / 3 * 3 + (slot % 3 + 2) % 3; }
};

// ---- seams ----

//! A seam edge seen from its side-a slot s (corner s = tail, next(s) = head): the twin slot t is side b.
struct SeamEdge {
  int slot_a = -1, slot_b = -1;
};
//! UVs of vertex x of the seam edge on side a and side b.
std::array<Vec2, 2> sides_at(const Layout& L, const SeamEdge& s, int x) {
  const int a = L.vertex(s.slot_a) == x ? s.slot_a : Layout::next(s.slot_a);
  const int b = L.vertex(s.slot_b) == x ? s.slot_b : Layout::next(s.slot_b);
  return {L.corner(a), L.corner(b)};
}

//! Groups the seam edges into seams (chains sharing both copies of their common vertex), each
//! edge oriented so that its side a is the seam's side a. Returns per seam its oriented edges.
std::vector<std::vector<SeamEdge>> group_seams(const Layout& L, const std::vector<int>& face_chart) {
  std::vector<SeamEdge> edges;
  std::vector<std::vector<int>> at_vertex(L.mesh.n_vertices());
  for (int s = 0; s < static_cast<int>(L.seam_slot.size()); ++s)
    if (L.seam_slot[at(s)] && s < L.adj.twin[at(s)]) {
      const int id = static_cast<int>(edges.size());
      edges.push_back({s, L.adj.twin[at(s)]});
      at_vertex[at(L.vertex(s))].push_back(id);
      at_vertex[at(L.vertex(Layout::next(s)))].push_back(id);
    }
  std::vector<char> done(edges.size(), 0);
  std::vector<std::vector<SeamEdge>> seams;
  auto chart = [&](int slot) { return face_chart[at(slot / 3)]; };
  for (std::size_t first = 0; first < edges.size(); ++first) {
    if (done[first]) continue;
    std::vector<SeamEdge> seam{edges[first]}, stack{edges[first]};
    done[first] = 1;
    while (!stack.empty()) {
      const SeamEdge e = stack.back();
      stack.pop_back();
      for (int x : {L.vertex(e.slot_a), L.vertex(Layout::next(e.slot_a))}) {
        const std::array<Vec2, 2> mine = sides_at(L, e, x);
        for (int id : at_vertex[at(x)]) {
          if (done[at(id)]) continue;
          SeamEdge o = edges[at(id)];
          std::array<Vec2, 2> theirs = sides_at(L, o, x);
          if (theirs[0] == mine[1] && theirs[1] == mine[0]) {
            std::swap(o.slot_a, o.slot_b);
            std::swap(theirs[0], theirs[1]);
          }
          if (theirs[0] != mine[0] || theirs[1] != mine[1] || chart(o.slot_a) != chart(e.slot_a) ||
              chart(o.slot_b) != chart(e.slot_b))
            continue;
          done[at(id)] = 1;
          seam.push_back(o);
          stack.push_back(o);
        }
      }
    }
    seams.push_back(std::move(seam));
  }
  return seams;
}

// ---- fits ----

double max_misfit(const Eigen::Matrix3d& m, const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
  double r = 0;
  for (std::size_t i = 0; i < p.size(); ++i) r = std::max(r, (apply_motion(m, p[i]) - q[i]).norm());
  return r;
}

Eigen::Matrix3d linear_plus_fitted_translation(const Eigen::Matrix2d& a, const std::vector<Vec2>& p,
                                               const std::vector<Vec2>& q) {
  Vec2 pc, qc;
  centroids(p, q, pc, qc);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = a;
  m.topRightCorner<2, 1>() = qc - a * pc;
  return m;
}

//! q ≈ a p + b with a complex (rotation and uniform scale): a = Σ conj(p') q' / Σ |p'|² on centred points.
Eigen::Matrix3d fit_similarity(const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
  Vec2 pc, qc;
  centroids(p, q, pc, qc);
  double re = 0, im = 0, norm = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i] - pc, b = q[i] - qc;
    re += a.dot(b);
    im += cross2(a, b);
    norm += a.squaredNorm();
  }
  Eigen::Matrix2d l = Eigen::Matrix2d::Identity();
  if (norm > 0) l << re / norm, -im / norm, im / norm, re / norm;
  return linear_plus_fitted_translation(l, p, q);
}

//! The points span the plane: the smaller eigenvalue of their centred scatter is not negligible.
bool spans_plane(const std::vector<Vec2>& p) {
  if (p.size() < 3) return false;
  Vec2 c = Vec2::Zero();
  for (const Vec2& x : p) c += x;
  c /= static_cast<double>(p.size());
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  for (const Vec2& x : p) s += (x - c) * (x - c).transpose();
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s).eigenvalues();
  return ev(1) > 0 && ev(0) > 1e-16 * ev(1);
}

void fit_seam(UvSeam& seam, const std::vector<Vec2>& p, const std::vector<Vec2>& q, double diagonal, double tol) {
  const double scale = std::max(diagonal, 1e-300);
  auto set = [&](SeamClass c, const Eigen::Matrix3d& m, bool determined = true) {
    SeamFit& f = seam.fits[at(static_cast<int>(c))];
    f.matrix = m;
    f.residual = max_misfit(m, p, q) / scale;
    f.determined = determined;
  };
  set(SeamClass::translation, linear_plus_fitted_translation(Eigen::Matrix2d::Identity(), p, q));
  double best = -1;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix2d r;
    const int c = (k == 0) - (k == 2), s = (k == 1) - (k == 3);  // exact cos, sin of kπ/2
    r << c, -s, s, c;
    const Eigen::Matrix3d m = linear_plus_fitted_translation(r, p, q);
    const double res = max_misfit(m, p, q) / scale;
    if (best < 0 || res < best) {
      best = res;
      seam.quarter_turns = k;
      seam.fits[at(static_cast<int>(SeamClass::rotation))] = {m, res, true};
    }
  }
  set(SeamClass::rigid, fit_rigid_motion(p, q));
  set(SeamClass::similarity, fit_similarity(p, q), p.size() >= 2);
  const Eigen::Matrix3d affine = fit_affine_map(p, q);
  const bool affine_determined = spans_plane(p);
  set(SeamClass::affine, affine, affine_determined);
  const Eigen::Matrix2d l = affine.topLeftCorner<2, 2>();
  seam.orthogonality_residual = (l.transpose() * l - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff();
  Eigen::Matrix3d h = affine;  // an affine map is a homography: the fallback and the bound
  bool h_determined = false;
  if (affine_determined && p.size() >= 4) try {
      const Eigen::Matrix3d fitted = fit_homography(p, q).matrix;
      h_determined = true;
      if (max_misfit(fitted, p, q) < max_misfit(affine, p, q)) h = fitted;
    } catch (const InvalidInput&) {  // degenerate: no unique homography
    }
  set(SeamClass::projective, h, h_determined);
  seam.kind = SeamClass::none;
  for (int c = 0; c < 6; ++c)
    if (seam.fits[at(c)].residual <= tol) {
      seam.kind = static_cast<SeamClass>(c);
      break;
    }
}

//! ok and message: every failed check, the first failing seam named.
void judge(const UvAtlasCheckOptions& o, UvAtlasCheck& r) {
  std::vector<std::string> failures;
  for (std::size_t i = 0; i < r.seams.size(); ++i)
    if (r.seams[i].kind > o.required) {
      const UvSeam& s = r.seams[i];
      failures.push_back("seam " + std::to_string(i) + " (edge " + std::to_string(s.edges[0][0]) + "-" +
                         std::to_string(s.edges[0][1]) + ", " + std::to_string(s.edges.size()) + " edges) is " +
                         to_string(s.kind) + ", not " + to_string(o.required) + " (residual " +
                         sci(s.fits[at(static_cast<int>(o.required))].residual) + ")");
      break;
    }
  if (!r.cocycle_failures.empty())
    failures.push_back(
        std::to_string(r.cocycle_failures.size()) + " vertices where the cocycle does not close (first: " +
        std::to_string(r.cocycle_failures[0].vertex) + ", residual " + sci(r.cocycle_failures[0].residual) + ")");
  if (r.flipped_triangles)
    failures.push_back(std::to_string(r.flipped_triangles) + " flipped triangles (first: face " +
                       std::to_string(r.flipped[0]) + ")");
  if (r.overlapping_pairs)
    failures.push_back(std::to_string(r.overlapping_pairs) + " overlapping triangle pairs (first: faces " +
                       std::to_string(r.overlaps[0][0]) + ", " + std::to_string(r.overlaps[0][1]) + ")");
  r.ok = failures.empty();
  for (const std::string& f : failures) r.message += (r.message.empty() ? "" : "; ") + f;
}

//! The seam totals in msp atlas's keys.
void summarise_seams(UvAtlasCheck& r) {
  for (const UvSeam& s : r.seams) {
    ++r.class_counts[at(static_cast<int>(s.kind))];
    r.transition_class = std::max(r.transition_class, s.kind);
    const int used = std::min(static_cast<int>(s.kind), static_cast<int>(SeamClass::projective));
    r.max_transition_residual = std::max(r.max_transition_residual, s.fits[at(used)].residual);
    r.max_affine_fit_residual =
        std::max(r.max_affine_fit_residual, s.fits[at(static_cast<int>(SeamClass::affine))].residual);
    const bool determined = s.fits[at(static_cast<int>(SeamClass::affine))].determined;
    if (determined) r.max_orthogonality_residual = std::max(r.max_orthogonality_residual, s.orthogonality_residual);
    r.underdetermined_fits += !determined;
  }
  switch (r.transition_class) {
    case SeamClass::translation:
      r.transition_group = "translation";
      break;
    case SeamClass::rotation:
    case SeamClass::rigid:
      r.transition_group = "rigid";
      break;
    case SeamClass::similarity:
    case SeamClass::affine:
      r.transition_group = "affine";
      break;
    case SeamClass::projective:
      r.transition_group = "projective";
      break;
    case SeamClass::none:
      r.transition_group = "none";
      break;
  }
}

// The cocycle, overlaps and distortion are below check_uv_atlas.
void check_cocycles(const Layout& L, const std::vector<UvSeam>& seams, const std::vector<int>& seam_of_slot,
                    const UvAtlasCheckOptions& o, UvAtlasCheck& r);
void check_overlaps(const Layout& L, const UvAtlasCheckOptions& o, UvAtlasCheck& r);
void measure_distortion(const Layout& L, UvAtlasCheck& r);

}  // namespace

const char* to_string(SeamClass c) { return class_names[at(static_cast<int>(c))]; }

SeamClass seam_class_from_string(const std::string& name) {
  for (int c = 0; c < seam_class_count; ++c)
    if (name == class_names[at(c)]) return static_cast<SeamClass>(c);
  throw InvalidInput("unknown transition class '" + name +
                     "' (expected translation, rotation, rigid, similarity, affine, projective or none)");
}

bool UvAtlasCheckOptions::is_valid(std::string* why) const {
  const char* problem = nullptr;
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    problem = "tolerance must be positive";
  else if (!(angle_tolerance > 0) || !std::isfinite(angle_tolerance))
    problem = "angle_tolerance must be positive";
  else if (max_listed < 0)
    problem = "max_listed must be >= 0";
  if (problem && why) *why = problem;
  return problem == nullptr;
}

UvAtlasCheck check_uv_atlas(const TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& corner_uv,
                            const UvAtlasCheckOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!o.is_valid(&why)) throw InvalidInput("check_uv_atlas: " + why);
  if (corner_uv.size() != 3 * mesh.n_faces())
    throw InvalidInput("check_uv_atlas: " + std::to_string(corner_uv.size()) + " corner UVs for " +
                       std::to_string(mesh.n_faces()) + " faces (need 3 per face)");
  for (std::size_t i = 0; i < corner_uv.size(); ++i)
    if (!corner_uv[i].allFinite())
      throw InvalidInput("face " + std::to_string(i / 3) + " corner " + std::to_string(i % 3) + ": non-finite UV");
  Layout L{mesh, corner_uv, build_adjacency(mesh), {}};
  UvAtlasCheck r;
  // Seam slots and charts.
  L.seam_slot.assign(corner_uv.size(), 0);
  std::vector<int> parent(mesh.n_faces());
  std::iota(parent.begin(), parent.end(), 0);
  for (int s = 0; s < static_cast<int>(corner_uv.size()); ++s) {
    const int t = L.adj.twin[at(s)];
    if (t < 0) {
      ++r.boundary_edges;
      continue;
    }
    const bool seam = L.corner(s) != L.corner(Layout::next(t)) || L.corner(Layout::next(s)) != L.corner(t);
    L.seam_slot[at(s)] = seam;
    if (!seam) parent[at(find(parent, s / 3))] = find(parent, t / 3);
  }
  r.face_chart.resize(mesh.n_faces());
  std::vector<int> chart_id(mesh.n_faces(), -1);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    int& id = chart_id[at(find(parent, static_cast<int>(f)))];
    if (id < 0) id = r.charts++;
    r.face_chart[f] = id;
  }
  Eigen::AlignedBox2d box;
  for (const Vec2& p : corner_uv) box.extend(p);
  r.layout_diagonal = box.diagonal().norm();
  // Seams and their fits.
  std::vector<int> seam_of_slot(corner_uv.size(), -1);
  for (const std::vector<SeamEdge>& edges : group_seams(L, r.face_chart)) {
    UvSeam seam;
    seam.chart_a = r.face_chart[at(edges[0].slot_a / 3)];
    seam.chart_b = r.face_chart[at(edges[0].slot_b / 3)];
    std::set<std::array<double, 4>> pairs;
    for (const SeamEdge& e : edges) {
      seam.edges.push_back({L.vertex(e.slot_a), L.vertex(Layout::next(e.slot_a))});
      seam.faces.push_back({e.slot_a / 3, e.slot_b / 3});
      seam_of_slot[at(e.slot_a)] = 2 * static_cast<int>(r.seams.size());  // even: side a, odd: side b
      seam_of_slot[at(e.slot_b)] = 2 * static_cast<int>(r.seams.size()) + 1;
      for (int x : {L.vertex(e.slot_a), L.vertex(Layout::next(e.slot_a))}) {
        const std::array<Vec2, 2> s = sides_at(L, e, x);
        pairs.insert({s[0].x(), s[0].y(), s[1].x(), s[1].y()});
      }
    }
    std::vector<Vec2> p, q;
    for (const std::array<double, 4>& x : pairs) {
      p.emplace_back(x[0], x[1]);
      q.emplace_back(x[2], x[3]);
    }
    seam.points = static_cast<int>(p.size());
    fit_seam(seam, p, q, r.layout_diagonal, o.tolerance);
    r.seam_edges += static_cast<int>(edges.size());
    r.seams.push_back(std::move(seam));
  }
  summarise_seams(r);
  check_cocycles(L, r.seams, seam_of_slot, o, r);
  check_overlaps(L, o, r);
  measure_distortion(L, r);
  judge(o, r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

//! The faces around interior vertex v in order, as corner slots at v; empty for a boundary vertex.
std::vector<int> fan(const Layout& L, int start_slot, int valence) {
  std::vector<int> slots{start_slot};
  for (int s = start_slot;;) {
    const int t = L.adj.twin[at(Layout::prev(s))];  // across the edge (prev, v)
    if (t < 0) return {};
    s = t;  // in the other face this edge runs v → prev: slot t sits at v
    if (s == start_slot) break;
    if (static_cast<int>(slots.size()) >= valence)
      throw InvalidInput("vertex " + std::to_string(L.vertex(start_slot)) + ": its faces do not form one fan");
    slots.push_back(s);
  }
  if (static_cast<int>(slots.size()) != valence)
    throw InvalidInput("vertex " + std::to_string(L.vertex(start_slot)) +
                       " is non-manifold (its faces form several fans)");
  return slots;
}

void check_cocycles(const Layout& L, const std::vector<UvSeam>& seams, const std::vector<int>& seam_of_slot,
                    const UvAtlasCheckOptions& o, UvAtlasCheck& r) {
  const int n = static_cast<int>(L.mesh.n_vertices());
  std::vector<int> first(at(n), -1), valence(at(n), 0);
  for (int s = 0; s < static_cast<int>(L.uv.size()); ++s) {
    if (first[at(L.vertex(s))] < 0) first[at(L.vertex(s))] = s;
    ++valence[at(L.vertex(s))];
  }
  const double scale = std::max(r.layout_diagonal, 1e-300);
  for (int v = 0; v < n; ++v) {
    if (first[at(v)] < 0) continue;
    const std::vector<int> slots = fan(L, first[at(v)], valence[at(v)]);
    if (slots.empty()) continue;
    ++r.interior_vertices;
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();  // current face's UVs → first face's frame
    double angle = 0;
    for (std::size_t i = 0; i <= slots.size(); ++i) {
      const int s = slots[i % slots.size()];
      if (i > 0) {  // crossed from the previous face into this one across edge slot prev(previous)
        const int crossed = Layout::prev(slots[i - 1]);
        const int code = seam_of_slot[at(crossed)];
        if (code >= 0) {
          const UvSeam& seam = seams[at(code / 2)];
          const Eigen::Matrix3d& fit =
              seam.fits[at(std::min(static_cast<int>(seam.kind), static_cast<int>(SeamClass::projective)))].matrix;
          // fit maps side a → side b; here we map this face's side into the previous face's side.
          const bool previous_is_a = code % 2 == 0;
          m = m * (previous_is_a ? Eigen::Matrix3d(fit.inverse()) : fit);
        }
      }
      if (i == slots.size()) break;
      const Vec2 p = apply_motion(m, L.corner(s)), a = apply_motion(m, L.corner(Layout::next(s))),
                 b = apply_motion(m, L.corner(Layout::prev(s)));
      angle += std::atan2(cross2(a - p, b - p), (a - p).dot(b - p));
    }
    double residual = 0;
    for (int s : {slots[0], Layout::next(slots[0]), Layout::prev(slots[0])})
      residual = std::max(residual, (apply_motion(m, L.corner(s)) - L.corner(s)).norm() / scale);
    const VertexCocycle c{v, angle, residual};
    if (std::abs(angle - 2 * std::numbers::pi) > o.angle_tolerance) {
      r.singular_vertices.push_back(c);
      continue;
    }
    r.max_cocycle_residual = std::max(r.max_cocycle_residual, residual);
    if (residual > o.tolerance) r.cocycle_failures.push_back(c);
  }
}

//! Interiors of the triangles intersect by more than eps: no edge normal of either separates them
//! (separating-axis theorem for convex polygons).
bool overlap(const std::array<Vec2, 3>& a, const std::array<Vec2, 3>& b, double eps) {
  for (const std::array<Vec2, 3>* t : {&a, &b})
    for (int k = 0; k < 3; ++k) {
      const Vec2 d = (*t)[at((k + 1) % 3)] - (*t)[at(k)];
      if (d.norm() == 0) continue;
      const Vec2 n = Vec2(-d.y(), d.x()).normalized();
      double amin = n.dot(a[0]), amax = amin, bmin = n.dot(b[0]), bmax = bmin;
      for (int i = 1; i < 3; ++i) {
        amin = std::min(amin, n.dot(a[at(i)]));
        amax = std::max(amax, n.dot(a[at(i)]));
        bmin = std::min(bmin, n.dot(b[at(i)]));
        bmax = std::max(bmax, n.dot(b[at(i)]));
      }
      if (amax <= bmin + eps || bmax <= amin + eps) return false;
    }
  return true;
}

void check_overlaps(const Layout& L, const UvAtlasCheckOptions& o, UvAtlasCheck& r) {
  const int nf = static_cast<int>(L.mesh.n_faces());
  auto tri = [&](int f) { return std::array<Vec2, 3>{L.corner(3 * f), L.corner(3 * f + 1), L.corner(3 * f + 2)}; };
  for (int f = 0; f < nf; ++f) {
    const std::array<Vec2, 3> t = tri(f);
    if (cross2(t[1] - t[0], t[2] - t[0]) <= 0) {
      ++r.flipped_triangles;
      if (static_cast<int>(r.flipped.size()) < o.max_listed) r.flipped.push_back(f);
    }
  }
  std::vector<std::vector<int>> chart_faces(at(r.charts));
  for (int f = 0; f < nf; ++f) {  // a zero-area triangle has no interior (and is counted as flipped)
    const std::array<Vec2, 3> t = tri(f);
    if (cross2(t[1] - t[0], t[2] - t[0]) != 0) chart_faces[at(r.face_chart[at(f)])].push_back(f);
  }
  const double eps = o.tolerance * r.layout_diagonal;
  std::vector<int> stamp(at(nf), -1);
  for (const std::vector<int>& faces : chart_faces) {
    // A uniform grid over the chart's box with about one face per cell.
    Eigen::AlignedBox2d box;
    for (int f : faces)
      for (int k = 0; k < 3; ++k) box.extend(L.corner(3 * f + k));
    const Vec2 size = box.sizes().cwiseMax(1e-300);
    const double cells = std::max(1.0, std::sqrt(static_cast<double>(faces.size())));
    const int nx = static_cast<int>(std::clamp(cells * std::sqrt(size.x() / size.y()), 1.0, 4096.0));
    const int ny = static_cast<int>(std::clamp(cells * std::sqrt(size.y() / size.x()), 1.0, 4096.0));
    auto cell = [&](const Vec2& p, int& i, int& j) {
      i = std::clamp(static_cast<int>((p.x() - box.min().x()) / size.x() * nx), 0, nx - 1);
      j = std::clamp(static_cast<int>((p.y() - box.min().y()) / size.y() * ny), 0, ny - 1);
    };
    std::vector<std::vector<int>> grid(at(nx * ny));
    std::vector<std::array<int, 4>> range(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) {
      Eigen::AlignedBox2d b;
      for (const Vec2& p : tri(faces[i])) b.extend(p);
      cell(b.min(), range[i][0], range[i][1]);
      cell(b.max(), range[i][2], range[i][3]);
      for (int x = range[i][0]; x <= range[i][2]; ++x)
        for (int y = range[i][1]; y <= range[i][3]; ++y) grid[at(y * nx + x)].push_back(static_cast<int>(i));
    }
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const std::array<Vec2, 3> a = tri(faces[i]);
      for (int x = range[i][0]; x <= range[i][2]; ++x)
        for (int y = range[i][1]; y <= range[i][3]; ++y)
          for (int j : grid[at(y * nx + x)]) {
            const int g = faces[at(j)];
            if (at(j) <= i || stamp[at(g)] == faces[i]) continue;
            stamp[at(g)] = faces[i];
            if (!overlap(a, tri(g), eps)) continue;
            ++r.overlapping_pairs;
            if (static_cast<int>(r.overlaps.size()) < o.max_listed) r.overlaps.push_back({faces[i], g});
          }
    }
  }
}

//! Per face, the Jacobian of surface → UV in an orthonormal frame of the surface triangle.
void measure_distortion(const Layout& L, UvAtlasCheck& r) {
  double surface = 0, uv_area = 0, weighted = 0;
  std::vector<std::array<double, 2>> face;  // (surface area, σ₁σ₂) of the faces with σ₂ > 0
  for (std::size_t f = 0; f < L.mesh.n_faces(); ++f) {
    const Triangle& t = L.mesh.triangles[f];
    const Vec3 e1 = L.mesh.points[at(t[1])] - L.mesh.points[at(t[0])],
               e2 = L.mesh.points[at(t[2])] - L.mesh.points[at(t[0])];
    const double area = 0.5 * e1.cross(e2).norm();
    if (!(area > 0)) continue;
    const Vec3 x = e1.normalized(), y = (e2 - e2.dot(x) * x).normalized();
    Eigen::Matrix2d p, u;
    p << e1.dot(x), e2.dot(x), e1.dot(y), e2.dot(y);
    const Vec2 a = L.corner(static_cast<int>(3 * f)), b = L.corner(static_cast<int>(3 * f + 1)),
               c = L.corner(static_cast<int>(3 * f + 2));
    u.col(0) = b - a;
    u.col(1) = c - a;
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(u * p.inverse()).singularValues();
    surface += area;
    uv_area += 0.5 * std::abs(cross2(b - a, c - a));
    if (!(sv(1) > 0)) continue;
    const double conformal = sv(0) / sv(1);
    r.max_conformal_distortion = std::max(r.max_conformal_distortion, conformal);
    weighted += area * conformal;
    face.push_back({area, sv(0) * sv(1)});
  }
  if (surface > 0) r.mean_conformal_distortion = weighted / surface;
  if (face.empty() || !(uv_area > 0)) return;
  const double normal = uv_area / surface;
  r.min_area_ratio = r.max_area_ratio = face[0][1] / normal;
  for (const std::array<double, 2>& x : face) {
    r.min_area_ratio = std::min(r.min_area_ratio, x[1] / normal);
    r.max_area_ratio = std::max(r.max_area_ratio, x[1] / normal);
  }
}
}  // namespace

}  // namespace msp
