#include "msp/spline/triangle_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

//! A face is "thin" when |ab × ac| ≤ this times its longest squared edge (twice its area over the
//! square of its longest edge; an equilateral face has 0.87). Ericson's region test computes
//! barycentrics as differences of products of dot products, whose rounding error grows like
//! eps·L⁴/|ab × ac|², so on thin faces the closest point on the sides is also computed and the
//! nearer candidate kept. On a face that is not thin the region test is accurate to ~1e-8
//! relative in its barycentrics.
constexpr double thin_face = 1e-4;

//! Closest point to q on segment [a, b]; t ∈ [0, 1] is the parameter from a (0 for a == b).
double closest_on_segment(const Vec3& q, const Vec3& a, const Vec3& b, Vec3& point) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (q - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  point = a + t * ab;
  return t;
}

//! Closest point on the three sides of (a, b, c): what a zero-area face is.
ClosestPoint closest_on_sides(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const std::array<const Vec3*, 3> v{&a, &b, &c};
  ClosestPoint best;
  for (int k = 0; k < 3; ++k) {
    Vec3 p;
    const double t = closest_on_segment(q, *v[k], *v[(k + 1) % 3], p);
    const double d = (q - p).squaredNorm();
    if (d < best.distance) {  // distance holds the squared distance until the end
      best.distance = d;
      best.point = p;
      best.barycentric.setZero();
      best.barycentric[k] = 1.0 - t;
      best.barycentric[(k + 1) % 3] += t;
    }
  }
  return best;
}

//! Ericson, Real-Time Collision Detection (2005), §5.1.5, ClosestPtPointTriangle: find the Voronoi
//! region of q (three vertex, three edge regions, the interior) from the signs of dot products and
//! of the barycentric numerators va, vb, vc. Returns false if the interior denominator is not
//! positive (only possible for a (nearly) zero-area face). Fills point, barycentric and the
//! squared distance.
bool ericson(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, ClosestPoint& out) {
  const Vec3 ab = b - a, ac = c - a, ap = q - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  auto set = [&](double u, double v, double w) {
    out.barycentric = Eigen::Vector3d(u, v, w);
    out.point = u * a + v * b + w * c;
    out.distance = (q - out.point).squaredNorm();
    return true;
  };
  if (d1 <= 0 && d2 <= 0) return set(1, 0, 0);  // vertex region a
  const Vec3 bp = q - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return set(0, 1, 0);  // vertex region b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {  // edge region ab
    const double v = d1 / (d1 - d3);
    return set(1 - v, v, 0);
  }
  const Vec3 cp = q - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return set(0, 0, 1);  // vertex region c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {  // edge region ac
    const double w = d2 / (d2 - d6);
    return set(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {  // edge region bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return set(0, 1 - w, w);
  }
  const double sum = va + vb + vc;  // interior: = |ab × ac|² up to rounding
  if (!(sum > 0)) return false;
  const double v = vb / sum, w = vc / sum;
  if (!(v >= 0 && w >= 0 && v + w <= 1)) return false;  // rounding on a thin face
  return set(1 - v - w, v, w);
}

//! kind: 0 ordinary, 1 thin (both candidates), 2 zero area (sides only).
char face_kind(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double n = (b - a).cross(c - a).norm();
  if (!(n > 0) || !(l2 > 0)) return 2;
  return n <= thin_face * l2 ? 1 : 0;
}

//! Squared distance; the caller takes the square root of the winner only.
ClosestPoint closest_squared(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, char kind) {
  ClosestPoint r;
  if (kind == 0 && ericson(q, a, b, c, r)) return r;
  ClosestPoint sides = closest_on_sides(q, a, b, c);
  if (kind == 2) return sides;
  ClosestPoint e;
  if (ericson(q, a, b, c, e) && e.distance < sides.distance) return e;
  return sides;
}

double box_distance2(const double* lo, const double* hi, const Vec3& q) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({lo[k] - q[k], 0.0, q[k] - hi[k]});
    d2 += d * d;
  }
  return d2;
}

}  // namespace

ClosestPoint closest_point_on_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  ClosestPoint r = closest_squared(q, a, b, c, face_kind(a, b, c));
  r.face = 0;
  r.distance = std::sqrt(r.distance);
  return r;
}

bool TriangleBvhOptions::is_valid(std::string* why) const {
  if (leaf_size >= 1) return true;
  if (why) *why = "TriangleBvhOptions::leaf_size must be at least 1 (got " + std::to_string(leaf_size) + ")";
  return false;
}

TriangleBvh::TriangleBvh(const TriangleMesh& mesh, const TriangleBvhOptions& options) : options_(options) {
  const auto start = Clock::now();
  if (std::string why; !options.is_valid(&why)) throw InvalidInput(why);
  const int n = static_cast<int>(mesh.n_faces());
  const long nv = static_cast<long>(mesh.n_vertices());
  std::vector<Vec3> centroid(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f) {
    const Triangle& t = mesh.triangles[static_cast<std::size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv)
        throw InvalidInput("TriangleBvh: face " + std::to_string(f) + " has vertex index " + std::to_string(t[k]) +
                           " out of range [0, " + std::to_string(nv) + ")");
      if (!mesh.points[static_cast<std::size_t>(t[k])].allFinite())
        throw InvalidInput("TriangleBvh: face " + std::to_string(f) + " uses vertex " + std::to_string(t[k]) +
                           " with a non-finite coordinate");
    }
    centroid[static_cast<std::size_t>(f)] =
        (mesh.points[static_cast<std::size_t>(t[0])] + mesh.points[static_cast<std::size_t>(t[1])] +
         mesh.points[static_cast<std::size_t>(t[2])]) /
        3.0;
  }
  face_.resize(static_cast<std::size_t>(n));
  std::iota(face_.begin(), face_.end(), 0);
  if (n > 0) {
    nodes_.reserve(2 * static_cast<std::size_t>(n));
    nodes_.push_back({});
    build(0, 0, n, 1, centroid);
  }
  if (stats_.depth > max_depth)  // cannot happen with median splits below 2^60 faces
    throw SolverError("TriangleBvh: tree depth " + std::to_string(stats_.depth) + " exceeds " +
                      std::to_string(max_depth));
  corner_.resize(3 * static_cast<std::size_t>(n));
  kind_.resize(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s) {
    const Triangle& t = mesh.triangles[static_cast<std::size_t>(face_[static_cast<std::size_t>(s)])];
    for (int k = 0; k < 3; ++k)
      corner_[3 * static_cast<std::size_t>(s) + static_cast<std::size_t>(k)] =
          mesh.points[static_cast<std::size_t>(t[k])];
    const Vec3* c = &corner_[3 * static_cast<std::size_t>(s)];
    const char kind = face_kind(c[0], c[1], c[2]);
    kind_[static_cast<std::size_t>(s)] = kind;
    stats_.degenerate_faces += kind == 2;
    stats_.thin_faces += kind == 1;
  }
  // Boxes bottom-up: children have larger indices than their parent.
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& nd = nodes_[i];
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    if (nd.count > 0) {
      for (std::size_t k = 3 * static_cast<std::size_t>(nd.first);
           k < 3 * static_cast<std::size_t>(nd.first + nd.count); ++k) {
        lo = lo.cwiseMin(corner_[k]);
        hi = hi.cwiseMax(corner_[k]);
      }
    } else {
      for (const Node* c :
           {&nodes_[static_cast<std::size_t>(nd.first)], &nodes_[static_cast<std::size_t>(nd.first) + 1]})
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], c->lo[k]);
          hi[k] = std::max(hi[k], c->hi[k]);
        }
    }
    for (int k = 0; k < 3; ++k) {
      nd.lo[k] = lo[k];
      nd.hi[k] = hi[k];
    }
  }
  stats_.nodes = static_cast<int>(nodes_.size());
  stats_.build_seconds = seconds_since(start);
}

//! Splits slots [begin, end) below `node` (boxes are filled in later, bottom-up).
void TriangleBvh::build(int node, int begin, int end, int depth, const std::vector<Vec3>& centroid) {
  stats_.depth = std::max(stats_.depth, depth);
  if (end - begin <= options_.leaf_size) {
    nodes_[static_cast<std::size_t>(node)].first = begin;
    nodes_[static_cast<std::size_t>(node)].count = end - begin;
    ++stats_.leaves;
    return;
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int s = begin; s < end; ++s) {
    const Vec3& c = centroid[static_cast<std::size_t>(face_[static_cast<std::size_t>(s)])];
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(face_.begin() + begin, face_.begin() + mid, face_.begin() + end, [&](int f, int g) {
    return centroid[static_cast<std::size_t>(f)][axis] < centroid[static_cast<std::size_t>(g)][axis];
  });
  const int left = static_cast<int>(nodes_.size());
  nodes_[static_cast<std::size_t>(node)].first = left;
  nodes_[static_cast<std::size_t>(node)].count = 0;
  nodes_.push_back({});
  nodes_.push_back({});
  build(left, begin, mid, depth + 1, centroid);
  build(left + 1, mid, end, depth + 1, centroid);
}

ClosestPoint TriangleBvh::closest_point_within(const Vec3& q, double max_distance, FaceFilter filter) const {
  ClosestPoint best;
  if (nodes_.empty() || !(max_distance >= 0) || !q.allFinite()) return best;
  // Squared distances throughout; a face within max_distance is accepted, then only nearer ones.
  double best2 = max_distance * max_distance;  // +inf stays +inf
  struct Entry {
    int node;
    double d2;
  };
  // Children are pushed farther first, so the stack holds at most one entry per level plus one.
  std::array<Entry, 2 * max_depth + 2> stack;
  int top = 0;
  stack[top++] = {0, box_distance2(nodes_[0].lo, nodes_[0].hi, q)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > best2) continue;
    const Node& nd = nodes_[static_cast<std::size_t>(e.node)];
    if (nd.count > 0) {
      for (int s = nd.first; s < nd.first + nd.count; ++s) {
        const int f = face_[static_cast<std::size_t>(s)];
        if (!filter(f)) continue;
        const Vec3* c = &corner_[3 * static_cast<std::size_t>(s)];
        ClosestPoint r = closest_squared(q, c[0], c[1], c[2], kind_[static_cast<std::size_t>(s)]);
        if (r.distance < best2 || (best.face < 0 && r.distance <= best2)) {
          best = r;
          best.face = f;
          best2 = r.distance;
        }
      }
      continue;
    }
    const Node& l = nodes_[static_cast<std::size_t>(nd.first)];
    const Node& r = nodes_[static_cast<std::size_t>(nd.first) + 1];
    const double dl = box_distance2(l.lo, l.hi, q), dr = box_distance2(r.lo, r.hi, q);
    if (dl <= dr) {
      if (dr <= best2) stack[top++] = {nd.first + 1, dr};
      if (dl <= best2) stack[top++] = {nd.first, dl};
    } else {
      if (dl <= best2) stack[top++] = {nd.first, dl};
      if (dr <= best2) stack[top++] = {nd.first + 1, dr};
    }
  }
  if (best.face >= 0) best.distance = std::sqrt(best.distance);
  return best;
}

}  // namespace msp
