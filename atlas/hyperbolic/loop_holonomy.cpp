#include "msp/atlas/hyperbolic/loop_holonomy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/dd_development.h"
#include "msp/atlas/hyperbolic/hyperbolic_placement.h"
#include "msp/core/errors.h"

namespace msp {
namespace {

using ld = long double;
std::size_t at(int i) { return static_cast<std::size_t>(i); }

//! \throw InvalidInput unless `sides` is a closed path of sides (atlas/topology/cut_graph.h: a
//! halfedge, or ~h for boundary halfedge h run backwards) starting at `base`.
void check_loop_path(const IntrinsicTriangulation& tri, const std::vector<int>& sides, int base,
                     const std::string& where) {
  if (sides.empty()) throw InvalidInput(where + " is empty");
  for (std::size_t j = 0; j < sides.size(); ++j) {
    const int s = sides[j], h = s >= 0 ? s : ~s;
    if (h >= tri.n_halfedges() || (s < 0 && tri.twin(h) >= 0))
      throw InvalidInput(where + " side " + std::to_string(j) + " (" + std::to_string(s) +
                         ") is neither a halfedge nor a boundary halfedge run backwards");
  }
  for (std::size_t j = 0; j < sides.size(); ++j) {
    if (side_head(tri, sides[j]) != side_tail(tri, sides[(j + 1) % sides.size()]))
      throw InvalidInput(where + " is not a closed path at side " + std::to_string(j));
  }
  if (side_tail(tri, sides[0]) != base) throw InvalidInput(where + " does not start at the base vertex");
}

//! The face a loop's side s is developed through: the face on the preferred side of s (left:
//! face(s) of a halfedge; right: face(twin s)), or the one on its other side where the boundary
//! leaves no choice (a boundary edge has one face). Given as its outgoing halfedges at the
//! side's tail and head (the corners the development rotates around).
struct SideFace {
  int at_tail = -1, at_head = -1;
};
SideFace side_face(const IntrinsicTriangulation& tri, int s, LoopSide side) {
  int same = -1, opposite = -1;  // halfedge of s's face on its left (same direction) / right
  if (s >= 0) {
    same = s;
    opposite = tri.twin(s);
  } else {
    opposite = ~s;  // a boundary halfedge run backwards: its face is on the side's right
  }
  const bool use_same = side == LoopSide::left ? same >= 0 : opposite < 0;
  if (use_same) return {same, tri.next(same)};
  return {tri.next(opposite), opposite};
}

}  // namespace

Matrix2ld evaluate_holonomy_word(const std::vector<Matrix2ld>& loop, const GroupWord& word) {
  Matrix2ld m = Matrix2ld::Identity();
  for (int x : word) {
    const Matrix2ld& g = loop.at(at(std::abs(x) - 1));
    m = m * (x > 0 ? g : inverse_sl2(g));
  }
  return m;
}

long double distance_from_plus_minus_identity(const Matrix2ld& m) {
  return std::min((m - Matrix2ld::Identity()).cwiseAbs().maxCoeff(), (m + Matrix2ld::Identity()).cwiseAbs().maxCoeff());
}

LoopHolonomyDevelopment develop_loop_holonomies(const IntrinsicTriangulation& tri,
                                                const std::vector<double>& edge_lengths, const CutGraph& cut,
                                                const GroupWord& boundary_word, LoopSide side) {
  const std::string who = "develop_loop_holonomies";
  if (static_cast<int>(edge_lengths.size()) != tri.n_edges())
    throw InvalidInput(who + ": edge_lengths has " + std::to_string(edge_lengths.size()) + " entries, the triangulation " +
                       std::to_string(tri.n_edges()) + " edges");
  if (cut.loops.empty() || cut.loops[0].empty()) throw InvalidInput(who + ": the cut graph has no loops");
  const dd::Frames frames(tri, edge_lengths, who);

  LoopHolonomyDevelopment out;
  const int base = side_tail(tri, cut.loops[0][0]);
  // F₀ and its outgoing halfedge at the base vertex: the same for both sides (one frame).
  const int o0 = side_face(tri, cut.loops[0][0], LoopSide::left).at_tail;
  out.reference_face = tri.face(o0);
  // Chart to chart: A maps the frame of the current face into the reference frame (o0's edge
  // frame: the base corner at the origin, o0 along the positive real axis). Crossing h from its
  // face into face(twin h) composes the transition E_h T(ℓ_h) R(π) E_t⁻¹ built from the two
  // faces' own lengths and angles (entries ~cosh ℓ), never a position in a global disk.
  const dd::Sl2 reference = frames.edge_in_face(o0);
  std::vector<dd::Sl2> exact;  // the loops' holonomies before rounding
  for (std::size_t li = 0; li < cut.loops.size(); ++li) {
    const std::vector<int>& sides = cut.loops[li];
    const std::string where = who + ": loop " + std::to_string(li);
    check_loop_path(tri, sides, base, where);
    dd::Sl2 A = dd::inverse(reference);
    int faces = 0;
    // Cross halfedge o of the current face into face(twin o).
    auto cross = [&](int o) {
      A = A * frames.across(o);
      ++faces;
    };
    // Whether rotating around tail(o) from outgoing halfedge o to `target`, clockwise (across o
    // itself) or counterclockwise (across prev o), stays inside the surface.
    auto reaches = [&](int o, int target, bool cw) {
      for (int guard = 0; o != target; ++guard) {
        const int crossed = cw ? o : tri.prev(o);
        if (guard > tri.n_halfedges() || tri.twin(crossed) < 0) return false;
        o = cw ? tri.next(tri.twin(o)) : tri.twin(tri.prev(o));
      }
      return true;
    };
    // Rotate from o (in the current face) to target around their common tail. Any arc within a
    // vertex's star will do (the star is a disk, or a half disk at a boundary vertex, so all
    // arcs with the same ends are homotopic): the side's own direction (the left side's fans
    // run clockwise), or the other way where that meets the boundary.
    const bool clockwise = side == LoopSide::left;
    auto rotate = [&](int o, int target) {
      const bool cw = reaches(o, target, clockwise) ? clockwise : !clockwise;
      if (!reaches(o, target, cw))
        throw InvalidInput(where + ": no way round vertex " + std::to_string(tri.tail(o)) + " from halfedge " +
                           std::to_string(o) + " to halfedge " + std::to_string(target) + " inside the surface");
      while (o != target) {
        if (cw) {
          cross(o);
          o = tri.next(tri.twin(o));
        } else {
          cross(tri.prev(o));
          o = tri.twin(tri.prev(o));
        }
      }
    };
    rotate(o0, side_face(tri, sides[0], side).at_tail);
    for (std::size_t j = 0; j + 1 < sides.size(); ++j)
      rotate(side_face(tri, sides[j], side).at_head, side_face(tri, sides[j + 1], side).at_tail);
    rotate(side_face(tri, sides.back(), side).at_head, o0);
    // F₀ arrives at A·reference: the image of the reference placement, the holonomy.
    exact.push_back(dd::normalised(A * reference));
    out.loop.push_back(dd::to_matrix<ld>(exact.back()));
    out.strip_faces.push_back(faces);
  }
  if (boundary_word.empty()) {
    out.boundary_word_residual = std::numeric_limits<ld>::infinity();
  } else {  // the word in double-double, then rounded
    dd::Sl2 w;
    for (int x : boundary_word) {
      const dd::Sl2& g = exact.at(at(std::abs(x) - 1));
      w = w * (x > 0 ? g : dd::inverse(g));
    }
    const dd_real r = dd::distance_from_plus_minus_identity(w);
    out.boundary_word_residual = static_cast<ld>(r.x[0]) + static_cast<ld>(r.x[1]);
  }
  return out;
}

}  // namespace msp
