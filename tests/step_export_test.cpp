// STEP and IGES export of fitted splines (io/step_writer.h, spline/spline_step_export.h): the
// hole patches are exact polynomials in the default direction mode; the STEP file read back with
// OpenCASCADE's reader evaluates, face by face, to msp's own spline and hole patches within
// 1e-9 of the bounding-box diagonal; a closed fit is one valid solid (BRepCheck_Analyzer) with no
// free edge (ShapeAnalysis_FreeBounds) whose volume and area (BRepGProp) msp's tessellations
// converge to; IGES likewise; units are recorded; and `msp fit -o x.step|x.igs` writes the files.
// Skips only when msp was built without OCCT.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/io/step_writer.h"
#include "msp/spline/scan_fit.h"
#include "msp/spline/spline_step_export.h"
#include "msp/spline/spline_tessellation.h"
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

//! Signed volume and area of a triangle mesh (divergence theorem; positive for outward normals).
std::pair<double, double> volume_area(const TriangleMesh& m) {
  double v6 = 0, area = 0;
  for (const Triangle& t : m.triangles) {
    const Vec3 &a = m.points[static_cast<std::size_t>(t[0])], &b = m.points[static_cast<std::size_t>(t[1])],
               &c = m.points[static_cast<std::size_t>(t[2])];
    v6 += a.dot(b.cross(c));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return {v6 / 6, area};
}

//! msp's own point of a written patch at (u, v): the spline or the hole patch it came from.
Vec3 own_point(const ScanFitResult& r, const SplineStepSource& src, double u, double v) {
  if (src.hole) return r.hole_fill.evaluate(src.hole_patch, src.t0 + u * (src.t1 - src.t0), v);
  const Eigen::Vector3d bary =
      src.mini < 0 ? merged_patch_barycentric(*r.powell_sabin, src.face, src.corner, u, v) : [&] {
        const std::array<Eigen::Vector3d, 3> mb = mini_triangle_barycentrics(*r.powell_sabin, src.face, src.mini);
        return Eigen::Vector3d((1 - u) * mb[0] + u * (1 - v) * mb[1] + u * v * mb[2]);
      }();
  return r.powell_sabin->evaluate(r.fit.control, src.face, bary).position;
}

//! Writes STEP and IGES, reads both back, and compares with msp's own surface: every face
//! evaluates to its spline or hole patch; OpenCASCADE finds one valid closed solid with no free
//! edge, whose volume and area converge to those of msp's tessellation as it is refined.
void round_trip(const std::string& name, const ScanFitResult& r, const test::ScratchDir& dir) {
  const SplineStepPatches sp = spline_step_patches(*r.powell_sabin, r.fit.control, r.hole_fill);
  EXPECT_EQ(sp.spline_patches, 3 * r.powell_sabin->n_domain_faces());
  EXPECT_EQ(sp.hole_patches, r.hole_fill.n_patches());
  const fs::path path = dir / (name + ".step");
  const StepWriteReport w = write_step(path, sp.patches);
  EXPECT_EQ(w.faces, static_cast<int>(sp.patches.size()));
  EXPECT_EQ(w.free_edges, 0);
  EXPECT_EQ(w.multiple_edges, 0);
  EXPECT_EQ(w.orientation_conflicts, 0);
  EXPECT_EQ(w.edges_over_tolerance, 0);
  EXPECT_LT(w.max_edge_gap, 1e-12 * w.diagonal);
  EXPECT_TRUE(w.closed);
  EXPECT_TRUE(w.solid);
  // Euler: every face has 3 proper edges and one degenerated side, each proper edge two faces.
  EXPECT_EQ(2 * w.edges, 3 * w.faces);
  EXPECT_EQ(w.degenerated_edges, w.faces);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("MANIFOLD_SOLID_BREP"), std::string::npos);
  EXPECT_NE(text.find("CLOSED_SHELL"), std::string::npos);
  EXPECT_EQ(text.find("OPEN_SHELL"), std::string::npos);

  const StepModel m = read_step_surfaces(path);
  EXPECT_EQ(m.fails, 0);
  EXPECT_GE(m.roots, 1);
  ASSERT_EQ(m.n_faces(), static_cast<int>(sp.patches.size()));
  // Match every read face to its patch by the point at (0.5, 0.5), then compare at random points.
  const double diag = sp.diagonal;
  std::vector<Vec3> centre(sp.patches.size());
  for (std::size_t p = 0; p < sp.patches.size(); ++p) centre[p] = own_point(r, sp.source[p], 0.5, 0.5);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  double spline_error = 0, hole_error = 0;
  std::vector<int> seen(sp.patches.size(), 0);
  for (int f = 0; f < m.n_faces(); ++f) {
    ASSERT_FALSE(m.poles(f).empty()) << "face " << f << " is not a B-spline surface";
    const std::array<double, 4> b = m.bounds(f);
    EXPECT_DOUBLE_EQ(b[0], 0.0);
    EXPECT_DOUBLE_EQ(b[1], 1.0);
    const Vec3 c = m.evaluate(f, 0.5, 0.5);
    std::size_t best = 0;
    for (std::size_t p = 1; p < centre.size(); ++p)
      if ((centre[p] - c).squaredNorm() < (centre[best] - c).squaredNorm()) best = p;
    ++seen[best];
    for (int s = 0; s < 4; ++s) {
      const double u = unit(rng), v = unit(rng);
      const double e = (m.evaluate(f, u, v) - own_point(r, sp.source[best], u, v)).norm() / diag;
      (sp.source[best].hole ? hole_error : spline_error) = std::max(sp.source[best].hole ? hole_error : spline_error, e);
    }
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size())) << "faces did not match patches one to one";
  EXPECT_LT(spline_error, 1e-9);  // OCCT's STEP writer prints reals with 12 significant digits
  EXPECT_LT(hole_error, 1e-9);
  EXPECT_LT(sp.hole_max_error, 1e-13);
  EXPECT_TRUE(sp.hole_exact);

  // OpenCASCADE's own checks of the solid read back, against msp's tessellations K = 8, 32.
  const CadShapeAnalysis a = m.analyse();
  EXPECT_TRUE(a.valid);
  EXPECT_EQ(a.solids, 1);
  EXPECT_EQ(a.closed_shells, 1);
  EXPECT_EQ(a.free_edges, 0);
  SplineTessellationOptions k32;
  k32.subdivisions = 32;
  const auto [v8, a8] = volume_area(r.surface.mesh);
  const auto [v32, a32] = volume_area(tessellate_spline(*r.powell_sabin, r.fit.control, &r.hole_fill, k32).mesh);
  EXPECT_GT(a.volume, 0) << "the solid is inside out";
  EXPECT_LT(std::abs(a.volume - v8), 2e-3 * a.volume) << v8 << " vs " << a.volume;
  EXPECT_LT(std::abs(a.volume - v32), 0.25 * std::abs(a.volume - v8) + 1e-9 * a.volume) << "no O(h²) convergence: " << v32;
  EXPECT_LT(std::abs(a.area - a8), 2e-3 * a.area) << a8 << " vs " << a.area;
  EXPECT_LT(std::abs(a.area - a32), 0.25 * std::abs(a.area - a8) + 1e-9 * a.area) << "no O(h²) convergence: " << a32;
  std::printf("%s: %d faces, STEP %.2f s (shell %.2f s), read %.2f s, check %.2f s; volume OCCT %.9g, tessellation K=8 %.9g, K=32 "
              "%.9g; area %.9g, %.9g, %.9g\n",
              name.c_str(), w.faces, w.build_seconds + w.write_seconds, w.build_seconds, m.read_seconds, a.seconds, a.volume, v8,
              v32, a.area, a8, a32);

  // IGES: the same solid.
  const StepWriteReport wi = write_iges(dir / (name + ".igs"), sp.patches);
  EXPECT_TRUE(wi.solid);
  const StepModel mi = read_iges_surfaces(dir / (name + ".igs"));
  EXPECT_EQ(mi.fails, 0);
  const CadShapeAnalysis ai = mi.analyse();
  EXPECT_TRUE(ai.valid);
  EXPECT_EQ(ai.faces, static_cast<int>(sp.patches.size()));
  EXPECT_EQ(ai.free_edges, 0);
  EXPECT_NEAR(ai.area, a.area, 1e-7 * a.area);
  if (ai.solids > 0) {
    EXPECT_NEAR(ai.volume, a.volume, 1e-7 * a.volume);
  }
  std::printf("%s: IGES %d faces, %d solids, read %.2f s, area %.9g\n", name.c_str(), ai.faces, ai.solids, mi.read_seconds, ai.area);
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

  // The free-edge count is real: without one patch its three proper edges are free, and the
  // shell is written open, as a surface model.
  SplineStepPatches sp = spline_step_patches(*r.powell_sabin, r.fit.control, r.hole_fill);
  sp.patches.erase(sp.patches.begin() + 100);
  const StepWriteReport w = write_step(dir / "torus-open.step", sp.patches);
  EXPECT_EQ(w.free_edges, 3);
  EXPECT_FALSE(w.closed);
  EXPECT_FALSE(w.solid);
  std::ifstream in(dir / "torus-open.step");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("OPEN_SHELL"), std::string::npos);
  EXPECT_EQ(text.find("MANIFOLD_SOLID_BREP"), std::string::npos);
  const CadShapeAnalysis a = read_step_surfaces(dir / "torus-open.step").analyse();
  EXPECT_EQ(a.solids, 0);
  EXPECT_EQ(a.free_edges, 3);

  // Without merging: six Bézier patches per face, the same surface (area and volume to 1e-7).
  SplineStepOptions six;
  six.merge_patches = false;
  const SplineStepPatches sp6 = spline_step_patches(*r.powell_sabin, r.fit.control, r.hole_fill, six);
  EXPECT_EQ(sp6.patches.size(), 6 * static_cast<std::size_t>(r.powell_sabin->n_domain_faces()));
  const StepWriteReport w6 = write_step(dir / "torus-six.step", sp6.patches);
  EXPECT_TRUE(w6.solid);
  const CadShapeAnalysis a6 = read_step_surfaces(dir / "torus-six.step").analyse();
  const CadShapeAnalysis a3 = read_step_surfaces(dir / "torus.step").analyse();
  EXPECT_TRUE(a6.valid);
  EXPECT_NEAR(a6.area, a3.area, 1e-7 * a3.area);  // BRepGProp integrates to a relative 1e-8
  EXPECT_NEAR(a6.volume, a3.volume, 1e-7 * a3.volume);
}

// The unit is recorded, the coordinates unchanged: read back in the same unit the poles are the
// written ones; in millimetres they are scaled by the unit's size in mm (OCCT's reader converts).
TEST(StepExport, UnitsAreRecorded) {
  if (!step_support_available()) GTEST_SKIP() << "built without OpenCASCADE";
  test::ScratchDir dir;
  const StepPatch quad{1, 1, {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(1, 1, 0.5)}};
  const std::vector<std::pair<LengthUnit, std::string>> units = {
      {LengthUnit::mm, "SI_UNIT(.MILLI.,.METRE.)"}, {LengthUnit::cm, "SI_UNIT(.CENTI.,.METRE.)"},
      {LengthUnit::m, "SI_UNIT($,.METRE.)"}, {LengthUnit::inch, "'INCH'"}};
  for (const auto& [unit, entity] : units) {
    StepWriteOptions o;
    o.unit = unit;
    const std::string name = length_unit_name(unit);
    write_step(dir / (name + ".step"), {quad}, o);
    std::ifstream in(dir / (name + ".step"));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(entity), std::string::npos) << name << ": no " << entity;
    EXPECT_NE(text.find("OPEN_SHELL"), std::string::npos);
    const double mm = metres_per_unit(unit) * 1000;
    for (const auto& [read_unit, scale] : {std::pair{unit, 1.0}, std::pair{LengthUnit::mm, mm}}) {
      const Vec3 p = read_step_surfaces(dir / (name + ".step"), read_unit).evaluate(0, 1, 1);
      EXPECT_LT((p - scale * Vec3(1, 1, 0.5)).norm(), 1e-9 * scale) << name << " read in " << length_unit_name(read_unit);
    }
    write_iges(dir / (name + ".igs"), {quad}, o);
    const Vec3 q = read_iges_surfaces(dir / (name + ".igs"), LengthUnit::mm).evaluate(0, 1, 1);
    EXPECT_LT((q - mm * Vec3(1, 1, 0.5)).norm(), 1e-9 * mm) << name << " (IGES)";
  }
  EXPECT_EQ(parse_length_unit("in"), LengthUnit::inch);
  EXPECT_THROW(parse_length_unit("ft"), InvalidInput);
}

TEST(StepExport, CommandWritesStep) {
  if (!step_support_available()) GTEST_SKIP() << "built without OpenCASCADE";
  test::ScratchDir dir;
  const fs::path step = dir / "x.step", json = dir / "x.json";
  const test::CommandResult c =
      test::run_msp("fit '" + test::data_path("torus.obj") + "' -q --no-baseline --domain-vertices 300 -o '" +
                    step.string() + "' --units in --json '" + json.string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  std::ifstream in(step);
  std::string head(12, '\0');
  in.read(head.data(), 12);
  EXPECT_EQ(head, "ISO-10303-21");
  const nlohmann::json j = test::load_json(json);
  ASSERT_TRUE(j.contains("step"));
  EXPECT_EQ(j["step"]["free_edges"].get<int>(), 0);
  EXPECT_TRUE(j["step"]["solid"].get<bool>());
  EXPECT_EQ(j["step"]["units"], "in");
  EXPECT_EQ(j["units"], "in");
  EXPECT_EQ(j["step"]["faces"].get<int>(), 3 * j["domain_faces"].get<int>());
  // IGES by the extension, a solid too.
  const fs::path igs = dir / "x.igs";
  const test::CommandResult ci = test::run_msp("fit '" + test::data_path("torus.obj") +
                                               "' -q --no-baseline --domain-vertices 300 -o '" + igs.string() + "' --json '" +
                                               json.string() + "'");
  ASSERT_EQ(ci.exit_code, 0) << ci.output;
  const nlohmann::json ji = test::load_json(json);
  ASSERT_TRUE(ji.contains("iges"));
  EXPECT_TRUE(ji["iges"]["solid"].get<bool>());
  EXPECT_EQ(ji["iges"]["units"], "mm");
  EXPECT_EQ(read_iges_surfaces(igs).n_faces(), ji["iges"]["faces"].get<int>());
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
