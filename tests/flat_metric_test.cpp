// Flat metrics on real and generated surfaces, checked against mathematics: Gauss-Bonnet,
// flatness at every non-singular vertex, the cone angle 2π(2g − 1), the annulus modulus
// e^{-h/r} of a cylinder under the uniform flat metric, equal lengths of straight boundaries.
#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/metric/flat_metric.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

TriangleMesh data_mesh(const std::string& name) { return read_mesh(test::data_path(name)).mesh; }

FlatMetricResult flat(const TriangleMesh& mesh, BoundaryMode mode = BoundaryMode::free) {
  FlatMetricOptions o;
  o.boundary = mode;
  return compute_flat_metric(mesh, o);
}

void expect_flat_except_cones(const FlatMetricResult& r) {
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.max_curvature_error, 1e-10);
  EXPECT_LT(std::abs(r.gauss_bonnet_residual), 1e-9);
  const std::vector<double> k = r.flow.triangulation.curvatures();
  for (std::size_t v = 0; v < k.size(); ++v) {
    const bool held = !r.fixed_vertices.empty() && r.fixed_vertices[v];
    if (!held) {
      ASSERT_NEAR(k[v], r.target_curvature[v], 1e-10) << "vertex " << v;
    }
  }
}

TEST(FlatMetric, ToriAreFlatWithoutSingularity) {
  for (const TriangleMesh& m : {test::make_torus(40, 20), data_mesh("torus.obj"), data_mesh("knot.obj"), data_mesh("kitten.nf20k.off")}) {
    const FlatMetricResult r = flat(m);
    EXPECT_TRUE(r.singular_vertices.empty());
    EXPECT_EQ(r.genus, 1);
    expect_flat_except_cones(r);
    for (double k : r.target_curvature) EXPECT_EQ(k, 0.0);
  }
}

TEST(FlatMetric, GenusTwoHasOneConeOfAngleSixPi) {
  for (const char* name : {"eight.off", "skull_low_resolution.obj"}) {
    SCOPED_TRACE(name);
    const FlatMetricResult r = flat(data_mesh(name));
    ASSERT_EQ(r.singular_vertices.size(), 1u);
    const SingularVertexReport& s = r.singular_vertices[0];
    EXPECT_GE(s.valence_after, 8) << "valence >= 4g";
    EXPECT_DOUBLE_EQ(s.target_curvature, -4 * pi);
    expect_flat_except_cones(r);
    const double cone_angle = r.flow.triangulation.angle_sums()[static_cast<std::size_t>(s.vertex)];
    EXPECT_NEAR(cone_angle, 2 * pi * (2 * 2 - 1), 1e-10);
  }
}

TEST(FlatMetric, GenusZeroDropsTheStarOfTheSingularVertex) {
  const TriangleMesh spot = data_mesh("spot.obj");
  const FlatMetricResult r = flat(spot);
  ASSERT_EQ(r.singular_vertices.size(), 1u);
  EXPECT_TRUE(r.singular_vertices[0].star_removed);
  EXPECT_TRUE(r.connectivity_changed);
  EXPECT_EQ(r.mesh.n_vertices(), spot.n_vertices() - 1);
  EXPECT_EQ(r.flow.triangulation.euler_characteristic(), 1);
  expect_flat_except_cones(r);
}

TEST(FlatMetric, OpenSurfacesInEveryBoundaryMode) {
  for (const char* name : {"demosthenes-low-res.obj", "eight.hole.off", "plane_holes.obj"})
    for (BoundaryMode mode : {BoundaryMode::free, BoundaryMode::fixed, BoundaryMode::circle}) {
      SCOPED_TRACE(std::string(name) + " " + to_string(mode));
      const FlatMetricResult r = flat(data_mesh(name), mode);
      EXPECT_TRUE(r.singular_vertices.empty());
      expect_flat_except_cones(r);
    }
}

//! Relative error of the conformal modulus h/r of a cylinder (n around, m along) computed from
//! the uniform flat metric: a cylinder of radius r and height h is conformal to the annulus of
//! radius ratio e^{-h/r}; the polygonal cylinder's circumference is 2 n r sin(π/n).
double cylinder_modulus_error(int n, int m, CircleSolver solver = CircleSolver::newton) {
  const double r = 1.0, h = 2.0;
  FlatMetricOptions o;
  o.boundary = BoundaryMode::circle;
  o.circle_solver = solver;
  const FlatMetricResult res = compute_flat_metric(test::make_cylinder(n, m, r, h), o);
  expect_flat_except_cones(res);
  const auto loops = boundary_loops(res.flow.triangulation);
  EXPECT_EQ(loops.size(), 2u);
  const double a = loop_length(res.flow.triangulation, loops[0]), b = loop_length(res.flow.triangulation, loops[1]);
  const double modulus = -std::log(std::min(a, b) / std::max(a, b));
  const double exact = h / (n * std::sin(pi / n) * r / pi);
  return modulus / exact - 1;
}

TEST(FlatMetric, NewtonConvergesQuadratically) {
  // Once the error is below 0.1, each step squares it (up to a constant), until the rounding
  // floor (~1e-13) is reached: e_{k+1} <= 10 e_k^2.
  const std::vector<std::pair<std::string, TriangleMesh>> cases{
      {"torus.obj", data_mesh("torus.obj")},
      {"eight.off (genus 2)", data_mesh("eight.off")},
      {"skull_low_resolution.obj (genus 2)", data_mesh("skull_low_resolution.obj")},
      {"generated genus 3", test::make_genus_surface(3)},
      {"demosthenes (disk, free boundary)", data_mesh("demosthenes-low-res.obj")},
      {"eight.hole.off (genus 2, 1 loop)", data_mesh("eight.hole.off")}};
  for (const auto& [name, mesh] : cases) {
    SCOPED_TRACE(name);
    const FlatMetricResult r = flat(mesh);
    expect_flat_except_cones(r);
    const std::vector<double>& e = r.flow.error_history;
    EXPECT_LE(r.total_iterations, 15);
    int quadratic_steps = 0;
    for (std::size_t k = 0; k + 1 < e.size(); ++k)
      if (e[k] < 1e-1 && e[k + 1] > 1e-13) {
        EXPECT_LE(e[k + 1], 10 * e[k] * e[k]) << "step " << k;
        ++quadratic_steps;
      }
    EXPECT_GE(quadratic_steps, 1);
  }
}

TEST(FlatMetric, CylinderUniformFlatMetricIsTheAnalyticAnnulus) {
  // Second-order convergence to the analytic modulus.
  const double coarse = cylinder_modulus_error(100, 25), fine = cylinder_modulus_error(200, 50);
  EXPECT_LT(std::abs(fine), 1.2e-4) << "0.01% of the modulus at 20k faces";
  EXPECT_GT(coarse / fine, 3.5) << "error falls as h^2";
  EXPECT_LT(coarse / fine, 4.5);
  EXPECT_NEAR(cylinder_modulus_error(100, 25, CircleSolver::fixed_point), coarse, 1e-9)
      << "the paper's fixed-point iteration reaches the same metric here";
}

TEST(FlatMetric, StraightBoundariesOfACylinderAreParallelGeodesics) {
  const FlatMetricResult res = flat(test::make_cylinder(60, 20, 1.0, 1.5), BoundaryMode::straight);
  expect_flat_except_cones(res);
  const auto loops = boundary_loops(res.flow.triangulation);
  ASSERT_EQ(loops.size(), 2u);
  const double a = loop_length(res.flow.triangulation, loops[0]), b = loop_length(res.flow.triangulation, loops[1]);
  EXPECT_NEAR(a / b, 1.0, 1e-9) << "both boundaries are closed geodesics of the flat cylinder";
  EXPECT_THROW(flat(test::make_disk(4, 12), BoundaryMode::straight), InvalidInput) << "a disk has chi = 1";
}

TEST(FlatMetric, HighGenusSingleConeAndTheDynamicRange) {
  for (int g = 2; g <= 8; ++g) {
    SCOPED_TRACE("genus " + std::to_string(g));
    const FlatMetricResult r = flat(test::make_genus_surface(g));
    ASSERT_EQ(r.singular_vertices.size(), 1u);
    expect_flat_except_cones(r);
  }
}

TEST(FlatMetric, BeyondGenusEightFailuresAreReportedNotHidden) {
  // Energy rounding blocks the line search at high genus, or the Delaunay flips reach their cap.
  // Whatever happens, the result must say so (no exception): never a "converged" above the
  // tolerance, never a non-finite number.
  for (int g : {12, 16, 24}) {
    SCOPED_TRACE("genus " + std::to_string(g));
    const FlatMetricResult r = flat(test::make_genus_surface(g));
    EXPECT_TRUE(std::isfinite(r.max_curvature_error));
    EXPECT_EQ(r.ok, r.max_curvature_error < 1e-10);
    if (!r.ok) {
      EXPECT_FALSE(r.message.empty());
    }
    if (r.flow.stop == RicciFlowStop::flip_limit) {
      EXPECT_FALSE(r.ok);
      EXPECT_NE(r.message.find("flip"), std::string::npos) << r.message;
    }
  }
}

TEST(FlatMetricCorpus, EverySharedMeshConverges) {
  // The default flat metric of every mesh of the shared corpus (repaired where the manifest
  // lists repairable defects); the beetle, repaired with every component kept (the library
  // default), is refused for having several.
  const auto dir = test::corpus_dir();
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".md") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const TriangleMesh mesh = repair_mesh(read_mesh(entry.path().string()).mesh).mesh;
    if (entry.path().filename() == "beetle.obj") {
      EXPECT_THROW(flat(mesh), InvalidInput);
      continue;
    }
    const FlatMetricResult r = flat(mesh);
    expect_flat_except_cones(r);
    ASSERT_EQ(r.singular_vertices.size(), r.boundary_loops == 0 && r.genus != 1 ? 1u : 0u);
    if (r.boundary_loops == 0 && r.genus >= 2) {  // the cone angle 2π(2g − 1)
      const int v = r.singular_vertices[0].vertex;
      EXPECT_NEAR(r.flow.triangulation.angle_sums()[static_cast<std::size_t>(v)], 2 * pi * (2 * r.genus - 1), 1e-10);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 19);
}

TEST(FlatMetricCorpus, EverySharedOpenMeshInTheFixedAndCircleModes) {
  const auto dir = test::corpus_dir();
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".md" || entry.path().filename() == "beetle.obj") continue;
    const TriangleMesh mesh = repair_mesh(read_mesh(entry.path().string()).mesh).mesh;
    if (compute_topology(mesh).boundary_loops.empty()) continue;
    for (BoundaryMode mode : {BoundaryMode::fixed, BoundaryMode::circle}) {
      SCOPED_TRACE(entry.path().filename().string() + " " + to_string(mode));
      expect_flat_except_cones(flat(mesh, mode));
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6) << "camelhead, demosthenes, stanford-bunny, plane_holes, eight.hole, lionstatue";
}

TEST(FlatMetric, BadInputIsAClearError) {
  // Non-manifold: three faces on one edge.
  TriangleMesh book;
  book.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  book.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  EXPECT_THROW(flat(book), InvalidInput);
  // A tetrahedron is too coarse for the single-point construction.
  TriangleMesh tet;
  tet.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  try {
    flat(tet);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("too coarse"), std::string::npos) << e.what();
  }
  // No cone on a closed genus-2 surface, and cones violating Gauss-Bonnet.
  FlatMetricOptions none;
  none.cones = ConeMode::none;
  EXPECT_THROW(compute_flat_metric(test::make_genus_surface(2), none), InvalidInput);
  FlatMetricOptions user;
  user.cones = ConeMode::user;
  user.user_cones = {{0, -2 * pi}};
  EXPECT_THROW(compute_flat_metric(test::make_genus_surface(2), user), InvalidInput);
  FlatMetricOptions forced;
  forced.singular_vertex = 1 << 20;
  EXPECT_THROW(compute_flat_metric(test::make_genus_surface(2), forced), InvalidInput);
}

TEST(FlatMetric, ThurstonConditionIsCheckedButFlipsReachTheSameCones) {
  // A cone of angle 7π at a valence-6 vertex of a torus (three cones of curvature 5π/3
  // balance it): no circle packing on this triangulation reaches it (Σ(π − Φ) ≤ 6π), vertex
  // scaling with flips does.
  FlatMetricOptions o;
  o.cones = ConeMode::user;
  o.user_cones = {{100, -5 * pi}, {3, 5 * pi / 3}, {200, 5 * pi / 3}, {300, 5 * pi / 3}};
  const TriangleMesh torus = test::make_torus(30, 15);
  const FlatMetricResult r = compute_flat_metric(torus, o);
  expect_flat_except_cones(r);
  EXPECT_NEAR(r.flow.triangulation.angle_sums()[100], 7 * pi, 1e-10);
  o.scheme = ConformalScheme::thurston;
  try {
    compute_flat_metric(torus, o);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 100"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Thurston's condition"), std::string::npos) << e.what();
  }
}

TEST(FlatMetric, UserConesOnATorus) {
  // Two cones of curvature ±π/2 on a torus: admissible (angles 3π/2, 5π/2), Gauss-Bonnet 0.
  FlatMetricOptions o;
  o.cones = ConeMode::user;
  o.user_cones = {{3, pi / 2}, {100, -pi / 2}};
  const FlatMetricResult r = compute_flat_metric(test::make_torus(30, 15), o);
  expect_flat_except_cones(r);
  EXPECT_EQ(r.singular_vertices.size(), 2u);
}

}  // namespace
}  // namespace msp
