#include "msp/atlas/mesh/intrinsic_triangulation.h"

#include "msp/atlas/mesh/triangle_geometry.h"
#include "msp/core/errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

namespace msp {
namespace {

// Edge ids for a simplicial triangle list: sides with the same unordered vertex pair share an
// id. Also returns, per edge, the first side (3f + c) that uses it.
struct SimplicialEdges {
  std::vector<Triangle> face_edges;
  std::vector<int> first_side;
};

SimplicialEdges simplicial_edges(int n_vertices, const std::vector<Triangle>& triangles) {
  const int n_faces = static_cast<int>(triangles.size());
  std::vector<std::pair<long long, int>> keys;  // (min * n + max, side)
  keys.reserve(3 * static_cast<std::size_t>(n_faces));
  for (int f = 0; f < n_faces; ++f) {
    const Triangle& t = triangles[f];
    for (int c = 0; c < 3; ++c) {
      if (t[c] < 0 || t[c] >= n_vertices) {
        throw InvalidInput("face " + std::to_string(f) + " refers to vertex " + std::to_string(t[c]) +
                           ", which does not exist (" + std::to_string(n_vertices) + " vertices)");
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      throw InvalidInput("face " + std::to_string(f) + " repeats a vertex (" + std::to_string(t[0]) + ", " +
                         std::to_string(t[1]) + ", " + std::to_string(t[2]) + ")");
    }
    for (int c = 0; c < 3; ++c) {
      const long long a = std::min(t[c], t[(c + 1) % 3]), b = std::max(t[c], t[(c + 1) % 3]);
      keys.emplace_back(a * n_vertices + b, 3 * f + c);
    }
  }
  std::sort(keys.begin(), keys.end());
  SimplicialEdges out;
  out.face_edges.assign(n_faces, Triangle{-1, -1, -1});
  for (std::size_t s = 0; s < keys.size(); ++s) {
    if (s == 0 || keys[s].first != keys[s - 1].first) out.first_side.push_back(keys[s].second);
    const int side = keys[s].second;
    out.face_edges[side / 3][side % 3] = static_cast<int>(out.first_side.size()) - 1;
  }
  return out;
}

}  // namespace

IntrinsicTriangulation IntrinsicTriangulation::from_mesh(const TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.n_vertices());
  const SimplicialEdges se = simplicial_edges(nv, mesh.triangles);
  std::vector<double> lengths(se.first_side.size());
  for (std::size_t e = 0; e < lengths.size(); ++e) {
    const int side = se.first_side[e];
    const Triangle& t = mesh.triangles[side / 3];
    const int a = t[side % 3], b = t[(side % 3 + 1) % 3];
    lengths[e] = (mesh.points[a] - mesh.points[b]).norm();
    if (!(lengths[e] > 0.0) || !std::isfinite(lengths[e])) {
      throw InvalidInput("edge (" + std::to_string(a) + ", " + std::to_string(b) + ") has length " +
                         std::to_string(lengths[e]) + " (coincident or non-finite points)");
    }
  }
  return build(nv, mesh.triangles, se.face_edges, lengths);
}

IntrinsicTriangulation IntrinsicTriangulation::from_lengths(int n_vertices, const std::vector<Triangle>& triangles,
                                                            const std::vector<double>& side_lengths) {
  if (side_lengths.size() != 3 * triangles.size()) {
    throw InvalidInput("from_lengths: " + std::to_string(side_lengths.size()) + " side lengths for " +
                       std::to_string(triangles.size()) + " faces (expected 3 per face)");
  }
  const SimplicialEdges se = simplicial_edges(n_vertices, triangles);
  std::vector<double> lengths(se.first_side.size(), -1.0);
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int e = se.face_edges[f][c];
      const double l = side_lengths[3 * f + c];
      if (lengths[e] < 0.0) {
        lengths[e] = l;
      } else if (std::abs(lengths[e] - l) > 1e-12 * std::max(lengths[e], l)) {
        throw InvalidInput("edge (" + std::to_string(triangles[f][c]) + ", " +
                           std::to_string(triangles[f][(c + 1) % 3]) + ") is given two lengths, " +
                           std::to_string(lengths[e]) + " and " + std::to_string(l));
      }
    }
  }
  return build(n_vertices, triangles, se.face_edges, lengths);
}

IntrinsicTriangulation IntrinsicTriangulation::from_gluing(int n_vertices, const std::vector<Triangle>& face_vertices,
                                                           const std::vector<Triangle>& face_edges,
                                                           const std::vector<double>& edge_lengths) {
  if (face_edges.size() != face_vertices.size()) {
    throw InvalidInput("from_gluing: " + std::to_string(face_edges.size()) + " edge triples for " +
                       std::to_string(face_vertices.size()) + " faces");
  }
  for (std::size_t f = 0; f < face_vertices.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      if (face_vertices[f][c] < 0 || face_vertices[f][c] >= n_vertices) {
        throw InvalidInput("face " + std::to_string(f) + " refers to vertex " + std::to_string(face_vertices[f][c]) +
                           ", which does not exist");
      }
      if (face_edges[f][c] < 0 || face_edges[f][c] >= static_cast<int>(edge_lengths.size())) {
        throw InvalidInput("face " + std::to_string(f) + " refers to edge " + std::to_string(face_edges[f][c]) +
                           ", which does not exist");
      }
    }
  }
  return build(n_vertices, face_vertices, face_edges, edge_lengths);
}

IntrinsicTriangulation IntrinsicTriangulation::build(int n_vertices, const std::vector<Triangle>& fv,
                                                     const std::vector<Triangle>& fe,
                                                     const std::vector<double>& edge_lengths) {
  IntrinsicTriangulation T;
  const int nf = static_cast<int>(fv.size());
  const int ne = static_cast<int>(edge_lengths.size());
  const int nh = 3 * nf;
  T.next_.resize(nh);
  T.twin_.assign(nh, -1);
  T.tail_.resize(nh);
  T.face_.resize(nh);
  T.edge_.resize(nh);
  T.face_half_.resize(nf);
  T.edge_half_.assign(ne, -1);
  T.vertex_half_.assign(n_vertices, -1);
  T.boundary_vertex_.assign(n_vertices, 0);
  T.u_.assign(n_vertices, 0.0);
  T.base_length_ = edge_lengths;
  T.base_lambda_.resize(ne);
  for (int e = 0; e < ne; ++e) {
    if (!(edge_lengths[e] > 0.0) || !std::isfinite(edge_lengths[e])) {
      throw InvalidInput("edge " + std::to_string(e) + " has length " + std::to_string(edge_lengths[e]) +
                         " (must be positive and finite)");
    }
    T.base_lambda_[e] = 2.0 * std::log(edge_lengths[e]);
  }
  for (int f = 0; f < nf; ++f) {
    T.face_half_[f] = 3 * f;
    for (int c = 0; c < 3; ++c) {
      const int h = 3 * f + c;
      T.next_[h] = 3 * f + (c + 1) % 3;
      T.tail_[h] = fv[f][c];
      T.face_[h] = f;
      T.edge_[h] = fe[f][c];
    }
  }
  T.pair_sides();
  T.index_vertices();
  return T;
}

void IntrinsicTriangulation::pair_sides() {
  const int nh = n_halfedges(), ne = n_edges();
  auto edge_name = [&](int h) {
    return "edge " + std::to_string(edge_[h]) + " (" + std::to_string(tail_[h]) + ", " +
           std::to_string(tail_[next_[h]]) + ")";
  };
  for (int h = 0; h < nh; ++h) {
    const int e = edge_[h];
    const int g = edge_half_[e];
    if (g < 0) {
      edge_half_[e] = h;
    } else if (twin_[g] < 0) {
      if (tail_[g] != tail_[next_[h]] || tail_[next_[g]] != tail_[h]) {
        throw InvalidInput(edge_name(h) + " is used by faces " + std::to_string(face_[g]) + " and " +
                           std::to_string(face_[h]) + " in the same direction (inconsistent orientation)");
      }
      twin_[g] = h;
      twin_[h] = g;
    } else {
      throw InvalidInput(edge_name(h) + " is non-manifold: used by more than two faces (" +
                         std::to_string(face_[g]) + ", " + std::to_string(face_[twin_[g]]) + ", " +
                         std::to_string(face_[h]) + ", ...)");
    }
  }
  for (int e = 0; e < ne; ++e) {
    if (edge_half_[e] < 0) throw InvalidInput("edge " + std::to_string(e) + " is used by no face");
  }
}

void IntrinsicTriangulation::index_vertices() {
  const int nh = n_halfedges(), nv = n_vertices();
  // Outgoing halfedge (the boundary one where there is one), boundary flags.
  std::vector<int> outgoing(nv, 0), boundary_out(nv, 0);
  for (int h = 0; h < nh; ++h) {
    const int v = tail_[h];
    ++outgoing[v];
    if (twin_[h] < 0) {
      ++n_boundary_edges_;
      ++boundary_out[v];
      vertex_half_[v] = h;
      boundary_vertex_[v] = 1;
      boundary_vertex_[tail_[next_[h]]] = 1;
    } else if (vertex_half_[v] < 0) {
      vertex_half_[v] = h;
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (outgoing[v] == 0) throw InvalidInput("vertex " + std::to_string(v) + " is not used by any face");
    if (boundary_out[v] > 1) {
      throw InvalidInput("vertex " + std::to_string(v) + " is non-manifold: " + std::to_string(boundary_out[v]) +
                         " boundary fans meet there");
    }
    // Walk the fan: h -> twin(prev(h)) rotates around tail(h).
    int count = 0;
    const int start = vertex_half_[v];
    int h = start;
    do {
      ++count;
      const int p = twin_[prev(h)];
      if (p < 0) break;
      h = p;
    } while (h != start && count <= outgoing[v]);
    if (count != outgoing[v]) {
      throw InvalidInput("vertex " + std::to_string(v) + " is non-manifold: its faces form more than one fan (" +
                         std::to_string(count) + " of " + std::to_string(outgoing[v]) + " corners reached)");
    }
  }
}

int IntrinsicTriangulation::degree(int v) const {
  return static_cast<int>(std::count(tail_.begin(), tail_.end(), v));
}

double IntrinsicTriangulation::face_area(int f) const {
  const int h = face_half_[f];
  double x = length(edge_[h]), y = length(edge_[next_[h]]), z = length(edge_[next_[next_[h]]]);
  if (x < y) std::swap(x, y);  // sort x >= y >= z
  if (y < z) std::swap(y, z);
  if (x < y) std::swap(x, y);
  const double p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
  return 0.25 * std::sqrt(std::max(0.0, p));
}

double IntrinsicTriangulation::total_area() const {
  double area = 0;
  for (int f = 0; f < n_faces(); ++f) area += face_area(f);
  return area;
}

double IntrinsicTriangulation::length(int e) const {
  const int h = edge_half_[e];
  const double s = u_[tail_[h]] + u_[head(h)];
  return s == 0.0 ? base_length_[e] : base_length_[e] * std::exp(0.5 * s);
}

void IntrinsicTriangulation::set_conformal_factors(const std::vector<double>& u) { u_ = u; }

void IntrinsicTriangulation::absorb_conformal_factors() {
  for (int e = 0; e < n_edges(); ++e) {
    base_length_[e] = length(e);
    base_lambda_[e] = log_length(e);
  }
  std::fill(u_.begin(), u_.end(), 0.0);
}

std::vector<double> IntrinsicTriangulation::edge_lengths() const {
  std::vector<double> l(n_edges());
  for (int e = 0; e < n_edges(); ++e) l[e] = length(e);
  return l;
}

double IntrinsicTriangulation::opposite_angle(int h) const {
  return triangle_angles(log_length(edge_[h]), log_length(edge_[next_[h]]), log_length(edge_[prev(h)])).angle[0];
}

std::vector<double> IntrinsicTriangulation::angle_sums() const {
  std::vector<double> sums(n_vertices(), 0.0);
  for (int f = 0; f < n_faces(); ++f) {
    const int h0 = face_half_[f], h1 = next_[h0], h2 = next_[h1];
    const TriangleAngles a = triangle_angles(log_length(edge_[h0]), log_length(edge_[h1]), log_length(edge_[h2]));
    // The angle opposite h_k sits at tail(h_{k+2}).
    sums[tail_[h2]] += a.angle[0];
    sums[tail_[h0]] += a.angle[1];
    sums[tail_[h1]] += a.angle[2];
  }
  return sums;
}

std::vector<double> IntrinsicTriangulation::curvatures() const {
  std::vector<double> k = angle_sums();
  for (int v = 0; v < n_vertices(); ++v) k[v] = (is_boundary_vertex(v) ? 1.0 : 2.0) * std::numbers::pi - k[v];
  return k;
}

int IntrinsicTriangulation::n_degenerate_faces() const {
  int n = 0;
  for (int f = 0; f < n_faces(); ++f) {
    const int h0 = face_half_[f], h1 = next_[h0], h2 = next_[h1];
    if (!triangle_angles(log_length(edge_[h0]), log_length(edge_[h1]), log_length(edge_[h2])).valid) ++n;
  }
  return n;
}

double IntrinsicTriangulation::delaunay_margin(int e) const {
  const int h = edge_half_[e], t = twin_[h];
  if (t < 0) return std::numeric_limits<double>::infinity();
  const double le = log_length(e);
  return cos_opposite(le, log_length(edge_[next_[h]]), log_length(edge_[prev(h)])) +
         cos_opposite(le, log_length(edge_[next_[t]]), log_length(edge_[prev(t)]));
}

bool IntrinsicTriangulation::is_delaunay_triangulation(double tol) const {
  for (int e = 0; e < n_edges(); ++e) {
    if (!is_delaunay(e, tol)) return false;
  }
  return true;
}

bool IntrinsicTriangulation::flip(int e, FlipKind kind) {
  const int h = edge_half_[e], t = twin_[h];
  if (t < 0 || face_[h] == face_[t]) return false;
  const int ha = next_[h], hb = next_[ha], ta = next_[t], tb = next_[ta];
  const int k = tail_[hb], l = tail_[tb];
  const int i = tail_[h], j = tail_[t];
  const int e_jk = edge_[ha], e_ki = edge_[hb], e_il = edge_[ta], e_lj = edge_[tb];
  double new_base_lambda = 0.0;
  if (kind == FlipKind::ptolemy) {
    // Ptolemy relation ℓ_kl ℓ_ij = ℓ_ik ℓ_jl + ℓ_il ℓ_jk (Penner 1987; GSC 2021, Eq. (4)),
    // in λ = 2 log ℓ. It is homogeneous in each vertex, so it holds for λ⁰ as for λ.
    new_base_lambda = 2.0 * log_sum_exp(0.5 * (base_lambda_[e_ki] + base_lambda_[e_lj]),
                                        0.5 * (base_lambda_[e_il] + base_lambda_[e_jk])) -
                      base_lambda_[e];
  } else {
    const double lij = log_length(e), ljk = log_length(e_jk), lki = log_length(e_ki);
    const double lil = log_length(e_il), llj = log_length(e_lj);
    const TriangleAngles A = triangle_angles(lij, ljk, lki);  // face i j k
    const TriangleAngles B = triangle_angles(lij, lil, llj);  // face j i l
    if (!A.valid || !B.valid) return false;
    const double a1 = A.angle[1], b1 = A.angle[2];  // at i, at j in ijk
    const double a2 = B.angle[2], b2 = B.angle[1];  // at i, at j in jil
    if (!(a1 + a2 < std::numbers::pi) || !(b1 + b2 < std::numbers::pi)) return false;
    // Unfold: i at 0, j on +x, k above, l below; ℓ_kl = |k − l| (scaled by e^{m/2}).
    const double m = std::max(lki, lil);
    const double rk = std::exp(0.5 * (lki - m)), rl = std::exp(0.5 * (lil - m));
    const double dx = rk * std::cos(a1) - rl * std::cos(a2), dy = rk * std::sin(a1) + rl * std::sin(a2);
    new_base_lambda = 2.0 * std::log(std::hypot(dx, dy)) + m - u_[k] - u_[l];
  }
  base_lambda_[e] = new_base_lambda;
  base_length_[e] = std::exp(0.5 * new_base_lambda);
  const int f0 = face_[h], f1 = face_[t];
  tail_[h] = l;
  tail_[t] = k;
  next_[h] = hb;
  next_[hb] = ta;
  next_[ta] = h;
  next_[t] = tb;
  next_[tb] = ha;
  next_[ha] = t;
  face_[ta] = f0;
  face_[ha] = f1;
  face_half_[f0] = h;
  face_half_[f1] = t;
  if (vertex_half_[i] == h) vertex_half_[i] = ta;
  if (vertex_half_[j] == t) vertex_half_[j] = ha;
  return true;
}

FlipToDelaunayStats IntrinsicTriangulation::flip_to_delaunay(FlipKind kind, double tol) {
  FlipToDelaunayStats stats;
  const int ne = n_edges();
  flip_stack_.resize(ne);
  for (int e = 0; e < ne; ++e) flip_stack_[e] = ne - 1 - e;
  in_flip_stack_.assign(ne, 1);
  const std::size_t cap = 100 * static_cast<std::size_t>(ne) + 1000;
  while (!flip_stack_.empty()) {
    const int e = flip_stack_.back();
    flip_stack_.pop_back();
    in_flip_stack_[e] = 0;
    if (delaunay_margin(e) >= -tol) continue;
    if (!flip(e, kind)) continue;
    if (++stats.flips > cap) {
      throw FlipLimitReached("flip_to_delaunay: more than " + std::to_string(cap) + " flips on " + std::to_string(ne) +
                        " edges; the flip algorithm does not terminate (a bug or non-finite lengths)");
    }
    const int h = edge_half_[e], t = twin_[h];
    for (int g : {next_[h], prev(h), next_[t], prev(t)}) {
      const int eg = edge_[g];
      if (!in_flip_stack_[eg]) {
        in_flip_stack_[eg] = 1;
        flip_stack_.push_back(eg);
      }
    }
  }
  return stats;
}

std::string IntrinsicTriangulation::check_invariants() const {
  std::ostringstream err;
  for (int h = 0; h < n_halfedges() && err.tellp() == 0; ++h) {
    if (next_[next_[next_[h]]] != h) err << "halfedge " << h << ": next cycle is not of length 3";
    if (face_[next_[h]] != face_[h]) err << "halfedge " << h << ": next is in another face";
    const int t = twin_[h];
    if (t >= 0) {
      if (twin_[t] != h) err << "halfedge " << h << ": twin(twin) != self";
      if (edge_[t] != edge_[h]) err << "halfedge " << h << ": twin has another edge";
      if (tail_[t] != head(h) || head(t) != tail_[h]) err << "halfedge " << h << ": twin endpoints do not match";
    }
    const int g = edge_half_[edge_[h]];
    if (g != h && g != t) err << "halfedge " << h << ": edge back-pointer is neither it nor its twin";
  }
  for (int f = 0; f < n_faces(); ++f) {
    if (face_[face_half_[f]] != f) err << "face " << f << ": back-pointer wrong; ";
  }
  for (int v = 0; v < n_vertices(); ++v) {
    if (tail_[vertex_half_[v]] != v) err << "vertex " << v << ": outgoing halfedge does not start there; ";
  }
  for (int e = 0; e < n_edges(); ++e) {
    if (edge_[edge_half_[e]] != e) err << "edge " << e << ": back-pointer wrong; ";
  }
  return err.str();
}

}  // namespace msp
