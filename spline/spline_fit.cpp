#include "msp/spline/spline_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "msp/core/errors.h"
#include "msp/core/parallel_slices.h"
#include "msp/core/stopwatch.h"
#include "msp/spline/split_least_squares.h"

namespace msp {
namespace {

//! A residual block r = A x − b over distinct control points (Ceres parameter blocks of three).
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(Eigen::MatrixXd a, Eigen::VectorXd b, int blocks) : a_(std::move(a)), b_(std::move(b)) {
    set_num_residuals(static_cast<int>(b_.size()));
    for (int k = 0; k < blocks; ++k) mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int blocks = static_cast<int>(parameter_block_sizes().size());
    Eigen::VectorXd x(3 * blocks);
    for (int k = 0; k < blocks; ++k)
      for (int i = 0; i < 3; ++i) x[3 * k + i] = parameters[k][i];
    Eigen::Map<Eigen::VectorXd>(residuals, b_.size()) = a_ * x - b_;
    if (jacobians)
      for (int k = 0; k < blocks; ++k)
        if (jacobians[k])
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(jacobians[k], b_.size(), 3) =
              a_.middleCols(3 * k, 3);
    return true;
  }

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd b_;
};

//! The distinct control points of a set of rows (sorted): the columns of their residual block.
std::vector<int> distinct_controls(const std::vector<int>& controls) {
  std::vector<int> c = controls;
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

int column_of(const std::vector<int>& distinct, int control) {
  return static_cast<int>(std::lower_bound(distinct.begin(), distinct.end(), control) - distinct.begin());
}

struct VectorHash {
  std::size_t operator()(const std::vector<int>& v) const {
    std::size_t h = v.size();
    for (int x : v) h ^= static_cast<std::size_t>(x) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
  }
};

//! The fairing residual of one face, compressed: the thin-plate rows √(λ w_t weight) (s_uu, √2 s_uv,
//! s_vv) act on each coordinate alike, so the block is A ⊗ I₃ (columns interleaved xyz) and its
//! exact QR compression is R ⊗ I₃ with R from the scalar A: a ninth of the rows and a third of
//! the columns of the full block (27× fewer flops), the same normal equations.
struct FairingBlock {
  std::vector<int> distinct;
  Eigen::MatrixXd scalar;  //!< R: rows × |distinct|, right-hand side 0
  //! R ⊗ I₃, for Ceres's parameter blocks of three.
  Eigen::MatrixXd expanded() const {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * scalar.rows(), 3 * scalar.cols());
    for (Eigen::Index i = 0; i < scalar.rows(); ++i)
      for (Eigen::Index j = 0; j < scalar.cols(); ++j)
        if (scalar(i, j) != 0)
          for (int xyz = 0; xyz < 3; ++xyz) a(3 * i + xyz, 3 * j + xyz) = scalar(i, j);
    return a;
  }
};

//! Replaces a (rows × cols) and its right-hand sides by the exact QR compression R, Qᵀ b when it
//! has more rows than columns (Rᵀ R = Aᵀ A, Rᵀ Qᵀ b = Aᵀ b: the same normal equations).
template <class Rhs>
void compress(Eigen::MatrixXd& a, Rhs& rhs) {
  if (a.rows() <= a.cols()) return;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  rhs = (qr.householderQ().transpose() * rhs).topRows(a.cols());
  a = qr.matrixQR().topRows(a.cols()).template triangularView<Eigen::Upper>();
}

FairingBlock fairing_block(const std::vector<FairingNode>& nodes, double scale) {
  FairingBlock block;
  std::vector<int> all;
  for (const FairingNode& node : nodes) all.insert(all.end(), node.control.begin(), node.control.end());
  block.distinct = distinct_controls(all);
  const Eigen::Index cols = static_cast<Eigen::Index>(block.distinct.size());
  block.scalar = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(nodes.size()), cols);
  for (std::size_t q = 0; q < nodes.size(); ++q) {
    const FairingNode& n = nodes[q];
    const double sw = std::sqrt(scale * n.weight);
    const std::array<const std::vector<double>*, 3> d{&n.uu, &n.uv, &n.vv};
    const std::array<double, 3> factor{sw, sw * std::sqrt(2.0), sw};
    for (std::size_t m = 0; m < n.control.size(); ++m) {
      const Eigen::Index col = column_of(block.distinct, n.control[m]);
      for (int k = 0; k < 3; ++k) block.scalar(static_cast<Eigen::Index>(3 * q) + k, col) += factor[static_cast<std::size_t>(k)] * (*d[static_cast<std::size_t>(k)])[m];
    }
  }
  Eigen::MatrixXd none(block.scalar.rows(), 0);
  compress(block.scalar, none);
  return block;
}

//! One sample's basis row, values only.
struct DataRow {
  std::vector<int> control;
  std::vector<double> value;
};

//! Samples whose rows involve the same control points, and their compressed residual block.
struct DataGroup {
  std::vector<int> distinct;
  std::vector<int> samples;
  Eigen::MatrixXd a;
  Eigen::VectorXd rhs;
};

//! The data rows of a group: per sample the point distance's three coordinates, or the tangent
//! form's rows n, √α t₁, √α t₂ (spline/spline_fit.h), weighted by data_scale; more rows than
//! columns are compressed by an exact QR (Rᵀ R = Aᵀ A, Rᵀ Qᵀ b = Aᵀ b).
void build_data_block(const std::vector<SplineSample>& samples, const std::vector<DataRow>& rows,
                      const SplineFitOptions& options, double data_scale, DataGroup& g) {
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(g.distinct.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(g.samples.size()), cols);
  Eigen::VectorXd rhs(3 * static_cast<Eigen::Index>(g.samples.size()));
  for (std::size_t q = 0; q < g.samples.size(); ++q) {
    const SplineSample& sm = samples[static_cast<std::size_t>(g.samples[q])];
    const DataRow& row = rows[static_cast<std::size_t>(g.samples[q])];
    std::array<Vec3, 3> dirs{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    std::array<double, 3> scale{1, 1, 1};
    if (options.distance == FitDistance::tangent && sm.normal.norm() > 0) {
      const Vec3 nn = sm.normal.normalized();
      const Vec3 t1 = nn.unitOrthogonal(), t2 = nn.cross(t1);
      dirs = {nn, t1, t2};
      scale = {1, std::sqrt(options.tangent_weight), std::sqrt(options.tangent_weight)};
    }
    for (int r = 0; r < 3; ++r) {
      const Eigen::Index rr = 3 * static_cast<Eigen::Index>(q) + r;
      const double w = scale[static_cast<std::size_t>(r)] * data_scale;
      for (std::size_t m = 0; m < row.control.size(); ++m) {
        const int col = 3 * column_of(g.distinct, row.control[m]);
        for (int xyz = 0; xyz < 3; ++xyz) a(rr, col + xyz) += w * row.value[m] * dirs[static_cast<std::size_t>(r)][xyz];
      }
      rhs[rr] = w * dirs[static_cast<std::size_t>(r)].dot(sm.target);
    }
  }
  compress(a, rhs);
  g.a = std::move(a);
  g.rhs = std::move(rhs);
}

//! The same rows for spline/split_least_squares.h: the tangent form (Δ·n)² + α |Δ_tan|² written
//! as α |Δ|² + (1 − α)(Δ·n)², its first part acting on each coordinate alike (a scalar block with
//! three right-hand sides), the second one row bᵀ ⊗ nᵀ per sample (a coupled block). A sample
//! without a normal, or the point distance, has the scalar part only, weight 1.
void build_split_data_block(const std::vector<SplineSample>& samples, const std::vector<DataRow>& rows,
                            const SplineFitOptions& options, double data_scale, const DataGroup& g, ScalarBlock& sb,
                            CoupledBlock& cb) {
  const Eigen::Index cols = static_cast<Eigen::Index>(g.distinct.size());
  const Eigen::Index n = static_cast<Eigen::Index>(g.samples.size());
  const bool tangent = options.distance == FitDistance::tangent;
  sb.points = cb.points = g.distinct;
  sb.a = Eigen::MatrixXd::Zero(n, cols);
  sb.rhs.resize(n, 3);
  cb.a = Eigen::MatrixXd::Zero(tangent ? n : 0, 3 * cols);
  cb.rhs.resize(tangent ? n : 0);
  for (Eigen::Index q = 0; q < n; ++q) {
    const SplineSample& sm = samples[static_cast<std::size_t>(g.samples[static_cast<std::size_t>(q)])];
    const DataRow& row = rows[static_cast<std::size_t>(g.samples[static_cast<std::size_t>(q)])];
    const bool has_normal = tangent && sm.normal.norm() > 0;
    const double w = data_scale * (has_normal ? std::sqrt(options.tangent_weight) : 1.0);
    const double wn = has_normal ? data_scale * std::sqrt(1 - options.tangent_weight) : 0.0;
    const Vec3 nn = has_normal ? Vec3(sm.normal.normalized()) : Vec3::Zero();
    for (std::size_t m = 0; m < row.control.size(); ++m) {
      const Eigen::Index col = column_of(g.distinct, row.control[m]);
      sb.a(q, col) += w * row.value[m];
      if (tangent)
        for (int xyz = 0; xyz < 3; ++xyz) cb.a(q, 3 * col + xyz) += wn * row.value[m] * nn[xyz];
    }
    sb.rhs.row(q) = w * sm.target.transpose();
    if (tangent) cb.rhs[q] = wn * nn.dot(sm.target);
  }
  compress(sb.a, sb.rhs);
  compress(cb.a, cb.rhs);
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
  if (!(control_ridge >= 0) || !std::isfinite(control_ridge)) return fail("control_ridge must be >= 0 and finite");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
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

namespace {

//! The fairing nodes of every domain face and w_t = chart area / 3D area (spline/spline_fit.h);
//! the mean ratio stands in for faces of zero 3D area.
struct FaceFairing {
  std::vector<std::vector<FairingNode>> nodes;
  std::vector<double> weight;
};
FaceFairing face_fairing(const SplineSpace& space, const std::vector<double>& face_area_3d, const SplineFitOptions& options) {
  const int nf = space.n_faces();
  FaceFairing ff;
  ff.nodes.assign(static_cast<std::size_t>(nf), {});
  ff.weight.assign(static_cast<std::size_t>(nf), 0.0);
  double chart_total = 0, area_total = 0;
  for (int f = 0; f < nf; ++f) {
    if (!space.in_domain(f)) continue;
    if (options.fairing > 0) ff.nodes[static_cast<std::size_t>(f)] = space.fairing_nodes(f);
    double a = 0;
    for (const FairingNode& node : ff.nodes[static_cast<std::size_t>(f)]) a += node.weight;
    ff.weight[static_cast<std::size_t>(f)] = a;
    chart_total += a;
    area_total += face_area_3d[static_cast<std::size_t>(f)];
  }
  const double mean_ratio = area_total > 0 ? chart_total / area_total : 1.0;
  for (int f = 0; f < nf; ++f) {
    const double a3 = face_area_3d[static_cast<std::size_t>(f)];
    ff.weight[static_cast<std::size_t>(f)] = a3 > 1e-12 * area_total / nf ? ff.weight[static_cast<std::size_t>(f)] / a3 : mean_ratio;
  }
  return ff;
}

//! The residual blocks that do not change between rounds: the fairing (per face) and the ridge
//! √(μ/M)/diag (c_m − c⁰_m), the latter for the split solver as one scalar block per control.
struct FixedBlocks {
  std::vector<FairingBlock> fairing;      //!< for Ceres
  std::vector<ScalarBlock> fairing_scalar;  //!< the same for the split solver
  std::vector<ScalarBlock> ridge_blocks;
  double ridge = 0;
};
FixedBlocks fixed_blocks(const FaceFairing& ff, const std::vector<Vec3>& initial_control, double diag, bool split,
                         const SplineFitOptions& options) {
  FixedBlocks fb;
  if (options.fairing > 0)
    for (std::size_t f = 0; f < ff.nodes.size(); ++f)
      if (!ff.nodes[f].empty()) fb.fairing.push_back(fairing_block(ff.nodes[f], options.fairing * ff.weight[f]));
  if (split)
    for (FairingBlock& b : fb.fairing) {
      const Eigen::Index r = b.scalar.rows();
      fb.fairing_scalar.push_back({b.distinct, std::move(b.scalar), Eigen::MatrixXd::Zero(r, 3)});
    }
  fb.ridge = options.control_ridge > 0 ? std::sqrt(options.control_ridge / static_cast<double>(initial_control.size())) / diag : 0.0;
  if (split && fb.ridge > 0)
    for (std::size_t m = 0; m < initial_control.size(); ++m)
      fb.ridge_blocks.push_back({{static_cast<int>(m)}, Eigen::MatrixXd::Constant(1, 1, fb.ridge), fb.ridge * initial_control[m].transpose()});
  return fb;
}

//! Each sample's basis row (in parallel), and the samples grouped by the control points their rows
//! involve (in insertion order).
std::vector<DataGroup> group_samples(const SplineSpace& space, const std::vector<SplineSample>& samples, int threads,
                                     std::vector<DataRow>& rows) {
  rows.assign(samples.size(), {});
  parallel_slices(samples.size(), threads, 2048, [&](int, std::size_t begin, std::size_t end) {
    BasisRow row;
    for (std::size_t k = begin; k < end; ++k) {
      if (samples[k].face < 0) continue;
      space.basis(samples[k].face, samples[k].barycentric, row);
      rows[k].control = row.control;
      rows[k].value = row.value;
    }
  });
  std::unordered_map<std::vector<int>, std::size_t, VectorHash> group_of;
  std::vector<DataGroup> groups;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].face < 0) continue;
    const auto [it, inserted] = group_of.try_emplace(distinct_controls(rows[k].control), groups.size());
    if (inserted) groups.push_back({it->first, {}, {}, {}});
    groups[it->second].samples.push_back(static_cast<int>(k));
  }
  return groups;
}

//! One round by spline/split_least_squares.h: K ⊗ I₃ from the point-distance part, the fairing
//! and the ridge, conjugate gradients for the tangent form's normal rows. Returns whether it
//! converged; control is updated.
bool solve_round_split(const SplineSpace& space, const std::vector<SplineSample>& samples, std::vector<DataRow>& rows,
                       const std::vector<DataGroup>& groups, const FixedBlocks& fixed, double data_scale,
                       const SplineFitOptions& options, std::vector<Vec3>& control, FitRound& fr) {
  std::vector<ScalarBlock> data_scalar(groups.size());
  std::vector<CoupledBlock> data_coupled(groups.size());
  parallel_slices(groups.size(), options.threads, 64, [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t g = begin; g < end; ++g)
      build_split_data_block(samples, rows, options, data_scale, groups[g], data_scalar[g], data_coupled[g]);
  });
  rows = {};
  std::vector<const ScalarBlock*> scalar;
  std::vector<const CoupledBlock*> coupled;
  for (const ScalarBlock& b : data_scalar) scalar.push_back(&b);
  for (const ScalarBlock& b : fixed.fairing_scalar) scalar.push_back(&b);
  for (const ScalarBlock& b : fixed.ridge_blocks) scalar.push_back(&b);
  for (const CoupledBlock& b : data_coupled)
    if (b.a.rows() > 0) coupled.push_back(&b);
  SplitLeastSquaresOptions so;
  so.threads = options.threads;
  const SplitLeastSquaresResult sr = solve_split_least_squares(space.n_control_points(), scalar, coupled, control, so);
  control = sr.solution;
  fr.solver_report = sr.message;
  fr.energy = sr.energy;
  return sr.ok;
}

//! One round by Ceres's sparse normal Cholesky (one Levenberg–Marquardt step with a huge trust
//! region). Returns whether it converged; control is updated unless Ceres fails outright.
bool solve_round_ceres(const std::vector<SplineSample>& samples, std::vector<DataRow>& rows,
                       std::vector<DataGroup>& groups, const FixedBlocks& fixed, double data_scale,
                       const std::vector<Vec3>& initial_control, const SplineFitOptions& options, int round,
                       std::vector<Vec3>& control, FitRound& fr) {
  std::vector<std::array<double, 3>> blocks(control.size());
  for (std::size_t i = 0; i < blocks.size(); ++i)
    for (int xyz = 0; xyz < 3; ++xyz) blocks[i][static_cast<std::size_t>(xyz)] = control[i][xyz];
  ceres::Problem problem;
  for (auto& b : blocks) problem.AddParameterBlock(b.data(), 3);
  auto add = [&](const std::vector<int>& distinct, Eigen::MatrixXd a, Eigen::VectorXd rhs) {
    std::vector<double*> params;
    for (int c : distinct) params.push_back(blocks[static_cast<std::size_t>(c)].data());
    problem.AddResidualBlock(new LinearResidual(std::move(a), std::move(rhs), static_cast<int>(distinct.size())),
                             nullptr, params);
  };
  parallel_slices(groups.size(), options.threads, 64, [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t g = begin; g < end; ++g) build_data_block(samples, rows, options, data_scale, groups[g]);
  });
  rows = {};
  for (DataGroup& g : groups) add(g.distinct, std::move(g.a), std::move(g.rhs));
  for (const FairingBlock& fb : fixed.fairing) {
    Eigen::MatrixXd a = fb.expanded();
    const Eigen::Index r = a.rows();
    add(fb.distinct, std::move(a), Eigen::VectorXd::Zero(r));
  }
  if (fixed.ridge > 0)  // √(μ/M)/diag (c_m − c⁰_m), three rows per control point
    for (std::size_t m = 0; m < blocks.size(); ++m)
      add({static_cast<int>(m)}, fixed.ridge * Eigen::MatrixXd::Identity(3, 3), fixed.ridge * initial_control[m]);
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
  // Ceres logs a rejected Levenberg–Marquardt step (a rank-deficient system without
  // fairing) through glog whatever logging_type says; msp reports convergence itself, so
  // only glog errors get through.
  FLAGS_minloglevel = std::max(FLAGS_minloglevel, static_cast<int>(google::GLOG_ERROR));
  ceres::Solve(so, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE) {  // not converged; control unchanged
    fr.solver_report = "Ceres failed in round " + std::to_string(round) + ": " + summary.message;
    return false;
  }
  for (std::size_t i = 0; i < blocks.size(); ++i) control[i] = Vec3(blocks[i][0], blocks[i][1], blocks[i][2]);
  fr.solver_report = summary.BriefReport();
  fr.energy = 2 * summary.final_cost;
  return summary.termination_type == ceres::CONVERGENCE;
}

//! The round's errors over the samples (relative to diag; n samples in the domain) and its
//! fairing energy λ Σ w_t ∫ |D²s|² at the solution (the data term Ceres saw is the tangent
//! form's for FitDistance::tangent, so it cannot be subtracted from Ceres's cost).
void measure_round(const SplineSpace& space, const std::vector<Vec3>& control, const std::vector<SplineSample>& samples,
                   int n, double diag, const FaceFairing& ff, const SplineFitOptions& options, FitRound& fr) {
  std::vector<double> slice_sum2(static_cast<std::size_t>(options.threads), 0.0), slice_max(slice_sum2);
  parallel_slices(samples.size(), options.threads, 2048, [&](int slice, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const SplineSample& s = samples[k];
      if (s.face < 0) continue;
      const double d = (space.evaluate(control, s.face, s.barycentric).position - s.target).norm() / diag;
      slice_sum2[static_cast<std::size_t>(slice)] += d * d;
      slice_max[static_cast<std::size_t>(slice)] = std::max(slice_max[static_cast<std::size_t>(slice)], d);
    }
  });
  double sum2 = 0;
  for (std::size_t t = 0; t < slice_sum2.size(); ++t) sum2 += slice_sum2[t], fr.max_error = std::max(fr.max_error, slice_max[t]);
  fr.rms_error = std::sqrt(sum2 / n);
  fr.data_energy = sum2 / n;
  for (std::size_t f = 0; f < ff.nodes.size(); ++f)
    for (const FairingNode& node : ff.nodes[f]) {
      Vec3 uu = Vec3::Zero(), uv = Vec3::Zero(), vv = Vec3::Zero();
      for (std::size_t m = 0; m < node.control.size(); ++m) {
        const Vec3& c = control[static_cast<std::size_t>(node.control[m])];
        uu += node.uu[m] * c;
        uv += node.uv[m] * c;
        vv += node.vv[m] * c;
      }
      fr.fairing_energy += options.fairing * ff.weight[f] * node.weight *
                           (uu.squaredNorm() + 2 * uv.squaredNorm() + vv.squaredNorm());
    }
}

}  // namespace

SplineFitResult fit_spline(const SplineSpace& space, const std::vector<Vec3>& initial_control,
                           std::vector<SplineSample> samples, const std::vector<double>& face_area_3d, double diag,
                           const SplineFitOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("fit_spline: " + why);
  if (static_cast<int>(initial_control.size()) != space.n_control_points())
    throw InvalidInput("fit_spline: " + std::to_string(initial_control.size()) + " initial control points, the " +
                       space.scheme() + " space has " + std::to_string(space.n_control_points()));
  if (static_cast<int>(face_area_3d.size()) != space.n_faces())
    throw InvalidInput("fit_spline: face_area_3d has the wrong size");
  if (!(diag > 0) || !std::isfinite(diag)) throw InvalidInput("fit_spline: diag must be positive and finite");
  for (SplineSample& s : samples)
    if (s.face >= 0 && (s.face >= space.n_faces() || !space.in_domain(s.face))) s.face = -1;
  const int n = static_cast<int>(std::count_if(samples.begin(), samples.end(), [](const SplineSample& s) { return s.face >= 0; }));
  if (n == 0) throw InvalidInput("fit_spline: no sample lies in the spline domain");

  const FaceFairing ff = face_fairing(space, face_area_3d, options);
  const bool split = options.solver == FitSolver::split || (options.solver == FitSolver::automatic && space.scheme() == "dms");
  const FixedBlocks fixed = fixed_blocks(ff, initial_control, diag, split, options);

  SplineFitResult result;
  result.control = initial_control;
  result.ok = true;
  result.solver = split ? "split" : "ceres";
  const double data_scale = 1.0 / (std::sqrt(static_cast<double>(n)) * diag);
  for (int round = 0; round < options.rounds; ++round) {
    const auto t0 = Clock::now();
    // Each group's block is built and compressed on its own (in parallel).
    std::vector<DataRow> rows;
    std::vector<DataGroup> groups = group_samples(space, samples, options.threads, rows);
    FitRound fr;
    const bool converged =
        split ? solve_round_split(space, samples, rows, groups, fixed, data_scale, options, result.control, fr)
              : solve_round_ceres(samples, rows, groups, fixed, data_scale, initial_control, options, round,
                                  result.control, fr);
    if (!converged && result.ok) {  // the first round that did not converge names the reason
      result.ok = false;
      result.message = "a least-squares solve stopped before convergence in round " + std::to_string(round) + ": " +
                       fr.solver_report;
    }
    fr.fit_seconds = seconds_since(t0);
    measure_round(space, result.control, samples, n, diag, ff, options, fr);
    if (round + 1 < options.rounds) {
      ParameterCorrectionOptions correction = options.correction;
      correction.threads = options.threads;
      fr.correction = correct_parameters(space, result.control, samples, correction);
      fr.correction_seconds = fr.correction.seconds;
    }
    result.rounds.push_back(fr);
    if (options.on_round) options.on_round(round, fr.rms_error, fr.max_error);
  }
  result.rms_error = result.rounds.back().rms_error;
  result.max_error = result.rounds.back().max_error;
  result.samples = std::move(samples);
  return result;
}

}  // namespace msp
