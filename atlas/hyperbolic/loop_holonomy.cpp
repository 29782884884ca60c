#include "msp/atlas/hyperbolic/loop_holonomy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>

#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/hyperbolic_placement.h"
#include "msp/core/errors.h"

namespace msp {
namespace {

using ld = long double;
using cld = std::complex<ld>;
std::size_t at(int i) { return static_cast<std::size_t>(i); }

//! The developing state: one face and its corners (slot k = tail of the k-th halfedge).
struct Developed {
  int face = -1;
  std::array<HyperbolicPoint, 3> corner;
};

//! The isometry taking the reference placement (corner `a` at the origin, the next corner on the
//! positive real axis) to the placement with those corners at a2, b2, as SL(2,R):
//! M = T_{a2} ∘ R_θ with θ = arg τ_{a2}(b2), i.e. SU(1,1) a = e^{iθ/2}/√s, b = a2 e^{−iθ/2}/√s,
//! s = 1 − |a2|², then Cayley (atlas/hyperbolic/hyperbolic_geometry.h, sl2r_from_su11).
Matrix2ld holonomy_from_placement(const HyperbolicPoint& a2, const HyperbolicPoint& b2) {
  const cld d = move_to_origin(a2, b2);
  const cld half = std::polar(ld(1), std::arg(d) / 2);
  const ld root = std::sqrt(a2.s());
  const cld a = half / root, b = a2.z() / half / root;
  Matrix2ld m;
  m << a.real() + b.real(), a.imag() - b.imag(), -a.imag() - b.imag(), a.real() - b.real();
  return m;
}

//! \throw InvalidInput unless `sides` is a closed path of halfedges starting at `base`.
void check_loop_path(const IntrinsicTriangulation& tri, const std::vector<int>& sides, int base,
                     const std::string& where) {
  if (sides.empty()) throw InvalidInput(where + " is empty");
  for (std::size_t j = 0; j < sides.size(); ++j) {
    const int h = sides[j];
    if (h < 0 || h >= tri.n_halfedges()) throw InvalidInput(where + " side " + std::to_string(j) + " is not a halfedge");
    if (tri.head(h) != tri.tail(sides[(j + 1) % sides.size()]))
      throw InvalidInput(where + " is not a closed path at side " + std::to_string(j));
  }
  if (tri.tail(sides[0]) != base) throw InvalidInput(where + " does not start at the base vertex");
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
  const std::vector<double> angle = hyperbolic_corner_angles(tri, edge_lengths, who);
  auto len = [&](int h) -> ld { return edge_lengths[at(tri.edge(h))]; };

  LoopHolonomyDevelopment out;
  const int o0 = cut.loops[0][0];
  out.reference_face = tri.face(o0);
  Developed start;
  start.face = out.reference_face;
  {
    const int k = tri.face_slot(o0);
    HyperbolicPoint& b = start.corner[at((k + 1) % 3)];
    b.x = std::sinh(len(o0));
    b.t = std::cosh(len(o0));
    start.corner[at((k + 2) % 3)] = place_third(angle[at(o0)], angle[at(tri.next(o0))], len(tri.prev(o0)),
                                                len(tri.next(o0)), start.corner[at(k)], b);
  }
  for (std::size_t li = 0; li < cut.loops.size(); ++li) {
    const std::vector<int>& sides = cut.loops[li];
    const std::string where = who + ": loop " + std::to_string(li);
    check_loop_path(tri, sides, tri.tail(o0), where);
    Developed s = start;
    int faces = 0;
    // Cross halfedge o of the current face (o in s.face) into face(twin o).
    auto cross = [&](int o) {
      if (tri.twin(o) < 0)
        throw InvalidInput(where + ": its " + (side == LoopSide::left ? "left" : "right") +
                           " side is cut by the boundary at halfedge " + std::to_string(o));
      const int t = tri.twin(o), kt = tri.face_slot(t), ko = tri.face_slot(o);
      Developed n;
      n.face = tri.face(t);
      n.corner[at(kt)] = s.corner[at((ko + 1) % 3)];        // tail(t) = head(o)
      n.corner[at((kt + 1) % 3)] = s.corner[at(ko)];        // head(t) = tail(o)
      n.corner[at((kt + 2) % 3)] = place_third(angle[at(t)], angle[at(tri.next(t))], len(tri.prev(t)), len(tri.next(t)),
                                               n.corner[at(kt)], n.corner[at((kt + 1) % 3)]);
      s = n;
      ++faces;
    };
    // Rotate around tail(o) from outgoing halfedge o (in the current face) to `target`: clockwise
    // (across o itself) or counterclockwise (across prev o).
    auto rotate_in = [&](int o, int target, bool clockwise) {
      for (int guard = 0; o != target; ++guard) {
        if (guard > tri.n_halfedges()) throw InvalidInput(where + ": side " + std::to_string(target) + " not around its tail");
        if (clockwise) {
          cross(o);
          o = tri.next(tri.twin(o));
        } else {
          cross(tri.prev(o));
          o = tri.twin(tri.prev(o));
        }
      }
    };
    const bool clockwise = side == LoopSide::left;  // the left side's fans run clockwise
    auto rotate = [&](int o, int target) { rotate_in(o, target, clockwise); };
    // Around the base vertex any arc within its star will do; on a boundary vertex the star is
    // a half disk, so go the way that does not meet the boundary.
    auto reaches = [&](int o, int target, bool cw) {
      for (int guard = 0; o != target; ++guard) {
        const int crossed = cw ? o : tri.prev(o);
        if (guard > tri.n_halfedges() || tri.twin(crossed) < 0) return false;
        o = cw ? tri.next(tri.twin(o)) : tri.twin(tri.prev(o));
      }
      return true;
    };
    auto rotate_at_base = [&](int o, int target) { rotate_in(o, target, reaches(o, target, clockwise) ? clockwise : !clockwise); };
    if (side == LoopSide::left) {
      rotate_at_base(o0, sides[0]);
      for (std::size_t j = 0; j + 1 < sides.size(); ++j) rotate(tri.next(sides[j]), sides[j + 1]);
      rotate_at_base(tri.next(sides.back()), o0);
    } else {  // along face(twin h_j), whose outgoing halfedge at head(h_j) is twin(h_j)
      if (tri.twin(sides[0]) < 0) throw InvalidInput(where + ": its right side is the boundary");
      rotate_at_base(o0, tri.next(tri.twin(sides[0])));
      for (std::size_t j = 0; j + 1 < sides.size(); ++j) {
        if (tri.twin(sides[j + 1]) < 0) throw InvalidInput(where + ": its right side is the boundary");
        rotate(tri.twin(sides[j]), tri.next(tri.twin(sides[j + 1])));
      }
      rotate_at_base(tri.twin(sides.back()), o0);
    }
    const int k = tri.face_slot(o0);
    out.loop.push_back(holonomy_from_placement(s.corner[at(k)], s.corner[at((k + 1) % 3)]));
    out.strip_faces.push_back(faces);
  }
  out.boundary_word_residual = boundary_word.empty() ? std::numeric_limits<ld>::infinity()
                                                     : distance_from_plus_minus_identity(
                                                           evaluate_holonomy_word(out.loop, boundary_word));
  return out;
}

}  // namespace msp
