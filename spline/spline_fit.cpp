#include "spline/spline_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <map>

#include "io/errors.h"
#include "io/stopwatch.h"

namespace msp {
namespace {

//! A residual block r = A x − b over distinct vertex blocks of nine parameters each (a face whose
//! vertices repeat, after intrinsic flips, has its columns summed into one block).
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(Eigen::MatrixXd a, Eigen::VectorXd b, int blocks) : a_(std::move(a)), b_(std::move(b)) {
    set_num_residuals(static_cast<int>(b_.size()));
    for (int k = 0; k < blocks; ++k) mutable_parameter_block_sizes()->push_back(9);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int blocks = static_cast<int>(parameter_block_sizes().size());
    Eigen::VectorXd x(9 * blocks);
    for (int k = 0; k < blocks; ++k)
      for (int i = 0; i < 9; ++i) x[9 * k + i] = parameters[k][i];
    Eigen::Map<Eigen::VectorXd>(residuals, b_.size()) = a_ * x - b_;
    if (jacobians)
      for (int k = 0; k < blocks; ++k)
        if (jacobians[k])
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>>(jacobians[k], b_.size(), 9) =
              a_.middleCols(9 * k, 9);
    return true;
  }

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd b_;
};

//! The distinct vertex slots of a face's nine controls and, per control m, (block, j).
struct FaceBlocks {
  std::vector<int> slots;
  std::array<int, 9> block{}, component{};
};
FaceBlocks face_blocks(const PowellSabinSpace& space, int face) {
  FaceBlocks fb;
  const std::array<int, 9> c = space.face_controls(face);
  for (int m = 0; m < 9; ++m) {
    const int slot = c[m] / 3;
    auto it = std::find(fb.slots.begin(), fb.slots.end(), slot);
    if (it == fb.slots.end()) it = fb.slots.insert(fb.slots.end(), slot);
    fb.block[m] = static_cast<int>(it - fb.slots.begin());
    fb.component[m] = c[m] % 3;
  }
  return fb;
}

//! Row r of A for coordinate xyz of control combination w (nine weights) into A's columns.
void add_combination(Eigen::MatrixXd& a, int row, const FaceBlocks& fb, const double* w, const Vec3& direction) {
  for (int m = 0; m < 9; ++m)
    for (int xyz = 0; xyz < 3; ++xyz) a(row, 9 * fb.block[m] + 3 * fb.component[m] + xyz) += w[m] * direction[xyz];
}

}  // namespace

bool SplineFitOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(fairing >= 0) || !std::isfinite(fairing)) return fail("fairing must be >= 0 and finite");
  if (!(tangent_weight > 0 && tangent_weight <= 1)) return fail("tangent_weight must be in (0, 1]");
  if (rounds < 1 || rounds > 100) return fail("rounds must be in [1, 100]");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

ThinPlateRows thin_plate_rows(const PowellSabinSpace& space, int face, int mini) {
  const std::array<Eigen::Vector2d, 3> x = space.mini_triangle_uv(face, mini);
  const Eigen::Matrix<double, 3, 2> g = barycentric_gradients(x);
  const std::array<int, 6> net = mini_triangle_net(mini);
  const FaceBezierMap& map = space.cached_bezier_map(face);
  // f = Σ_ab M_ab λ_a λ_b with M_aa = b_a, M_ab = M_ba = b_ab: Hessian 2 Gᵀ M G.
  ThinPlateRows r;
  const std::array<std::array<int, 2>, 6> pair{{{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {2, 0}}};
  for (int n = 0; n < 6; ++n) {
    const int a = pair[n][0], b = pair[n][1];
    const double k = a == b ? 2.0 : 4.0;  // M_ab and M_ba for a midpoint
    const double uu = k * g(a, 0) * g(b, 0);
    const double vv = k * g(a, 1) * g(b, 1);
    const double uv = a == b ? 2.0 * g(a, 0) * g(a, 1) : 2.0 * (g(a, 0) * g(b, 1) + g(b, 0) * g(a, 1));
    r.coeff.row(0) += uu * map.matrix.row(net[n]);
    r.coeff.row(1) += uv * map.matrix.row(net[n]);
    r.coeff.row(2) += vv * map.matrix.row(net[n]);
  }
  r.area = 0.5 * std::abs((x[1] - x[0]).x() * (x[2] - x[0]).y() - (x[1] - x[0]).y() * (x[2] - x[0]).x());
  return r;
}

std::vector<double> face_areas_3d(const IntrinsicTriangulation& tri, const std::vector<Vec3>& points) {
  std::vector<double> area(static_cast<std::size_t>(tri.n_faces()), 0.0);
  for (int f = 0; f < tri.n_faces(); ++f) {
    const std::array<int, 3> hs = tri.face_halfedges(f);
    const Vec3& a = points[static_cast<std::size_t>(tri.tail(hs[0]))];
    const Vec3& b = points[static_cast<std::size_t>(tri.tail(hs[1]))];
    const Vec3& c = points[static_cast<std::size_t>(tri.tail(hs[2]))];
    area[static_cast<std::size_t>(f)] = 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

std::vector<Vec3> tangent_plane_controls(const PowellSabinSpace& space, const std::vector<Vec3>& points) {
  const IntrinsicTriangulation& tri = space.triangulation();
  std::vector<Vec3> control(static_cast<std::size_t>(space.n_control_points()), Vec3::Zero());
  std::vector<std::vector<int>> out(static_cast<std::size_t>(tri.n_vertices()));
  for (int h = 0; h < tri.n_halfedges(); ++h) out[static_cast<std::size_t>(tri.tail(h))].push_back(h);
  for (int i = 0; i < space.n_domain_vertices(); ++i) {
    const int v = space.domain_vertex(i);
    const Vec3& pv = points[static_cast<std::size_t>(v)];
    // Least squares J: (uv_w − uv_v) ↦ (p_w − p_v) over the star's corners.
    Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
    Eigen::Matrix<double, 2, 3> atb = Eigen::Matrix<double, 2, 3>::Zero();
    const Eigen::Vector2d uv_v = Eigen::Vector2d::Zero();  // v is the origin of its star frame
    for (int h : out[static_cast<std::size_t>(v)]) {
      const int f = tri.face(h);
      if (!space.in_domain(f)) continue;
      const std::array<int, 3> hs = tri.face_halfedges(f);
      const int c = static_cast<int>(std::find(hs.begin(), hs.end(), h) - hs.begin());
      const std::array<Eigen::Vector2d, 3> uv = space.star_corner_uv(h);
      for (int k = 1; k < 3; ++k) {
        const Eigen::Vector2d du = uv[(c + k) % 3] - uv[c];
        const Vec3 dp = points[static_cast<std::size_t>(tri.tail(hs[(c + k) % 3]))] - pv;
        ata += du * du.transpose();
        atb += du * dp.transpose();
      }
    }
    const Eigen::Matrix<double, 2, 3> jt = ata.ldlt().solve(atb);  // Jᵀ
    for (int j = 0; j < 3; ++j)
      control[static_cast<std::size_t>(space.control_index(v, j))] =
          pv + jt.transpose() * (space.star_ps_triangle(v)[j] - uv_v);
  }
  return control;
}

SplineFitResult fit_spline(const PowellSabinSpace& space, const std::vector<Vec3>& initial_control,
                           std::vector<SplineSample> samples, const std::vector<double>& face_area_3d, double diag,
                           const SplineFitOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("fit_spline: " + why);
  if (static_cast<int>(initial_control.size()) != space.n_control_points())
    throw InvalidInput("fit_spline: " + std::to_string(initial_control.size()) + " initial control points, the space has " +
                       std::to_string(space.n_control_points()));
  if (static_cast<int>(face_area_3d.size()) != space.n_faces())
    throw InvalidInput("fit_spline: face_area_3d has the wrong size");
  if (!(diag > 0) || !std::isfinite(diag)) throw InvalidInput("fit_spline: diag must be positive and finite");
  for (SplineSample& s : samples)
    if (s.face >= 0 && (s.face >= space.n_faces() || !space.in_domain(s.face))) s.face = -1;
  const int n = static_cast<int>(std::count_if(samples.begin(), samples.end(), [](const SplineSample& s) { return s.face >= 0; }));
  if (n == 0) throw InvalidInput("fit_spline: no sample lies in the spline domain");

  // w_t = chart area / 3D area; the mean ratio stands in for faces of zero 3D area.
  std::vector<double> weight(static_cast<std::size_t>(space.n_faces()), 0.0);
  double chart_total = 0, area_total = 0;
  for (int f = 0; f < space.n_faces(); ++f) {
    if (!space.in_domain(f)) continue;
    double a = 0;
    for (int mini = 0; mini < 6; ++mini) a += thin_plate_rows(space, f, mini).area;
    weight[static_cast<std::size_t>(f)] = a;
    chart_total += a;
    area_total += face_area_3d[static_cast<std::size_t>(f)];
  }
  const double mean_ratio = chart_total / area_total;
  for (int f = 0; f < space.n_faces(); ++f) {
    const double a3 = face_area_3d[static_cast<std::size_t>(f)];
    weight[static_cast<std::size_t>(f)] = a3 > 1e-12 * area_total / space.n_faces() ? weight[static_cast<std::size_t>(f)] / a3 : mean_ratio;
  }

  SplineFitResult result;
  result.control = initial_control;
  std::vector<std::array<double, 9>> blocks(static_cast<std::size_t>(space.n_domain_vertices()));
  result.converged = true;
  const double data_scale = 1.0 / (std::sqrt(static_cast<double>(n)) * diag);
  for (int round = 0; round < options.rounds; ++round) {
    const auto t0 = Clock::now();
    for (int i = 0; i < space.n_domain_vertices(); ++i)
      for (int j = 0; j < 3; ++j)
        for (int xyz = 0; xyz < 3; ++xyz) blocks[static_cast<std::size_t>(i)][3 * j + xyz] = result.control[static_cast<std::size_t>(3 * i + j)][xyz];
    ceres::Problem problem;
    for (auto& b : blocks) problem.AddParameterBlock(b.data(), 9);
    auto add = [&](const FaceBlocks& fb, Eigen::MatrixXd a, Eigen::VectorXd rhs) {
      std::vector<double*> params;
      for (int slot : fb.slots) params.push_back(blocks[static_cast<std::size_t>(slot)].data());
      problem.AddResidualBlock(new LinearResidual(std::move(a), std::move(rhs), static_cast<int>(fb.slots.size())), nullptr, params);
    };
    std::vector<FaceBlocks> fbs(static_cast<std::size_t>(space.n_faces()));
    for (int f = 0; f < space.n_faces(); ++f)
      if (space.in_domain(f)) fbs[static_cast<std::size_t>(f)] = face_blocks(space, f);
    // The data rows of each face, compressed to one upper-triangular block by a Householder QR:
    // ‖A x − b‖² = ‖R x − Qᵀb‖² + (‖b‖² − ‖Qᵀb‖²), exact, so a dense scan costs Ceres one
    // residual block per face instead of one per point. The constant enters the reported cost.
    std::vector<std::vector<int>> by_face(static_cast<std::size_t>(space.n_faces()));
    for (std::size_t k = 0; k < samples.size(); ++k)
      if (samples[k].face >= 0) by_face[static_cast<std::size_t>(samples[k].face)].push_back(static_cast<int>(k));
    double dropped_cost = 0;  // ½ Σ (‖b‖² − ‖Qᵀb‖²): Ceres's cost plus this is the data + fairing cost
    for (int f = 0; f < space.n_faces(); ++f) {
      const std::vector<int>& ks = by_face[static_cast<std::size_t>(f)];
      if (ks.empty()) continue;
      const FaceBlocks& fb = fbs[static_cast<std::size_t>(f)];
      const int cols = 9 * static_cast<int>(fb.slots.size());
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(ks.size()), cols);
      Eigen::VectorXd rhs(3 * static_cast<Eigen::Index>(ks.size()));
      for (std::size_t q = 0; q < ks.size(); ++q) {
        const SplineSample& sm = samples[static_cast<std::size_t>(ks[q])];
        const SplineBasisValues bv = space.basis(f, sm.barycentric);
        std::array<Vec3, 3> dirs{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
        std::array<double, 3> scale{1, 1, 1};
        if (options.distance == FitDistance::tangent && sm.normal.norm() > 0) {  // rows n, √α t1, √α t2
          const Vec3 nn = sm.normal.normalized();
          const Vec3 t1 = nn.unitOrthogonal(), t2 = nn.cross(t1);
          dirs = {nn, t1, t2};
          scale = {1, std::sqrt(options.tangent_weight), std::sqrt(options.tangent_weight)};
        }
        for (int r = 0; r < 3; ++r) {
          std::array<double, 9> wr = bv.weight;
          for (double& x : wr) x *= scale[r] * data_scale;
          const int row = 3 * static_cast<int>(q) + r;
          add_combination(a, row, fb, wr.data(), dirs[r]);
          rhs[row] = scale[r] * data_scale * dirs[r].dot(sm.target);
        }
      }
      if (a.rows() > cols) {
        const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
        const Eigen::VectorXd qtb = qr.householderQ().transpose() * rhs;
        const Eigen::MatrixXd r = qr.matrixQR().topRows(cols).triangularView<Eigen::Upper>();
        dropped_cost += 0.5 * (rhs.squaredNorm() - qtb.head(cols).squaredNorm());
        add(fb, r, qtb.head(cols));
      } else {
        add(fb, std::move(a), std::move(rhs));
      }
    }
    if (options.fairing > 0)
      for (int f = 0; f < space.n_faces(); ++f) {
        if (!space.in_domain(f)) continue;
        const FaceBlocks& fb = fbs[static_cast<std::size_t>(f)];
        const int cols = 9 * static_cast<int>(fb.slots.size());
        Eigen::MatrixXd a = Eigen::MatrixXd::Zero(54, cols);
        for (int mini = 0; mini < 6; ++mini) {
          const ThinPlateRows tp = thin_plate_rows(space, f, mini);
          const double sw = std::sqrt(options.fairing * weight[static_cast<std::size_t>(f)] * tp.area);
          const std::array<double, 3> factor{sw, sw * std::sqrt(2.0), sw};
          for (int d = 0; d < 3; ++d) {
            std::array<double, 9> w{};
            for (int m = 0; m < 9; ++m) w[m] = factor[d] * tp.coeff(d, m);
            for (int xyz = 0; xyz < 3; ++xyz) add_combination(a, 9 * mini + 3 * d + xyz, fb, w.data(), Vec3::Unit(xyz));
          }
        }
        add(fb, std::move(a), Eigen::VectorXd::Zero(54));
      }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.initial_trust_region_radius = 1e16;
    so.max_num_iterations = 10;
    so.num_threads = options.threads;
    so.logging_type = ceres::SILENT;
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-16;
    so.parameter_tolerance = 1e-14;
    ceres::Solver::Summary summary;
    // Ceres logs a rejected Levenberg–Marquardt step (a rank-deficient system without fairing)
    // through glog whatever logging_type says; msp reports convergence itself, so only glog
    // errors get through.
    FLAGS_minloglevel = std::max(FLAGS_minloglevel, static_cast<int>(google::GLOG_ERROR));
    ceres::Solve(so, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE)
      throw SolverError("fit_spline: Ceres failed in round " + std::to_string(round) + ": " + summary.message);
    if (summary.termination_type != ceres::CONVERGENCE) result.converged = false;
    for (int i = 0; i < space.n_domain_vertices(); ++i)
      for (int j = 0; j < 3; ++j)
        for (int xyz = 0; xyz < 3; ++xyz) result.control[static_cast<std::size_t>(3 * i + j)][xyz] = blocks[static_cast<std::size_t>(i)][3 * j + xyz];

    FitRound fr;
    fr.solver_report = summary.BriefReport();
    fr.fit_seconds = seconds_since(t0);
    double sum2 = 0;
    for (const SplineSample& s : samples) {
      if (s.face < 0) continue;
      const double d = (space.evaluate(result.control, s.face, s.barycentric).position - s.target).norm() / diag;
      sum2 += d * d;
      fr.max_error = std::max(fr.max_error, d);
    }
    fr.rms_error = std::sqrt(sum2 / n);
    fr.data_energy = sum2 / n;
    // λ Σ w_t ∫ |D²s|², evaluated at the solution (the data term Ceres saw is the tangent form's
    // for FitDistance::tangent, so it cannot be subtracted from Ceres's cost).
    if (options.fairing > 0)
      for (int f = 0; f < space.n_faces(); ++f) {
        if (!space.in_domain(f)) continue;
        const std::array<int, 9> c = space.face_controls(f);
        for (int mini = 0; mini < 6; ++mini) {
          const ThinPlateRows tp = thin_plate_rows(space, f, mini);
          std::array<Vec3, 3> d2{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
          for (int d = 0; d < 3; ++d)
            for (int m = 0; m < 9; ++m) d2[d] += tp.coeff(d, m) * result.control[static_cast<std::size_t>(c[m])];
          fr.fairing_energy += options.fairing * weight[static_cast<std::size_t>(f)] * tp.area *
                               (d2[0].squaredNorm() + 2 * d2[1].squaredNorm() + d2[2].squaredNorm());
        }
      }
    (void)dropped_cost;
    if (round + 1 < options.rounds) {
      fr.correction = correct_parameters(space, result.control, samples, options.correction);
      fr.correction_seconds = fr.correction.seconds;
    }
    result.rounds.push_back(fr);
    if (options.on_round) options.on_round(round, fr.rms_error, fr.max_error);
  }
  result.rms_error = result.rounds.back().rms_error;
  result.max_error = result.rounds.back().max_error;
  result.samples = std::move(samples);
  if (!result.converged) result.message = "a Ceres solve stopped before convergence: " + result.rounds.back().solver_report;
  return result;
}

}  // namespace msp
