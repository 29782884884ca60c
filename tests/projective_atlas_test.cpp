// Tests of the projective motion model of atlas/charts/chart_atlas and its verification, without
// hyperbolic geometry: the flat layout of eight.off (genus 2, one cone) is mapped by one fixed
// non-affine homography P, which is finite and orientation-preserving on the whole layout
// (homogeneous weight in [0.5, 1.5]). Its chain motions are P M P⁻¹, so the projective atlas
// built from the mapped layout must be the flat atlas conjugated by P: the same charts, chart
// coordinates P(flat coordinates), transitions P φ P⁻¹ (to 1e-9 relative), all non-identity
// ones classified projective, verified by homography fits to 1e-9, and far from affine. Then
// the real thing: the Klein-disk development of eight.off's uniformized hyperbolic metric, with
// the chain motions fitted as hyperbolic isometries (fit_klein_isometry).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/charts/atlas_verification.h"
#include "msp/atlas/flat/deck_transformations.h"
#include "msp/atlas/flat/flat_atlas.h"
#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/hyperbolic_layout.h"
#include "msp/atlas/hyperbolic/hyperbolic_metric.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

struct Fixture {
  FlatAtlasResult flat;
  Eigen::Matrix3d p = Eigen::Matrix3d::Identity(), p_inv = Eigen::Matrix3d::Identity();
  PlanarLayout mapped;  //!< the flat layout under P
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    FlatAtlasOptions o;
    o.metric.flow.tolerance = 1e-12;
    x.flat = compute_flat_atlas(read_mesh(test::data_path("eight.off")).mesh, o);
    const PlanarLayout& layout = x.flat.layout;
    Eigen::Vector2d lo = layout.copy_uv[0], hi = lo;
    for (const Eigen::Vector2d& q : layout.copy_uv) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    // P = S⁻¹ N S with S the similarity onto the disk of radius 1 around the bounding box and N
    // a homography whose weight 1 + (0.4, −0.3)·x lies in [0.5, 1.5] on that disk.
    Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
    const double scale = 2.0 / (hi - lo).norm();
    s(0, 0) = s(1, 1) = scale;
    s.topRightCorner<2, 1>() = -scale * 0.5 * (lo + hi);
    Eigen::Matrix3d n;
    n << 1.0, 0.1, 0.05, -0.05, 0.9, -0.1, 0.4, -0.3, 1.0;
    x.p = s.inverse() * n * s;
    x.p_inv = x.p.inverse();
    x.mapped = layout;
    for (Eigen::Vector2d& q : x.mapped.corner_uv) q = apply_motion(x.p, q);
    for (Eigen::Vector2d& q : x.mapped.copy_uv) q = apply_motion(x.p, q);
    lo = hi = x.mapped.copy_uv[0];
    for (const Eigen::Vector2d& q : x.mapped.copy_uv) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    x.mapped.diameter = (hi - lo).norm();
    return x;
  }();
  return f;
}

//! The chain fitter of the mapped layout: undo P, fit the rigid motion, conjugate.
ChainMotionFitter conjugating_fitter(const Fixture& f) {
  return [&f](const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to) -> Eigen::Matrix3d {
    std::vector<Eigen::Vector2d> a, b;
    for (const auto& x : from) a.push_back(apply_motion(f.p_inv, x));
    for (const auto& x : to) b.push_back(apply_motion(f.p_inv, x));
    return f.p * fit_rigid_motion(a, b) * f.p_inv;
  };
}

ChartAtlasOptions projective_options(const Fixture& f) {
  ChartAtlasOptions o;
  o.singular_vertex = f.flat.atlas.singular_vertex;
  o.model = MotionModel::projective;
  o.chain_motion_fitter = conjugating_fitter(f);
  return o;
}

double relative_difference(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d na = a / a.norm(), nb = b / b.norm();
  return std::min((na - nb).norm(), (na + nb).norm());
}

TEST(ProjectiveAtlas, IsTheFlatAtlasConjugatedByAHomography) {
  const Fixture& f = fixture();
  ASSERT_TRUE(f.flat.ok) << f.flat.message;
  const IntrinsicTriangulation& tri = f.flat.metric.flow.triangulation;
  // P is finite and orientation-preserving on every layout corner.
  for (const Eigen::Vector2d& q : f.flat.layout.copy_uv) {
    const double w = f.p(2, 0) * q.x() + f.p(2, 1) * q.y() + f.p(2, 2);
    ASSERT_GT(w, 0.45);
    ASSERT_LT(w, 1.55);
  }
  ASSERT_GT(f.p.determinant(), 0);
  const ChartAtlas& flat = f.flat.atlas;
  const ChartAtlas atlas = build_chart_atlas(tri, f.flat.cut, f.mapped, projective_options(f));
  EXPECT_EQ(atlas.model, MotionModel::projective);
  ASSERT_EQ(atlas.charts.size(), flat.charts.size());
  ASSERT_EQ(atlas.transitions.size(), flat.transitions.size());
  double worst_coordinates = 0;
  for (std::size_t c = 0; c < atlas.charts.size(); ++c) {
    ASSERT_EQ(atlas.charts[c].faces, flat.charts[c].faces) << "chart " << c;
    for (std::size_t i = 0; i < atlas.charts[c].faces.size(); ++i)
      for (int k = 0; k < 3; ++k)
        worst_coordinates = std::max(worst_coordinates, (atlas.charts[c].corner_uv[i][static_cast<std::size_t>(k)] -
                                                         apply_motion(f.p, flat.charts[c].corner_uv[i][static_cast<std::size_t>(k)]))
                                                                .norm() /
                                                            atlas.charts[c].diameter);
  }
  double worst_transition = 0;
  int projective = 0, identity = 0;
  for (std::size_t t = 0; t < atlas.transitions.size(); ++t) {
    const AtlasTransition &a = atlas.transitions[t], &b = flat.transitions[t];
    ASSERT_EQ(a.chart_a, b.chart_a);
    ASSERT_EQ(a.chart_b, b.chart_b);
    ASSERT_EQ(a.faces, b.faces);
    EXPECT_NEAR(a.matrix.determinant(), 1.0, 1e-12);
    worst_transition = std::max(worst_transition, relative_difference(a.matrix, f.p * b.matrix * f.p_inv));
    if (b.kind == TransitionKind::identity) {
      EXPECT_EQ(a.kind, TransitionKind::identity) << "transition " << t;
      ++identity;
    } else {
      EXPECT_EQ(a.kind, TransitionKind::projective) << "transition " << t << " (flat: " << to_string(b.kind) << ")";
      ++projective;
    }
  }
  const AtlasVerification v = verify_chart_atlas(tri, atlas);
  double min_affine = 1e300;
  for (std::size_t t = 0; t < v.transitions.size(); ++t)
    if (flat.transitions[t].kind != TransitionKind::identity && v.transitions[t].fit_determined)
      min_affine = std::min(min_affine, v.transitions[t].affine_fit_residual);
  EXPECT_LT(worst_coordinates, 1e-11);
  EXPECT_LT(worst_transition, 1e-9);
  EXPECT_GT(projective, 0);
  EXPECT_TRUE(v.ok) << v.message;
  EXPECT_EQ(v.model, MotionModel::projective);
  EXPECT_EQ(v.transition_group, "projective");
  EXPECT_LT(v.max_transition_residual, 1e-9);
  EXPECT_LT(v.max_cocycle_residual, 1e-9);
  EXPECT_LT(v.max_chart_seam, 1e-9);
  EXPECT_EQ(v.max_orthogonality_residual, 0);
  EXPECT_EQ(v.uncovered_vertices, 0);
  EXPECT_EQ(v.uncovered_edges, 0);
  EXPECT_GT(v.max_affine_fit_residual, 1e-3);
  EXPECT_LT(v.underdetermined_fits, static_cast<int>(v.transitions.size()));
  for (const TransitionCheck& c : v.transitions)
    if (c.fit_determined) {
      EXPECT_EQ(c.fitted_kind, atlas.transitions[static_cast<std::size_t>(c.transition)].kind) << c.transition;
    }

  // Lookup: the transition maps one chart's coordinates onto the other's, in both directions.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int tested = 0;
  for (int face = 0; face < tri.n_faces(); ++face) {
    const std::vector<int> charts = atlas.charts_of_face(face);
    if (charts.size() < 2) continue;
    ++tested;
    const double b0 = u(rng), b1 = u(rng) * (1 - b0);
    const Eigen::Vector3d bary(b0, b1, 1 - b0 - b1);
    // Barycentric points of the flat chart, mapped by P: the same point in the mapped charts.
    const Eigen::Vector2d pa = apply_motion(f.p, flat.coordinates(charts.front(), face, bary));
    const Eigen::Vector2d pb = apply_motion(f.p, flat.coordinates(charts.back(), face, bary));
    const Eigen::Matrix3d m = atlas.transition(charts.front(), charts.back(), face);
    EXPECT_LT((apply_motion(m, pa) - pb).norm(), 1e-11 * atlas.layout_diameter);
    const Eigen::Matrix3d back = atlas.transition(charts.back(), charts.front(), face);
    EXPECT_LT((apply_motion(back, pb) - pa).norm(), 1e-11 * atlas.layout_diameter);
    EXPECT_LT((normalize_homography(back * m) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_GT(tested, 0);
}

TEST(ProjectiveAtlas, RigidModelWithExplicitFitterAgreesWithTheDefault) {
  // The explicit fitter sees the chain's edges in walk order instead of edge-index order: the
  // same least-squares problem, so the same atlas up to rounding.
  const Fixture& f = fixture();
  const IntrinsicTriangulation& tri = f.flat.metric.flow.triangulation;
  ChartAtlasOptions o;
  o.singular_vertex = f.flat.atlas.singular_vertex;
  o.chain_motion_fitter = fit_rigid_motion;
  const ChartAtlas atlas = build_chart_atlas(tri, f.flat.cut, f.flat.layout, o);
  ASSERT_EQ(atlas.transitions.size(), f.flat.atlas.transitions.size());
  double worst = 0;
  for (std::size_t t = 0; t < atlas.transitions.size(); ++t) {
    EXPECT_EQ(atlas.transitions[t].kind, f.flat.atlas.transitions[t].kind);
    worst = std::max(worst, (atlas.transitions[t].matrix - f.flat.atlas.transitions[t].matrix).norm() /
                                std::max(1.0, f.flat.atlas.layout_diameter));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_TRUE(verify_chart_atlas(tri, atlas).ok);
}

TEST(ProjectiveAtlas, RejectsMissingOrBadFitters) {
  const Fixture& f = fixture();
  const IntrinsicTriangulation& tri = f.flat.metric.flow.triangulation;
  ChartAtlasOptions o;
  o.model = MotionModel::projective;
  std::string why;
  EXPECT_FALSE(o.is_valid(&why));
  EXPECT_NE(why.find("chain_motion_fitter"), std::string::npos);
  EXPECT_THROW(build_chart_atlas(tri, f.flat.cut, f.mapped, o), InvalidInput);
  o.chain_motion_fitter = [](const std::vector<Eigen::Vector2d>&, const std::vector<Eigen::Vector2d>&) {
    return Eigen::Matrix3d::Zero().eval();
  };
  EXPECT_THROW(build_chart_atlas(tri, f.flat.cut, f.mapped, o), InvalidInput);
  // The rigid model refuses a fitter that returns a homography.
  ChartAtlasOptions r;
  r.chain_motion_fitter = conjugating_fitter(f);
  EXPECT_THROW(build_chart_atlas(tri, f.flat.cut, f.mapped, r), InvalidInput);
}

TEST(ProjectiveAtlas, ClassifiesHomographies) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(2, 0) = 1e-6;
  EXPECT_EQ(classify_transition(m, 1), TransitionKind::projective);
  EXPECT_EQ(classify_transition(m, 1e-4), TransitionKind::identity);  // invisible on a tiny chart
  // A scaled affine matrix is affine: classification normalises m(2,2) to 1.
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a(0, 2) = 2;
  EXPECT_EQ(classify_transition(3.0 * a, 1), TransitionKind::translation);
  m.setIdentity();
  m(2, 2) = 0;  // the line at infinity through the origin's image: never affine
  m(2, 0) = 1;
  EXPECT_EQ(classify_transition(m, 1), TransitionKind::projective);
  EXPECT_STREQ(to_string(TransitionKind::projective), "projective");
  EXPECT_STREQ(to_string(MotionModel::projective), "projective");
}

TEST(ProjectiveAtlas, KleinIsometryFitterRecoversLorentzMatrices) {
  // Random orientation-preserving isometries (SU(1,1) → Lorentz matrix), random polyline chains
  // in the Klein disk and their images: the fitter returns the Lorentz matrix itself.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0, worst_points = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Su11 m;
    m.b = std::complex<double>(u(rng), u(rng));
    m.a = std::polar(std::sqrt(1 + std::norm(m.b)), 3.0 * u(rng));
    const Eigen::Matrix3d lorentz = lorentz_matrix(m);
    std::vector<Eigen::Vector2d> from{Eigen::Vector2d(0.5 * u(rng), 0.5 * u(rng))}, to;
    const int n = 1 + trial % 7;  // n edges: 2n pairs, as build_chart_atlas passes them
    for (int k = 0; k < n; ++k) {
      Eigen::Vector2d next = from.back() + 0.1 * Eigen::Vector2d(u(rng), u(rng));
      if (trial % 5 == 0 && k == n - 1) next = from.front();  // a chain that closes up
      from.push_back(next);
    }
    std::vector<Eigen::Vector2d> pairs_from, pairs_to;
    for (int k = 0; k < n; ++k)
      for (const Eigen::Vector2d& x : {from[static_cast<std::size_t>(k)], from[static_cast<std::size_t>(k + 1)]}) {
        pairs_from.push_back(x);
        pairs_to.push_back(apply_motion(lorentz, x));
      }
    if (trial % 5 == 0 && n == 1) continue;  // a one-edge loop has a single point
    const Eigen::Matrix3d fitted = fit_klein_isometry(pairs_from, pairs_to);
    worst = std::max(worst, (fitted - lorentz).norm() / lorentz.norm());
    for (std::size_t i = 0; i < pairs_from.size(); ++i)
      worst_points = std::max(worst_points, (apply_motion(fitted, pairs_from[i]) - pairs_to[i]).norm());
    EXPECT_LT(lorentz_defect(fitted), 1e-12);
  }
  EXPECT_LT(worst, 1e-11);
  EXPECT_LT(worst_points, 1e-12);
  EXPECT_THROW(fit_klein_isometry({{0.1, 0}, {1.2, 0}}, {{0.1, 0}, {0.2, 0}}), InvalidInput);
  EXPECT_THROW(fit_klein_isometry({{0.1, 0}, {0.1, 0}}, {{0.1, 0}, {0.1, 0}}), InvalidInput);
  EXPECT_THROW(fit_klein_isometry({}, {}), InvalidInput);
}

//! The Klein-disk coordinates of a hyperbolic development, as the PlanarLayout the atlas reads
//! (corner_uv, face_order and diameter are what build_chart_atlas uses).
PlanarLayout klein_layout(const HyperbolicLayout& h) {
  PlanarLayout k;
  k.corner_copy = h.corner_copy;
  k.copy_vertex = h.copy_vertex;
  k.copy_uv = h.copy_klein;
  for (int c : h.corner_copy) k.corner_uv.push_back(h.copy_klein[static_cast<std::size_t>(c)]);
  k.face_order = h.face_order;
  k.parent_halfedge = h.parent_halfedge;
  k.root_face = h.root_face;
  k.euler_characteristic = h.euler_characteristic;
  k.is_disk = h.is_disk;
  Eigen::Vector2d lo = k.copy_uv.at(0), hi = lo;
  for (const Eigen::Vector2d& q : k.copy_uv) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  k.diameter = (hi - lo).norm();
  k.ok = h.ok;
  return k;
}

TEST(ProjectiveAtlas, KleinAtlasOfTheUniformizedGenusTwoSurface) {
  const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(read_mesh(test::data_path("eight.off")).mesh);
  const HyperbolicMetric metric =
      make_hyperbolic_metric(tri, HyperbolicScheme::circle_packing, uniformization_length_scale(tri));
  HyperbolicFlowOptions flow_options;
  flow_options.tolerance = 1e-12;
  const HyperbolicFlowResult flow =
      hyperbolic_flow(tri, metric, std::vector<double>(static_cast<std::size_t>(tri.n_vertices()), 0.0), flow_options);
  ASSERT_TRUE(flow.ok) << flow.message;
  const CutGraph cut = compute_cut_graph(tri);
  const HyperbolicLayout development = layout_hyperbolic_disk(tri, flow.edge_lengths, cut.is_cut_edge);
  ASSERT_TRUE(development.ok) << development.message;
  const PlanarLayout klein = klein_layout(development);
  ChartAtlasOptions o;
  o.model = MotionModel::projective;
  o.chain_motion_fitter = fit_klein_isometry;  // no singular vertex: the hyperbolic metric has no cone
  const ChartAtlas atlas = build_chart_atlas(tri, cut, klein, o);
  const AtlasVerification v = verify_chart_atlas(tri, atlas);
  double lorentz = 0;
  int projective = 0;
  for (const AtlasTransition& t : atlas.transitions) {
    // Every transition is an isometry: Lᵀ η L = η, relative to |L|² (entries grow like e^d).
    lorentz = std::max(lorentz, lorentz_defect(t.matrix) / t.matrix.squaredNorm());
    if (t.kind == TransitionKind::projective) ++projective;
  }
  EXPECT_TRUE(v.ok) << v.message;
  EXPECT_EQ(v.transition_group, "projective");
  EXPECT_GT(projective, 0);
  EXPECT_LT(v.max_transition_residual, 1e-9);
  EXPECT_LT(v.max_cocycle_residual, 1e-9);
  EXPECT_LT(v.max_chart_seam, 1e-9);
  EXPECT_LT(lorentz, 1e-11);
  EXPECT_GT(v.max_affine_fit_residual, 1e-3);
  EXPECT_EQ(v.uncovered_vertices, 0);
  EXPECT_EQ(v.uncovered_edges, 0);
  EXPECT_EQ(atlas.stats.excluded_faces, 0);
}

}  // namespace
}  // namespace msp
