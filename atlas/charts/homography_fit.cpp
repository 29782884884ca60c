#include "msp/atlas/charts/homography_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>

#include "msp/atlas/charts/rigid_motion.h"
#include "msp/core/errors.h"

namespace msp {

namespace {

using Points = std::vector<Eigen::Vector2d>;

//! Hartley's normalisation: the similarity taking the points' centroid to the origin and their
//! mean distance from it to √2. Throws if the points all coincide.
Eigen::Matrix3d normalizing_similarity(const Points& x) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : x) c += p;
  c /= static_cast<double>(x.size());
  double mean = 0;
  for (const Eigen::Vector2d& p : x) mean += (p - c).norm();
  mean /= static_cast<double>(x.size());
  if (!(mean > 0)) throw InvalidInput("fit_homography: degenerate input (all points coincide)");
  const double s = std::sqrt(2.0) / mean;
  Eigen::Matrix3d t = Eigen::Matrix3d::Identity();
  t(0, 0) = t(1, 1) = s;
  t.topRightCorner<2, 1>() = -s * c;
  return t;
}

Points transformed(const Eigen::Matrix3d& t, const Points& x) {
  Points out;
  out.reserve(x.size());
  for (const Eigen::Vector2d& p : x) out.push_back(apply_motion(t, p));
  return out;
}

Eigen::Matrix3d as_matrix(const Eigen::Matrix<double, 9, 1>& h) {
  Eigen::Matrix3d m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return m;
}

//! Σ |H(p_i) − q_i|² (∞ if some p_i goes to infinity).
double squared_error(const Eigen::Matrix<double, 9, 1>& h, const Points& p, const Points& q) {
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double w = h(6) * p[i].x() + h(7) * p[i].y() + h(8);
    if (w == 0) return HUGE_VAL;
    const Eigen::Vector2d r((h(0) * p[i].x() + h(1) * p[i].y() + h(2)) / w - q[i].x(),
                            (h(3) * p[i].x() + h(4) * p[i].y() + h(5)) / w - q[i].y());
    sum += r.squaredNorm();
  }
  return sum;
}

void measure(const Eigen::Matrix3d& m, const Points& p, const Points& q, double& rms, double& max) {
  double sum = 0;
  max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double e = (apply_motion(m, p[i]) - q[i]).norm();
    sum += e * e;
    max = std::max(max, e);
  }
  rms = std::sqrt(sum / static_cast<double>(p.size()));
}

}  // namespace

bool HomographyFitOptions::is_valid(std::string* why) const {
  if (max_iterations < 0) {
    if (why) *why = "max_iterations must be non-negative";
    return false;
  }
  if (!(relative_tolerance >= 0) || !std::isfinite(relative_tolerance)) {
    if (why) *why = "relative_tolerance must be non-negative and finite";
    return false;
  }
  if (!(degeneracy_tolerance > 0) || !(degeneracy_tolerance < 1)) {
    if (why) *why = "degeneracy_tolerance must lie in (0, 1)";
    return false;
  }
  return true;
}

HomographyFit fit_homography(const Points& p, const Points& q, const HomographyFitOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("fit_homography: " + why);
  if (p.size() != q.size())
    throw InvalidInput("fit_homography: " + std::to_string(p.size()) + " source points but " +
                       std::to_string(q.size()) + " target points");
  if (p.size() < 4)
    throw InvalidInput("fit_homography: " + std::to_string(p.size()) + " point pairs, a homography needs at least 4");
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p[i].allFinite() || !q[i].allFinite())
      throw InvalidInput("fit_homography: point pair " + std::to_string(i) + " is not finite");
  const Eigen::Matrix3d tp = normalizing_similarity(p), tq = normalizing_similarity(q);
  const Points pn = transformed(tp, p), qn = transformed(tq, q);
  const auto n = static_cast<Eigen::Index>(p.size());

  // DLT: each pair gives two rows of A h = 0 (Hartley & Zisserman eq. 4.3).
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = pn[static_cast<std::size_t>(i)].x(), y = pn[static_cast<std::size_t>(i)].y();
    const double u = qn[static_cast<std::size_t>(i)].x(), v = qn[static_cast<std::size_t>(i)].y();
    a.row(2 * i) << -x, -y, -1, 0, 0, 0, u * x, u * y, u;
    a.row(2 * i + 1) << 0, 0, 0, -x, -y, -1, v * x, v * y, v;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();  // descending
  HomographyFit fit;
  fit.condition = sigma.size() >= 8 && sigma(7) > 0 ? sigma(0) / sigma(7) : HUGE_VAL;
  if (sigma.size() < 8 || !(sigma(7) > options.degeneracy_tolerance * sigma(0))) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "fit_homography: degenerate input (%zu points, singular value ratio %.3g below %.3g: "
                  "collinear or fewer than 4 points in general position)",
                  p.size(), sigma.size() >= 8 ? sigma(7) / sigma(0) : 0.0, options.degeneracy_tolerance);
    throw InvalidInput(buf);
  }
  Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  double cost = squared_error(h, pn, qn);
  fit.dlt_rms_error = std::sqrt(cost / static_cast<double>(n)) / tq(0, 0);

  // Levenberg–Marquardt on the geometric error in normalised coordinates (tq is a similarity,
  // so this is the error in q's units times a constant). h stays of unit norm; the damping
  // λ I also fixes the one free direction (the scale of h).
  Eigen::MatrixXd jac(2 * n, 9);
  Eigen::VectorXd res(2 * n);
  double lambda = 1e-3;
  fit.ok = cost == 0;
  while (!fit.ok && fit.iterations < options.max_iterations) {
    ++fit.iterations;
    jac.setZero();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double x = pn[static_cast<std::size_t>(i)].x(), y = pn[static_cast<std::size_t>(i)].y();
      const double u = h(0) * x + h(1) * y + h(2), v = h(3) * x + h(4) * y + h(5), w = h(6) * x + h(7) * y + h(8);
      res(2 * i) = u / w - qn[static_cast<std::size_t>(i)].x();
      res(2 * i + 1) = v / w - qn[static_cast<std::size_t>(i)].y();
      jac.row(2 * i) << x / w, y / w, 1 / w, 0, 0, 0, -u * x / (w * w), -u * y / (w * w), -u / (w * w);
      jac.row(2 * i + 1) << 0, 0, 0, x / w, y / w, 1 / w, -v * x / (w * w), -v * y / (w * w), -v / (w * w);
    }
    const Eigen::Matrix<double, 9, 9> jtj = jac.transpose() * jac;
    const Eigen::Matrix<double, 9, 1> g = jac.transpose() * res;
    bool accepted = false;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
      const Eigen::Matrix<double, 9, 9> damped =
          jtj + lambda * jtj.diagonal().maxCoeff() * Eigen::Matrix<double, 9, 9>::Identity();
      Eigen::Matrix<double, 9, 1> trial = h - damped.ldlt().solve(g);
      trial.normalize();
      const double trial_cost = squared_error(trial, pn, qn);
      if (trial_cost < cost) {
        accepted = true;
        fit.ok = cost - trial_cost <= options.relative_tolerance * cost || trial_cost == 0;
        h = trial;
        cost = trial_cost;
        lambda = std::max(lambda / 10, 1e-12);
      } else {
        lambda *= 10;
      }
    }
    if (!accepted) fit.ok = true;  // no descent left at rounding level: a minimum
  }
  fit.message = fit.ok ? "converged after " + std::to_string(fit.iterations) + " iterations"
                       : "no convergence in " + std::to_string(options.max_iterations) + " iterations";
  fit.matrix = normalize_homography(Eigen::Matrix3d(tq.inverse() * as_matrix(h) * tp));
  measure(fit.matrix, p, q, fit.rms_error, fit.max_error);
  return fit;
}

}  // namespace msp
