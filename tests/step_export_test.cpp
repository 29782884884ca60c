// STEP export of fitted splines (io/step_writer.h, spline/spline_step_export.h): the hole
// patches are exact polynomials in the default direction mode; the STEP file read back with
// OpenCASCADE's reader evaluates, face by face, to msp's own spline and hole patches within
// 1e-9 of the bounding-box diagonal; sewing leaves no free edge on closed models; and
// `msp fit -o x.step` writes an ISO-10303-21 file. Skips only when msp was built without OCCT.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/io/step_writer.h"
#include "msp/spline/scan_fit.h"
#include "msp/spline/spline_step_export.h"
#include "test_support.h"

namespace msp {
namespace {

namespace fs = std::filesystem;

ScanFitResult fit(const std::string& name) {
  ScanFitOptions o;
  o.baseline = false;
  o.domain_vertices = 300;
  return fit_scan(read_mesh(test::data_path(name)).mesh, o);
}

Vec3 centroid(const std::vector<Vec3>& p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : p) c += x;
  return c / static_cast<double>(p.size());
}

//! Writes, reads back and compares.
void round_trip(const std::string& name, const ScanFitResult& r, const test::ScratchDir& dir) {
  const SplineStepPatches sp = spline_step_patches(*r.powell_sabin, r.fit.control, r.hole_fill);
  EXPECT_EQ(sp.spline_patches, 6 * r.powell_sabin->n_domain_faces());
  EXPECT_EQ(sp.hole_patches, 2 * r.hole_fill.n_patches());
  const fs::path path = dir / (name + ".step");
  const StepWriteReport w = write_step(path, sp.patches);
  const StepModel m = read_step_surfaces(path);
  EXPECT_EQ(m.fails, 0);
  EXPECT_GE(m.roots, 1);
  EXPECT_EQ(m.n_faces(), static_cast<int>(sp.patches.size()));
  EXPECT_EQ(w.faces, static_cast<int>(sp.patches.size()));
  EXPECT_EQ(w.free_edges, 0);
  EXPECT_EQ(w.multiple_edges, 0);
  EXPECT_EQ(w.shells, 1);

  // Match every read face to its patch by the centroid of its poles, then check the poles.
  std::vector<Vec3> written(sp.patches.size());
  for (std::size_t p = 0; p < sp.patches.size(); ++p) written[p] = centroid(sp.patches[p].points);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  const double diag = sp.diagonal;
  double pole_error = 0, spline_error = 0, hole_error = 0;
  int evaluated = 0;
  std::vector<int> seen(sp.patches.size(), 0);
  for (int f = 0; f < m.n_faces(); ++f) {
    int du = 0, dv = 0;
    const std::vector<Vec3> poles = m.poles(f, &du, &dv);
    ASSERT_FALSE(poles.empty()) << "face " << f << " is not a B-spline surface";
    const Vec3 c = centroid(poles);
    std::size_t best = 0;
    for (std::size_t p = 1; p < written.size(); ++p)
      if ((written[p] - c).squaredNorm() < (written[best] - c).squaredNorm()) best = p;
    ++seen[best];
    const StepPatch& sp_patch = sp.patches[best];
    ASSERT_EQ(du, sp_patch.degree_u);
    ASSERT_EQ(dv, sp_patch.degree_v);
    for (std::size_t k = 0; k < poles.size(); ++k)
      pole_error = std::max(pole_error, (poles[k] - sp_patch.points[k]).norm() / diag);
    const std::array<double, 4> b = m.bounds(f);
    EXPECT_DOUBLE_EQ(b[0], 0.0);
    EXPECT_DOUBLE_EQ(b[1], 1.0);
    const SplineStepSource& src = sp.source[best];
    for (int s = 0; s < 4; ++s, ++evaluated) {
      const double u = unit(rng), v = unit(rng);
      const Vec3 occt = m.evaluate(f, u, v);
      if (src.hole) {
        const Vec3 own = r.hole_fill.evaluate(src.hole_patch, src.t0 + u * (src.t1 - src.t0), v);
        hole_error = std::max(hole_error, (occt - own).norm() / diag);
      } else {
        const std::array<Eigen::Vector3d, 3> mb = mini_triangle_barycentrics(*r.powell_sabin, src.face, src.mini);
        const Eigen::Vector3d bary = (1 - u) * mb[0] + u * (1 - v) * mb[1] + u * v * mb[2];
        const Vec3 own = r.powell_sabin->evaluate(r.fit.control, src.face, bary).position;
        spline_error = std::max(spline_error, (occt - own).norm() / diag);
      }
    }
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()))
      << "faces did not match patches one to one";
  EXPECT_LT(pole_error, 1e-12);  // OCCT's STEP writer prints reals with 12 significant digits
  EXPECT_LT(spline_error, 1e-9);
  EXPECT_LT(hole_error, 1e-9);
  EXPECT_LT(sp.hole_max_error, 1e-13);
  EXPECT_TRUE(sp.hole_exact);
}

TEST(StepExport, Genus2EightRoundTrip) {
  if (!step_support_available()) GTEST_SKIP() << "built without OpenCASCADE";
  const ScanFitResult r = fit("eight.off");
  ASSERT_FALSE(r.hole.empty());
  ASSERT_EQ(r.hole_fill.direction, HoleDirection::chart_linear);
  test::ScratchDir dir;
  round_trip("eight", r, dir);

  // The other direction modes are not polynomial: exported approximately, error measured.
  const HoleFill tp = build_hole_fill(*r.powell_sabin, r.fit.control, r.hole, {HoleDirection::tangent_projection, 16});
  const SplineStepPatches approx = spline_step_patches(*r.powell_sabin, r.fit.control, tp);
  EXPECT_FALSE(approx.hole_exact);
  EXPECT_GT(approx.hole_max_error, 0);
}

TEST(StepExport, TorusRoundTrip) {
  if (!step_support_available()) GTEST_SKIP() << "built without OpenCASCADE";
  const ScanFitResult r = fit("torus.obj");
  ASSERT_TRUE(r.hole.empty());
  test::ScratchDir dir;
  round_trip("torus", r, dir);

  // The free-edge count is real: without one mini-triangle its three edges are free.
  SplineStepPatches sp = spline_step_patches(*r.powell_sabin, r.fit.control, r.hole_fill);
  sp.patches.erase(sp.patches.begin() + 100);
  EXPECT_EQ(write_step(dir / "torus-open.step", sp.patches).free_edges, 3);
}

TEST(StepExport, CommandWritesStep) {
  if (!step_support_available()) GTEST_SKIP() << "built without OpenCASCADE";
  test::ScratchDir dir;
  const fs::path step = dir / "x.step", json = dir / "x.json";
  const test::CommandResult c =
      test::run_msp("fit '" + test::data_path("torus.obj") + "' -q --no-baseline --domain-vertices 300 -o '" +
                    step.string() + "' --json '" + json.string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  std::ifstream in(step);
  std::string head(12, '\0');
  in.read(head.data(), 12);
  EXPECT_EQ(head, "ISO-10303-21");
  const nlohmann::json j = test::load_json(json);
  ASSERT_TRUE(j.contains("step"));
  EXPECT_EQ(j["step"]["free_edges"].get<int>(), 0);
  EXPECT_EQ(j["step"]["faces"].get<int>(), 6 * j["domain_faces"].get<int>());
  for (const fs::directory_entry& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".msp-tmp-"), std::string::npos) << "temporary left: " << e.path();
}

// DMS pieces are polynomial on the cells of their knot segments, not on the faces: each face is
// interpolated (degree 6) and marked approximate with its measured error; the patches share their
// edge nodes, so the shell sews with no free edge, and the file reads back without failures. The
// error is reported, not bounded: the fitted surface bends within the knot clouds' radius around each vertex, a scale a degree-6
// patch per face does not resolve (spline/spline_step_export.h, README "Schemes").
TEST(StepExport, DmsIsInterpolatedAndMeasured) {
  if (!step_support_available()) GTEST_SKIP() << "built without OpenCASCADE";
  for (const char* mesh : {"kitten.nf20k.off", "skull_low_resolution.obj"}) {
    ScanFitOptions o;
    o.baseline = false;
    o.scheme = SplineScheme::dms;
    o.domain_vertices = 300;
    const ScanFitResult r = fit_scan(read_mesh(test::data_path(mesh)).mesh, o);
    ASSERT_TRUE(r.ok) << r.message;
    const SplineStepPatches sp = spline_step_patches(*r.spline, r.fit.control, r.hole_fill);
    EXPECT_FALSE(sp.spline_exact);
    EXPECT_EQ(sp.spline_patches, r.domain_faces);
    EXPECT_EQ(sp.hole_patches, r.hole_fill.n_patches());  // one piece each, sharing the face patches' edge nodes
    EXPECT_GT(sp.spline_max_error, 0);  // measured, marked approximate; no bound (see spline_step_export.h)
    test::ScratchDir dir;
    const StepWriteReport w = write_step(dir / "dms.step", sp.patches);
    EXPECT_EQ(w.free_edges, 0);
    EXPECT_EQ(w.shells, 1);
    const StepModel m = read_step_surfaces(dir / "dms.step");
    EXPECT_EQ(m.fails, 0);
    EXPECT_EQ(m.n_faces(), static_cast<int>(sp.patches.size()));
  }
}

TEST(StepExport, RejectsBadPatches) {
  test::ScratchDir dir;
  EXPECT_THROW(write_step(dir / "a.step", {}), InvalidInput);
  EXPECT_THROW(write_step(dir / "a.step", {StepPatch{2, 2, std::vector<Vec3>(8)}}), InvalidInput);
  if (!step_support_available()) {
    EXPECT_THROW(write_step(dir / "a.step", {StepPatch{1, 1, std::vector<Vec3>(4, Vec3::Zero())}}), IOError);
    EXPECT_THROW(read_step_surfaces(dir / "a.step"), IOError);
  } else {
    EXPECT_THROW(read_step_surfaces(dir / "missing.step"), IOError);
  }
  EXPECT_FALSE(fs::exists(dir / "a.step"));
}

}  // namespace
}  // namespace msp
