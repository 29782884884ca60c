#include "msp/spline/spline_step_export.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"
#include "msp/spline/bezier_conversion.h"

namespace msp {

namespace {

//! Bernstein–Vandermonde matrix V(i, k) = B^n_k(x_i) at uniform nodes x_i = i / n.
Eigen::MatrixXd bernstein_vandermonde(int n) {
  Eigen::MatrixXd v(n + 1, n + 1);
  for (int i = 0; i <= n; ++i) {
    const double x = static_cast<double>(i) / n;
    for (int k = 0; k <= n; ++k) {
      double b = 1;
      for (int m = 1; m <= k; ++m) b = b * (n - k + m) / m;  // C(n, k)
      v(i, k) = b * std::pow(x, k) * std::pow(1 - x, n - k);
    }
  }
  return v;
}
//! Two Bézier patches of equal degrees meeting along a = u 1 row / b u = 0 row (join_u) as one
//! B-spline patch with the inner knot `knot` of multiplicity degree (a C⁰ B-spline whose Bézier
//! pieces are a and b on [0, knot] and [knot, 1]: exact). The shared row is a's.
StepPatch join_u(const TensorBezierPatch& a, const TensorBezierPatch& b, double knot) {
  const int p = a.degree_u, q = a.degree_v;
  StepPatch out{p, q, {}, {0.0, knot, 1.0}, {}, {p + 1, p, p + 1}, {}};
  for (int i = 0; i <= 2 * p; ++i)
    for (int j = 0; j <= q; ++j) out.points.push_back(i <= p ? a.at(i, j) : b.at(i - p, j));
  return out;
}
StepPatch join_v(const TensorBezierPatch& a, const TensorBezierPatch& b, double knot) {
  const int p = a.degree_u, q = a.degree_v;
  StepPatch out{p, q, {}, {}, {0.0, knot, 1.0}, {}, {q + 1, q, q + 1}};
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= 2 * q; ++j) out.points.push_back(j <= q ? a.at(i, j) : b.at(i, j - q));
  return out;
}
StepPatch bezier(const TensorBezierPatch& t) { return {t.degree_u, t.degree_v, t.points}; }

//! The quadratic net of a mini-triangle (P0, P1, P2) as the net of (P2, P0, P1): Z first.
std::vector<Vec3> z_first(const std::vector<Vec3>& ord) {
  std::vector<Vec3> rot(ord.size());
  for (int i = 0; i <= 2; ++i)
    for (int j = 0; i + j <= 2; ++j) {
      const int k = 2 - i - j;
      rot[static_cast<std::size_t>(triangle_ordinate_index(2, k, i, j))] = ord[static_cast<std::size_t>(triangle_ordinate_index(2, i, j, k))];
    }
  return rot;
}

//! The hole patches as tensor patches (exact for chart_linear Hermite patches on Powell–Sabin).
void append_hole_patches(const HoleFill& fill, const SplineStepOptions& options, SplineStepPatches& out) {
  if (fill.n_patches() > 0) {
    out.hole_exact = fill.direction == HoleDirection::chart_linear && !fill.seam_space && !fill.surface;
    // A seam evaluated on a non-PS spline: approximate_subdivision pieces of the face patches'
    // degree, interpolated at the same uniform nodes along each sub-edge, so each seam row is the
    // face patch's edge curve.
    const bool one_piece = fill.seam_space != nullptr;
    const int pt = out.hole_exact ? 2 : one_piece ? options.approximate_degree_face : options.approximate_degree_t, pr = 3;
    const Eigen::MatrixXd inv_t = bernstein_vandermonde(pt).inverse(), inv_r = bernstein_vandermonde(pr).inverse();
    const double scale = std::max(out.diagonal, 1e-300);
    for (int h = 0; h < fill.n_patches(); ++h) {
      const double ts = fill.patches[static_cast<std::size_t>(h)].split_t;
      const int pieces = one_piece ? options.approximate_subdivision : 2;
      const bool join = !one_piece && options.merge_patches;
      std::vector<TensorBezierPatch> made;
      for (int piece = 0; piece < pieces; ++piece) {
        const double t0 = one_piece ? double(piece) / pieces : piece == 0 ? 0.0 : ts;
        const double t1 = one_piece ? double(piece + 1) / pieces : piece == 0 ? ts : 1.0;
        // Values at the nodes, per coordinate: X(i, j) = S(t(w_i), r_j); control = V_t⁻¹ X V_r⁻ᵀ.
        std::array<Eigen::MatrixXd, 3> x;
        for (Eigen::MatrixXd& m : x) m.resize(pt + 1, pr + 1);
        for (int i = 0; i <= pt; ++i)
          for (int j = 0; j <= pr; ++j) {
            const Vec3 s = fill.evaluate(h, t0 + (t1 - t0) * i / pt, static_cast<double>(j) / pr);
            for (int c = 0; c < 3; ++c) x[static_cast<std::size_t>(c)](i, j) = s[c];
          }
        TensorBezierPatch p;
        p.degree_u = pt;
        p.degree_v = pr;
        p.points.assign(static_cast<std::size_t>((pt + 1) * (pr + 1)), Vec3::Zero());
        for (int c = 0; c < 3; ++c) {
          const Eigen::MatrixXd cp = inv_t * x[static_cast<std::size_t>(c)] * inv_r.transpose();
          for (int i = 0; i <= pt; ++i)
            for (int j = 0; j <= pr; ++j) p.at(i, j)[c] = cp(i, j);
        }
        for (int i = 0; i <= pt; ++i) p.at(i, pr) = fill.apex;  // r = 1 is the apex, exactly
        const int ns = options.error_samples;
        for (int a = 0; a < ns; ++a)
          for (int bb = 0; bb < ns; ++bb) {
            const double u = (a + 0.37) / ns, v = (bb + 0.61) / ns;
            const double e = (p.evaluate(u, v) - fill.evaluate(h, t0 + (t1 - t0) * u, v)).norm() / scale;
            out.hole_max_error = std::max(out.hole_max_error, e);
          }
        made.push_back(p);
        if (join) continue;
        out.patches.push_back(bezier(p));
        SplineStepSource src;
        src.hole = true;
        src.hole_patch = h;
        src.piece = piece;
        src.t0 = t0;
        src.t1 = t1;
        out.source.push_back(src);
      }
      if (join) {  // both t-pieces in one patch: u = t, the inner knot at t_R
        out.patches.push_back(join_u(made[0], made[1], ts));
        SplineStepSource src;
        src.hole = true;
        src.hole_patch = h;
        out.source.push_back(src);
      }
    }
  }
}
//! The checks both conversions share, and the result they fill (its diagonal set).
SplineStepPatches start_patches(const SplineSpace& space, const std::vector<Vec3>& control, const SplineStepOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("spline_step_patches: " + why);
  if (static_cast<int>(control.size()) != space.n_control_points())
    throw InvalidInput("spline_step_patches: " + std::to_string(control.size()) + " control points for a space of " +
                       std::to_string(space.n_control_points()));
  SplineStepPatches out;
  out.diagonal = bounding_box_diagonal(control);
  return out;
}

//! The spline patches are in: the hole patches after them, the counts and the time.
void finish_patches(const HoleFill& fill, const SplineStepOptions& options, Clock::time_point start,
                    SplineStepPatches& out) {
  out.spline_patches = static_cast<int>(out.patches.size());
  append_hole_patches(fill, options, out);
  out.hole_patches = static_cast<int>(out.patches.size()) - out.spline_patches;
  out.seconds = seconds_since(start);
}

}  // namespace

bool SplineStepOptions::is_valid(std::string* why) const {
  if (approximate_degree_t < 2 || approximate_degree_t > 12) {
    if (why) *why = "approximate_degree_t must lie in 2..12, got " + std::to_string(approximate_degree_t);
    return false;
  }
  if (approximate_degree_face < 1 || approximate_degree_face > 12) {
    if (why) *why = "approximate_degree_face must lie in 1..12, got " + std::to_string(approximate_degree_face);
    return false;
  }
  if (approximate_subdivision < 1 || approximate_subdivision > 16) {
    if (why) *why = "approximate_subdivision must lie in 1..16, got " + std::to_string(approximate_subdivision);
    return false;
  }
  if (error_samples < 1 || error_samples > 100) {
    if (why) *why = "error_samples must lie in 1..100, got " + std::to_string(error_samples);
    return false;
  }
  return true;
}

std::array<Eigen::Vector3d, 3> mini_triangle_barycentrics(const PowellSabinSpace& space, int face, int mini) {
  const int i = mini / 2, n = (i + 1) % 3;
  const double s = space.split_parameter(face, i);
  const Eigen::Vector3d vi = Eigen::Vector3d::Unit(i), vn = Eigen::Vector3d::Unit(n);
  const Eigen::Vector3d r = (1 - s) * vi + s * vn, z = space.incenter(face);
  if (mini % 2 == 0) return {vi, r, z};
  return {r, vn, z};
}

Eigen::Vector3d merged_patch_barycentric(const PowellSabinSpace& space, int face, int corner, double u, double v) {
  const int n = (corner + 1) % 3;
  return (1 - u) * space.incenter(face) + u * ((1 - v) * Eigen::Vector3d::Unit(corner) + v * Eigen::Vector3d::Unit(n));
}

SplineStepPatches spline_step_patches(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                      const HoleFill& fill, const SplineStepOptions& options) {
  const auto start = Clock::now();
  SplineStepPatches out = start_patches(space, control, options);

  for (int f = 0; f < space.n_faces(); ++f) {
    if (!space.in_domain(f)) continue;
    const std::array<Vec3, 19> b = space.ordinates(control, f);
    if (options.merge_patches) {
      for (int i = 0; i < 3; ++i) {  // minis 2i, 2i+1 as one patch of (Z, V_i, V_{i+1}); u = 0 at Z
        std::array<TensorBezierPatch, 2> half;
        for (int m = 0; m < 2; ++m) {
          const std::array<int, 6> net = mini_triangle_net(2 * i + m);
          std::array<Vec3, 6> q;
          for (int k = 0; k < 6; ++k) q[static_cast<std::size_t>(k)] = b[static_cast<std::size_t>(net[static_cast<std::size_t>(k)])];
          half[static_cast<std::size_t>(m)] = triangle_to_tensor_bezier(2, z_first(quadratic_net_ordinates(q)));
        }
        out.patches.push_back(join_v(half[0], half[1], space.split_parameter(f, i)));
        SplineStepSource src;
        src.face = f;
        src.corner = i;
        out.source.push_back(src);
      }
      continue;
    }
    for (int mini = 0; mini < 6; ++mini) {
      const std::array<int, 6> net = mini_triangle_net(mini);
      std::array<Vec3, 6> q;
      for (int k = 0; k < 6; ++k)
        q[static_cast<std::size_t>(k)] = b[static_cast<std::size_t>(net[static_cast<std::size_t>(k)])];
      const TensorBezierPatch t = triangle_to_tensor_bezier(2, quadratic_net_ordinates(q));
      out.patches.push_back(bezier(t));
      SplineStepSource src;
      src.face = f;
      src.mini = mini;
      out.source.push_back(src);
    }
  }
  finish_patches(fill, options, start, out);
  return out;
}

SplineStepPatches spline_step_patches(const SplineSpace& space, const std::vector<Vec3>& control,
                                      const HoleFill& fill, const SplineStepOptions& options) {
  if (const auto* ps = dynamic_cast<const PowellSabinSpace*>(&space)) return spline_step_patches(*ps, control, fill, options);
  const auto start = Clock::now();
  SplineStepPatches out = start_patches(space, control, options);
  out.spline_exact = false;
  const double scale = std::max(out.diagonal, 1e-300);
  // Triangle Bernstein–Vandermonde matrix at the uniform nodes (i, j, k) / d, inverted once.
  const int d = options.approximate_degree_face, m = (d + 1) * (d + 2) / 2;
  std::vector<Eigen::Vector3d> nodes(static_cast<std::size_t>(m));
  for (int jk = 0; jk <= d; ++jk)
    for (int k = 0; k <= jk; ++k) {
      const int j = jk - k, i = d - jk;
      nodes[static_cast<std::size_t>(triangle_ordinate_index(d, i, j, k))] = Eigen::Vector3d(i, j, k) / d;
    }
  Eigen::MatrixXd v(m, m);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) {
      std::vector<Vec3> unit(static_cast<std::size_t>(m), Vec3::Zero());
      unit[static_cast<std::size_t>(c)] = Vec3::UnitX();
      v(r, c) = evaluate_triangle_bezier(d, unit, nodes[static_cast<std::size_t>(r)]).x();
    }
  const Eigen::MatrixXd v_inv = v.inverse();
  // Sub-triangles of the uniform split: corners in face barycentrics, up (i, j) and down ones.
  const int ks = options.approximate_subdivision;
  std::vector<std::array<Eigen::Vector3d, 3>> subs;
  auto grid = [&](int i, int j) -> Eigen::Vector3d { return Eigen::Vector3d(ks - i - j, i, j) / ks; };
  for (int i = 0; i < ks; ++i)
    for (int j = 0; i + j < ks; ++j) {
      subs.push_back({grid(i, j), grid(i + 1, j), grid(i, j + 1)});
      if (i + j + 1 < ks) subs.push_back({grid(i + 1, j), grid(i + 1, j + 1), grid(i, j + 1)});
    }
  for (int f = 0; f < space.n_faces(); ++f) {
    if (!space.in_domain(f)) continue;
    for (const std::array<Eigen::Vector3d, 3>& sub : subs) {
      auto to_face = [&](const Eigen::Vector3d& l) -> Eigen::Vector3d { return Eigen::Vector3d(l[0] * sub[0] + l[1] * sub[1] + l[2] * sub[2]); };
      Eigen::MatrixXd values(m, 3);
      for (int r = 0; r < m; ++r)
        values.row(r) = space.evaluate(control, f, to_face(nodes[static_cast<std::size_t>(r)])).position.transpose();
      const Eigen::MatrixXd ord = v_inv * values;
      std::vector<Vec3> ordinates(static_cast<std::size_t>(m));
      for (int r = 0; r < m; ++r) ordinates[static_cast<std::size_t>(r)] = ord.row(r).transpose();
      for (int a = 0; a < options.error_samples; ++a)  // offset grid of the sub-triangle
        for (int b = 0; a + b < options.error_samples; ++b) {
          const double x = (a + 0.31) / (options.error_samples + 1), y = (b + 0.29) / (options.error_samples + 1);
          const Eigen::Vector3d bary(1 - x - y, x, y);
          const double e = (evaluate_triangle_bezier(d, ordinates, bary) - space.evaluate(control, f, to_face(bary)).position).norm() / scale;
          out.spline_max_error = std::max(out.spline_max_error, e);
        }
      const TensorBezierPatch t = triangle_to_tensor_bezier(d, ordinates);
      out.patches.push_back(bezier(t));
      SplineStepSource src;
      src.face = f;
      out.source.push_back(src);
    }
  }
  finish_patches(fill, options, start, out);
  return out;
}

}  // namespace msp
