#include "msp/atlas/charts/planar_layout.h"

#include "msp/core/stopwatch.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <utility>

#include "msp/atlas/topology/cut_disk_development.h"
#include "msp/core/errors.h"
#include "msp/core/extended_real.h"

namespace msp {
namespace {

using ::dd_real;


//! A point in the arithmetic T: long double on the double path (placements are chained, so they
//! are computed one notch wider than the double they are stored in), dd_real or Mpfr where the
//! precision policy escalates (core/precision.h).
template <class T>
struct P2T {
  T x = T(0.0), y = T(0.0);
};
template <class T>
P2T<T> operator+(const P2T<T>& a, const P2T<T>& b) { return {a.x + b.x, a.y + b.y}; }
template <class T>
P2T<T> operator-(const P2T<T>& a, const P2T<T>& b) { return {a.x - b.x, a.y - b.y}; }
template <class T>
P2T<T> operator*(const T& s, const P2T<T>& a) { return {s * a.x, s * a.y}; }
long double norm(const P2T<long double>& a) { return std::hypot(a.x, a.y); }
template <class T>
T norm(const P2T<T>& a) { return sqrt(a.x * a.x + a.y * a.y); }
template <class T>
T cross(const P2T<T>& a, const P2T<T>& b) { return a.x * b.y - a.y * b.x; }
template <class T>
Eigen::Vector2d to_vector(const P2T<T>& a) { return {xr::to_double(a.x), xr::to_double(a.y)}; }
using P2 = P2T<long double>;

//! Third vertex c of the face of h (a = tail h, b = head h, counter-clockwise a, b, c), from the
//! placed a and b and the corner angles at a and b: the mean of the placement from a (ray at
//! angle θ_a from a→b, length ℓ_ac) and from b (ray at −θ_b from b→a, length ℓ_bc). Unlike
//! intersecting two circles this has no square root of a difference, so it stays accurate for
//! needle-like faces.
P2 place_third(const IntrinsicTriangulation& tri, int h, P2 a, P2 b) {
  const long double theta_a = tri.opposite_angle(tri.next(h));
  const long double theta_b = tri.opposite_angle(tri.prev(h));
  const long double l_ac = tri.length(tri.edge(tri.prev(h)));
  const long double l_bc = tri.length(tri.edge(tri.next(h)));
  const P2 d = b - a;
  const long double len = norm(d);
  const P2 u{d.x / len, d.y / len};
  const P2 from_a = a + l_ac * P2{std::cos(theta_a) * u.x - std::sin(theta_a) * u.y,
                                  std::sin(theta_a) * u.x + std::cos(theta_a) * u.y};
  // −u rotated clockwise by θ_b.
  const P2 from_b = b + l_bc * P2{-std::cos(theta_b) * u.x - std::sin(theta_b) * u.y,
                                  std::sin(theta_b) * u.x - std::cos(theta_b) * u.y};
  return 0.5L * (from_a + from_b);
}

//! The same in an extended arithmetic, from the three lengths alone (no angle, whose double
//! rounding would cap the accuracy): c = a + x̂·u + ŷ·u⊥ along u = (b − a)/|b − a|, with
//! x̂ = (ℓ_ab² + ℓ_ac² − ℓ_bc²) / 2ℓ_ab and ŷ = 2·area / ℓ_ab, the area by Kahan's Heron formula on the sorted sides ("Miscalculating area
//! and angles of a needle-like triangle", 2014, §2), so needles keep their relative accuracy.
template <class T>
P2T<T> place_third_exact(const std::vector<double>& len, const IntrinsicTriangulation& tri, int h, const P2T<T>& a,
                         const P2T<T>& b) {
  const T l0(len[tri.edge(h)]), l1(len[tri.edge(tri.next(h))]), l2(len[tri.edge(tri.prev(h))]);  // ab, bc, ca
  T s0 = l0, s1 = l1, s2 = l2;
  if (s0 < s1) std::swap(s0, s1);
  if (s1 < s2) std::swap(s1, s2);
  if (s0 < s1) std::swap(s0, s1);
  const T q = (s0 + (s1 + s2)) * (s2 - (s0 - s1)) * (s2 + (s0 - s1)) * (s0 + (s1 - s2));
  const T cx = (l0 * l0 + (l2 - l1) * (l2 + l1)) / (T(2.0) * l0);
  const T cy = q > T(0.0) ? T(0.5) * sqrt(q) / l0 : T(0.0);
  // As place_third: the mean of the placements from a and from b, so that where |b − a| differs
  // from ℓ_ab by the closure error of the development the difference is split between the face's
  // other two edges: (a + b)/2 + (x̂ − ℓ_ab/2)·u + ŷ·u⊥, u = (b − a)/|b − a|.
  const P2T<T> d = b - a;
  const T n = norm(d);
  const P2T<T> u{d.x / n, d.y / n};
  const T sx = cx - T(0.5) * l0;
  return T(0.5) * (a + b) + P2T<T>{sx * u.x - cy * u.y, sx * u.y + cy * u.x};
}

template <class T>
P2T<T> place(const std::vector<double>& len, const IntrinsicTriangulation& tri, int h, const P2T<T>& a, const P2T<T>& b) {
  if constexpr (std::is_same_v<T, long double>)
    return place_third(tri, h, a, b);
  else
    return place_third_exact(len, tri, h, a, b);
}

struct Measure {
  double max_edge_error = 0;
  int flipped = 0;
};

//! len: per edge, tri.length(e) (cached: each call of length() is an exp).
template <class T>
Measure measure(const IntrinsicTriangulation& tri, const std::vector<double>& len, const std::vector<int>& corner_copy,
                const std::vector<P2T<T>>& x) {
  Measure m;
  for (int h = 0; h < tri.n_halfedges(); ++h) {
    // The difference in long double (positions are far larger than edges), the rest in double.
    const Eigen::Vector2d d = to_vector(x[corner_copy[tri.next(h)]] - x[corner_copy[h]]);
    const double l = std::hypot(d.x(), d.y());
    m.max_edge_error = std::max(m.max_edge_error, std::abs(l / len[tri.edge(h)] - 1.0));
  }
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h = tri.face_halfedge(f);
    const P2T<T> &a = x[corner_copy[h]], &b = x[corner_copy[tri.next(h)]], &c = x[corner_copy[tri.prev(h)]];
    if (!(cross(b - a, c - a) > T(0.0))) ++m.flipped;
  }
  return m;
}

//! Lower triangle (diagonal first in each column, rows ascending) of the weighted graph
//! Laplacian Σ_k w_k (e_i − e_j)(e_i − e_j)ᵀ over the corner edges k = (i, j) with i ≠ j, rows
//! and columns by `index` (−1: pinned, dropped). Built column by column instead of through
//! triplets (a third of the time): count, fill, then sort and merge each short column.
Eigen::SparseMatrix<double> copy_laplacian(const std::vector<int>& copy, const std::vector<double>& w,
                                           const std::vector<int>& index, int n) {
  auto other = [](std::size_t k) { return k % 3 == 2 ? k - 2 : k + 1; };  // head corner of corner k's edge
  std::vector<int> start(n + 2, 0);
  std::vector<double> diag(n, 0.0);
  for (std::size_t k = 0; k < copy.size(); ++k) {
    const int i = index[copy[k]], j = index[copy[other(k)]];
    if (copy[k] == copy[other(k)]) continue;
    if (i >= 0) diag[i] += w[k];
    if (j >= 0) diag[j] += w[k];
    if (i >= 0 && j >= 0) ++start[std::min(i, j) + 2];
  }
  for (int c = 0; c < n; ++c) start[c + 2] += start[c + 1] + 1;  // + 1: the diagonal
  std::vector<int> row(start[n + 1]);
  std::vector<double> value(start[n + 1]);
  for (int c = 0; c < n; ++c) {
    row[start[c + 1]] = c;
    value[start[c + 1]++] = diag[c];
  }
  for (std::size_t k = 0; k < copy.size(); ++k) {
    const int i = index[copy[k]], j = index[copy[other(k)]];
    if (copy[k] == copy[other(k)] || i < 0 || j < 0) continue;
    const int col = std::min(i, j);
    row[start[col + 1]] = std::max(i, j);
    value[start[col + 1]++] = -w[k];
  }
  // start[c] .. start[c + 1] is now column c; sort its off-diagonal rows, merge repeats.
  Eigen::SparseMatrix<double> L(n, n);
  L.resizeNonZeros(start[n]);
  int* outer = L.outerIndexPtr();
  int* inner = L.innerIndexPtr();
  double* val = L.valuePtr();
  int nnz = 0;
  std::vector<std::pair<int, double>> column;
  for (int c = 0; c < n; ++c) {
    outer[c] = nnz;
    inner[nnz] = c;
    val[nnz++] = value[start[c]];
    column.clear();
    for (int p = start[c] + 1; p < start[c + 1]; ++p) column.emplace_back(row[p], value[p]);
    std::sort(column.begin(), column.end());
    for (std::size_t p = 0; p < column.size(); ++p) {
      if (p > 0 && column[p].first == column[p - 1].first) {
        val[nnz - 1] += column[p].second;
      } else {
        inner[nnz] = column[p].first;
        val[nnz++] = column[p].second;
      }
    }
  }
  outer[n] = nnz;
  L.data().resize(nnz);
  return L;
}

//! 2D as-rigid-as-possible polish (Sorkine & Alexa 2007, Eqs. (3)-(9) in the plane): minimise
//! Σ_h w_h |x_head(h) − x_tail(h) − R_f(h) ê_h|² over copy positions x and per-face rotations R_f,
//! ê_h the edge vector of h in its face's own flat triangle, w_h = 1/ℓ_h² (relative residuals).
//! The copy `pinned` stays fixed (translation gauge). One sparse factorisation serves every
//! round: CHOLMOD's simplicial LDLᵀ with AMD, which needs no BLAS threads and on large meshes
//! beats both the supernodal LLᵀ and a METIS ordering (docs/benchmarks.md).
//! The global step solves for a correction δ with the residual formed from x_head − x_tail taken
//! in long double, so the solve's rounding scales with |δ|, not |x|. Everything else (frames,
//! rotations, residuals) is a quantity of the size of one edge and is computed in double, whose
//! relative 1e-16 is far below the ~1e-13 the layout reaches.
//! Each round starts by evaluating the max relative edge error of its iterate (in the pass that
//! fits the rotations); the rounds stop at the first iterate that is not better than the one
//! before, and the best iterate is returned.
struct PolishResult {
  bool ok = false;     //!< false if the factorisation or a solve failed (x is then to be discarded)
  int iterations = 0;  //!< rounds that produced the returned iterate (0: the input was best)
};

//! Per face corner k = 3f + c (c-th halfedge from face_halfedge(f)): the copy at its tail, the
//! vector ê of its halfedge in the face's own frame, and the weight 1/ℓ².
struct FaceFrames {
  std::vector<int> copy;
  std::vector<Eigen::Vector2d> frame;
  std::vector<double> w;
};

FaceFrames face_frames(const IntrinsicTriangulation& tri, const std::vector<double>& len, const std::vector<int>& corner_copy) {
  const int nf = tri.n_faces();
  const std::size_t nk = 3 * static_cast<std::size_t>(nf);
  FaceFrames F{std::vector<int>(nk), std::vector<Eigen::Vector2d>(nk), std::vector<double>(nk)};
  for (int f = 0; f < nf; ++f) {
    const std::size_t k = 3 * static_cast<std::size_t>(f);
    const int h0 = tri.face_halfedge(f), h1 = tri.next(h0), h2 = tri.next(h1);
    const double d0 = len[tri.edge(h0)], d1 = len[tri.edge(h1)], d2 = len[tri.edge(h2)];
    // a = 0, b = (ℓ0, 0), c = ((ℓ0² + ℓ2² − ℓ1²) / 2ℓ0, 2·area / ℓ0), in long double; ℓ2² − ℓ1²
    // as a product and the area by Kahan's Heron formula (sides sorted), so that needles keep
    // their relative accuracy (Kahan, "Miscalculating area and angles of a needle-like triangle").
    const long double l0 = d0, l1 = d1, l2 = d2;
    long double s0 = l0, s1 = l1, s2 = l2;  // sorted: s0 ≥ s1 ≥ s2
    if (s0 < s1) std::swap(s0, s1);
    if (s1 < s2) std::swap(s1, s2);
    if (s0 < s1) std::swap(s0, s1);
    const long double q = (s0 + (s1 + s2)) * (s2 - (s0 - s1)) * (s2 + (s0 - s1)) * (s0 + (s1 - s2));
    const long double cx = (l0 * l0 + (l2 - l1) * (l2 + l1)) / (2 * l0);
    const long double cy = q > 0 ? 0.5L * std::sqrt(q) / l0 : 0.0L;
    F.frame[k] = Eigen::Vector2d(d0, 0.0);
    F.frame[k + 1] = Eigen::Vector2d(static_cast<double>(cx - l0), static_cast<double>(cy));
    F.frame[k + 2] = Eigen::Vector2d(static_cast<double>(-cx), static_cast<double>(-cy));
    F.copy[k] = corner_copy[h0];
    F.copy[k + 1] = corner_copy[h1];
    F.copy[k + 2] = corner_copy[h2];
    F.w[k] = 1.0 / (d0 * d0);
    F.w[k + 1] = 1.0 / (d1 * d1);
    F.w[k + 2] = 1.0 / (d2 * d2);
  }
  return F;
}

//! Local step (the best rotation of each face onto its current edge vectors), the residual
//! Σ w (R ê − (x_j − x_i)) per endpoint into res, and the max relative edge error of x, in one pass.
template <class T>
double local_step(const FaceFrames& F, const std::vector<P2T<T>>& x, std::vector<Eigen::Vector2d>& res) {
  std::fill(res.begin(), res.end(), Eigen::Vector2d::Zero());
  double error = 0;
  const std::size_t nf = F.copy.size() / 3;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t k = 3 * f;
    Eigen::Vector2d d[3];
    double sc = 0, ss = 0;
    for (int c = 0; c < 3; ++c) {
      d[c] = to_vector(x[F.copy[k + (c + 1) % 3]] - x[F.copy[k + c]]);
      const Eigen::Vector2d& e = F.frame[k + c];
      sc += F.w[k + c] * (e.x() * d[c].x() + e.y() * d[c].y());
      ss += F.w[k + c] * (e.x() * d[c].y() - e.y() * d[c].x());
      error = std::max(error, std::abs(d[c].norm() * std::sqrt(F.w[k + c]) - 1.0));
    }
    const double r = std::hypot(sc, ss);
    const double co = r > 0 ? sc / r : 1.0, si = r > 0 ? ss / r : 0.0;
    for (int c = 0; c < 3; ++c) {
      const int ci = F.copy[k + c], cj = F.copy[k + (c + 1) % 3];
      if (ci == cj) continue;
      const Eigen::Vector2d& e = F.frame[k + c];
      const Eigen::Vector2d rr =
          F.w[k + c] * (Eigen::Vector2d(co * e.x() - si * e.y(), si * e.x() + co * e.y()) - d[c]);
      res[cj] += rr;
      res[ci] -= rr;
    }
  }
  return error;
}

template <class T>
PolishResult polish(const IntrinsicTriangulation& tri, const std::vector<double>& len,
                    const std::vector<int>& corner_copy, int n_copies, int pinned, int max_iterations,
                    std::vector<P2T<T>>& x) {
  PolishResult result;
  const FaceFrames F = face_frames(tri, len, corner_copy);
  // Unknown index per copy (−1 for the pinned one).
  std::vector<int> index(n_copies, -1);
  int n = 0;
  for (int c = 0; c < n_copies; ++c)
    if (c != pinned) index[c] = n++;
  if (n == 0) {
    result.ok = true;
    return result;
  }
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> chol;
  chol.cholmod().print = 0;
  chol.cholmod().nmethods = 1;  // AMD only: the default may also try METIS, several times slower here
  chol.cholmod().method[0].ordering = CHOLMOD_AMD;
  chol.compute(copy_laplacian(F.copy, F.w, index, n));
  if (chol.info() != Eigen::Success) return result;

  std::vector<P2T<T>> best = x;
  double best_error = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd g(n, 2);
  std::vector<Eigen::Vector2d> res(n_copies);
  for (int it = 0;; ++it) {
    const double error = local_step(F, x, res);
    if (!(error < best_error)) break;  // the last round made it worse: keep the one before
    best_error = error;
    best = x;
    result.iterations = it;
    if (it == max_iterations) break;
    for (int c = 0; c < n_copies; ++c)
      if (index[c] >= 0) g.row(index[c]) = res[c].transpose();
    const Eigen::MatrixXd delta = chol.solve(g);
    if (chol.info() != Eigen::Success) return result;
    for (int c = 0; c < n_copies; ++c)
      if (index[c] >= 0) x[c] = x[c] + P2T<T>{T(delta(index[c], 0)), T(delta(index[c], 1))};
  }
  x.swap(best);
  result.ok = true;
  return result;
}

//! Places the root face, then every face of order from its placed neighbour; fills x (per copy),
//! R.parent_halfedge and R.face_order. Returns the largest distance between a closing corner's
//! placement and the copy already there.
template <class T>
double glue_faces(const IntrinsicTriangulation& tri, const std::vector<double>& len, const std::vector<GluingStep>& order,
                  PlanarLayout& R, std::vector<P2T<T>>& x) {
  const int nf = tri.n_faces();
  std::vector<char> placed_copy(x.size(), 0);
  R.parent_halfedge.assign(nf, -1);
  R.face_order.reserve(nf);
  double max_mismatch = 0;
  {
    const int h = tri.face_halfedge(R.root_face);
    const P2T<T> a{T(0.0), T(0.0)}, b{T(len[tri.edge(h)]), T(0.0)};
    x[R.corner_copy[h]] = a;
    x[R.corner_copy[tri.next(h)]] = b;
    x[R.corner_copy[tri.prev(h)]] = place(len, tri, h, a, b);
    for (int k = 0, g = h; k < 3; ++k, g = tri.next(g)) placed_copy[R.corner_copy[g]] = 1;
    R.face_order.push_back(R.root_face);
  }
  for (std::size_t i = 1; i < order.size(); ++i) {
    const int f = order[i].face, h = order[i].halfedge;
    // tail(h), head(h) are the copies of the placed neighbour's side of the edge.
    const int ca = R.corner_copy[h], cb = R.corner_copy[tri.next(h)], cc = R.corner_copy[tri.prev(h)];
    const P2T<T> c = place(len, tri, h, x[ca], x[cb]);
    if (placed_copy[cc]) {
      max_mismatch = std::max(max_mismatch, to_vector(c - x[cc]).norm());
    } else {
      x[cc] = c;
      placed_copy[cc] = 1;
    }
    R.parent_halfedge[f] = h;
    R.face_order.push_back(f);
  }
  return max_mismatch;
}

//! R.ok and R.message from the measured errors.
void export_message(const PlanarLayoutOptions& options, PlanarLayout& R) {
  R.ok = R.flipped_triangles == 0 && R.max_relative_edge_error <= options.edge_tolerance;
  R.message.clear();
  if (!R.ok) {
    R.message = std::to_string(R.flipped_triangles) + " flipped triangles, max relative edge error " +
                format_g(R.max_relative_edge_error) + " (tolerance " + format_g(options.edge_tolerance) + ", " +
                to_string(R.precision) + ")";
  }
  if (!R.is_disk) {
    R.message += (R.message.empty() ? "" : "; ") +
                 std::string("the sliced surface is not a disk (Euler characteristic ") +
                 std::to_string(R.euler_characteristic) + ")";
  }
}

//! The measured layout in R (errors, uv per copy and corner, diameter, ok and message); on an
//! extended arithmetic also the low parts (copy_uv_lo, corner_uv_lo).
template <class T>
void export_layout(const IntrinsicTriangulation& tri, const std::vector<P2T<T>>& x, const Measure& m, double max_mismatch,
                   const PlanarLayoutOptions& options, PlanarLayout& R) {
  const int n_copies = static_cast<int>(x.size()), nh = tri.n_halfedges();
  constexpr bool extended = !std::is_same_v<T, long double>;
  R.max_relative_edge_error = m.max_edge_error;
  R.flipped_triangles = m.flipped;
  R.copy_uv.resize(n_copies);
  R.copy_uv_lo.assign(extended ? n_copies : 0, Eigen::Vector2d::Zero());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int c = 0; c < n_copies; ++c) {
    if constexpr (extended) {
      const auto [xh, xl] = xr::split(x[c].x);
      const auto [yh, yl] = xr::split(x[c].y);
      R.copy_uv[c] = Eigen::Vector2d(xh, yh);
      R.copy_uv_lo[c] = Eigen::Vector2d(xl, yl);
    } else {
      R.copy_uv[c] = to_vector(x[c]);
    }
    lo = lo.cwiseMin(R.copy_uv[c]);
    hi = hi.cwiseMax(R.copy_uv[c]);
  }
  R.diameter = (hi - lo).norm();
  R.max_corner_mismatch = R.diameter > 0 ? max_mismatch / R.diameter : 0.0;
  R.corner_uv.resize(nh);
  for (int h = 0; h < nh; ++h) R.corner_uv[h] = R.copy_uv[R.corner_copy[h]];
  R.corner_uv_lo.clear();
  if (extended) {
    R.corner_uv_lo.resize(nh);
    for (int h = 0; h < nh; ++h) R.corner_uv_lo[h] = R.copy_uv_lo[R.corner_copy[h]];
  }
  export_message(options, R);
}

//! Glue, polish and export in the arithmetic T (the gluing order and slices are in R already).
template <class T>
void develop(const IntrinsicTriangulation& tri, const std::vector<double>& len, const std::vector<GluingStep>& order,
             const PlanarLayoutOptions& options, PlanarLayout& R) {
  const int n_copies = static_cast<int>(R.copy_vertex.size());
  auto t = Clock::now();
  std::vector<P2T<T>> x(n_copies);
  R.face_order.clear();
  const double max_mismatch = glue_faces(tri, len, order, R, x);
  R.timings.glue += seconds_since(t);

  t = Clock::now();
  Measure m = measure(tri, len, R.corner_copy, x);
  R.glue_max_relative_edge_error = m.max_edge_error;
  R.polish_run = R.polish_accepted = false;
  R.polish_iterations = 0;
  // With no closure event (the non-cut dual graph is a tree) every face was placed from its own
  // lengths and the gluing is exact up to rounding: nothing to spread.
  if (options.polish && options.polish_iterations > 0 && max_mismatch > 0) {
    std::vector<P2T<T>> y = x;
    // In extended precision the rounds may go on 4× longer (they still stop at the first one
    // that does not improve): there the polish, not the arithmetic, sets the edge error.
    const int rounds = std::is_same_v<T, long double> ? options.polish_iterations : 4 * options.polish_iterations;
    const PolishResult p =
        polish(tri, len, R.corner_copy, n_copies, R.corner_copy[tri.face_halfedge(R.root_face)], rounds, y);
    R.polish_run = p.ok;
    R.polish_iterations = p.iterations;
    if (R.polish_run) {
      const Measure mp = measure(tri, len, R.corner_copy, y);
      if (mp.flipped <= m.flipped && mp.max_edge_error < m.max_edge_error) {
        x.swap(y);
        m = mp;
        R.polish_accepted = true;
      }
    }
  }
  R.timings.polish += seconds_since(t);

  t = Clock::now();
  export_layout(tri, x, m, max_mismatch, options, R);
  R.timings.measure += seconds_since(t);
}

//! Layout diameter over its smallest edge: the dynamic range the positions must resolve.
double layout_dynamic_range(const PlanarLayout& R, const std::vector<double>& len) {
  double smallest = std::numeric_limits<double>::infinity();
  for (double l : len)
    if (l > 0) smallest = std::min(smallest, l);
  return std::isfinite(smallest) ? R.diameter / smallest : 1.0;
}

}  // namespace

bool PlanarLayoutOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (root_face < -1) return fail("root_face must be -1 or a face index");
  if (polish_iterations < 0) return fail("polish_iterations must be >= 0");
  if (!(edge_tolerance >= 0.0) || !std::isfinite(edge_tolerance)) return fail("edge_tolerance must be >= 0 and finite");
  std::string policy_why;
  if (!precision.is_valid(&policy_why)) return fail("precision: " + policy_why);
  return true;
}

PlanarLayout layout_cut_disk(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge,
                             const PlanarLayoutOptions& options) {
  const auto t_total = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("layout_cut_disk: invalid options: " + why);
  if (static_cast<int>(is_cut_edge.size()) != tri.n_edges())
    throw InvalidInput("layout_cut_disk: is_cut_edge has " + std::to_string(is_cut_edge.size()) +
                       " entries, the triangulation has " + std::to_string(tri.n_edges()) + " edges");
  if (tri.n_faces() == 0) throw InvalidInput("layout_cut_disk: the triangulation has no faces");
  if (options.root_face >= tri.n_faces())
    throw InvalidInput("layout_cut_disk: root_face " + std::to_string(options.root_face) + " is not a face (" +
                       std::to_string(tri.n_faces()) + " faces)");

  PlanarLayout R;

  // ---- slice: corners glued across non-cut edges are one vertex copy ----
  auto t = Clock::now();
  CutDiskSlices slices = slice_cut_surface(tri, is_cut_edge);
  R.corner_copy = std::move(slices.corner_copy);
  R.copy_vertex = std::move(slices.copy_vertex);
  R.euler_characteristic = slices.euler_characteristic;
  R.timings.slice = seconds_since(t);

  // ---- order: the root is the face farthest from the cut; Dijkstra front keyed by lever arm ----
  t = Clock::now();
  std::vector<double> len(tri.n_edges());
  for (int e = 0; e < tri.n_edges(); ++e) len[e] = tri.length(e);
  R.root_face = options.root_face >= 0 ? options.root_face : face_farthest_from_cut(tri, is_cut_edge);
  const std::vector<GluingStep> order = gluing_order(tri, is_cut_edge, len, R.root_face, "layout_cut_disk");
  R.timings.order = seconds_since(t);

  // ---- glue, polish, measure: in double (long double placements) unless the policy escalates ----
  R.is_disk = R.euler_characteristic == 1;
  const PrecisionPolicy& policy = options.precision;
  // The estimate: positions of size D carry an absolute error ~ c·u·D, which relative to the
  // smallest edge ℓ is c·u·D/ℓ (core/precision.h), and a map fitted on the few faces of a small
  // overlap inherits it. Measured on the corpus and the voxel plates in double, the worst
  // orthogonality residual was 0.85·u·D/ℓ (3holes: 6.6e-11 at D/ℓ = 7.1e5), so c = 1, against
  // half the tolerance (the margin). D is known after a double development, which is the result
  // wherever double suffices: a mesh that verifies in double is not developed twice.
  auto choose = [&] {
    R.dynamic_range = layout_dynamic_range(R, len);
    return choose_precision(R.dynamic_range, 0.5 * options.edge_tolerance, 1.0, "layout diameter / smallest edge",
                            policy);
  };
  const bool forced_bits = !policy.automatic && (policy.forced == Precision::double_double ||
                                                 (policy.forced == Precision::mpfr && policy.mpfr_bits > 0));
  if (!forced_bits) {
    develop<long double>(tri, len, order, options, R);
    R.precision = choose();
  } else {
    R.precision.precision = policy.forced;
    R.precision.bits = policy.forced == Precision::mpfr ? policy.mpfr_bits : 106;
  }
  if (R.precision.precision == Precision::double_double) {
    develop<dd_real>(tri, len, order, options, R);
  } else if (R.precision.precision == Precision::mpfr) {
    const xr::MpfrBits bits(R.precision.bits);
    develop<xr::Mpfr>(tri, len, order, options, R);
  }
  if (forced_bits) {
    R.precision = choose();  // the same forced choice, with the estimate of the layout it made
    if (!R.ok) export_message(options, R);
  }
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
