// msp signature MESH [--json FILE] [--tol T] [--max-iterations N] [--singular-vertex I] [--repair] [-q]
#include <chrono>
#include <complex>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/load_mesh.h"
#include "msp/atlas/flat/conformal_signature.h"
#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"

namespace msp::cli {

namespace {

struct SignatureCommandOptions {
  std::string mesh, format, json;
  double tolerance = 1e-10;
  int max_iterations = 200;
  int singular_vertex = -1;
  RepairChoice repair;
  CommonOptions common;
};

nlohmann::json point(std::complex<double> z) { return nlohmann::json::array({z.real(), z.imag()}); }

void add_torus(const ConformalSignature& s, nlohmann::json& j) {
  const LatticeModulus& m = s.lattice;
  j["modulus_re"] = m.tau.real();
  j["modulus_im"] = m.tau.imag();
  j["generators"] = {point(m.omega1), point(m.omega2)};
  j["reduced_generators"] = {point(m.reduced1), point(m.reduced2)};
  j["reduction_matrix"] = m.integer_matrix;
  j["translations"] = s.translations;
  j["max_translation_angle"] = s.max_translation_angle;
}

void add_circle_domain(const ConformalSignature& s, nlohmann::json& j) {
  j["circles"] = nlohmann::json::array();
  for (const SignatureCircle& c : s.circles)
    j["circles"].push_back({{"center", point(c.circle.center)},
                            {"radius", c.circle.radius},
                            {"boundary_loop", c.boundary_loop},
                            {"multiplicity", c.multiplicity},
                            {"boundary_vertices", c.vertices.size()},
                            {"layout_center", point(c.layout_circle.center)},
                            {"layout_radius", c.layout_circle.radius},
                            {"fit_residual", c.fit_residual}});
  if (s.annulus_radius_ratio) j["annulus_radius_ratio"] = *s.annulus_radius_ratio;
  j["normalization"] = {{"a", point(s.normalization.a)}, {"theta", s.normalization.theta}};
  j["max_copy_mismatch"] = s.max_copy_mismatch;
  j["max_circle_fit_residual"] = s.max_circle_fit_residual;
}

void add_polygon(const ConformalSignature& s, nlohmann::json& j) {
  const FundamentalPolygon& p = s.polygon;
  j["sides"] = nlohmann::json::array();
  for (const PolygonSide& side : p.sides)
    j["sides"].push_back({{"letter", side.letter}, {"length", side.length}, {"angle", side.angle}});
  j["corner_angles"] = p.corner_angles;
  j["corner_angle_sum"] = p.angle_sum;
  j["polygon_closure_residual"] = p.closure_residual;
  j["pair_length_mismatch"] = p.pair_length_mismatch;
}

nlohmann::json report_json(const SignatureCommandOptions& o, const ConformalSignature& s, double read_seconds) {
  const FlatMetricResult& r = s.metric;
  nlohmann::json j;
  j["mesh"] = o.mesh;
  j["type"] = to_string(s.type);
  j["converged"] = s.metric.ok;
  j["computed"] = s.ok;
  j["message"] = s.message;
  j["genus"] = s.genus;
  j["boundary_loops"] = s.boundary_loops;
  j["euler_characteristic"] = r.euler_characteristic;
  j["boundary_mode"] = s.boundary_loops > 0 ? "circle" : "none";
  j["tolerance"] = o.tolerance;
  j["iterations"] = r.total_iterations;
  j["max_curvature_error"] = r.max_curvature_error;
  j["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
  j["faces"] = r.mesh.n_faces();
  j["singular_vertex"] =
      r.singular_vertices.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.singular_vertices[0].vertex);
  if (s.ok && s.type != SignatureType::disk && s.type != SignatureType::sphere) {
    j["cut_loops"] = s.cut.loops.size();
    j["layout"] = {{"max_relative_edge_error", s.layout.max_relative_edge_error},
                   {"flipped_triangles", s.layout.flipped_triangles},
                   {"diameter", s.layout.diameter}};
    j["deck_residual"] = s.deck.max_residual;
    if (s.deck.relation_checked) j["relation_residual"] = s.deck.relation_residual;
  }
  if (s.ok) {
    if (s.type == SignatureType::torus) add_torus(s, j);
    if (s.type == SignatureType::circle_domain) add_circle_domain(s, j);
    if (s.type == SignatureType::polygon) add_polygon(s, j);
  }
  const ConformalSignatureTimings& t = s.timings;
  j["timings_s"] = {{"read", read_seconds},
                    {"metric", t.metric},
                    {"cut", t.cut},
                    {"layout", t.layout},
                    {"deck", t.deck},
                    {"signature", t.signature},
                    {"total", t.total + read_seconds}};
  return j;
}

std::string summary(const ConformalSignature& s) {
  char buf[256];
  if (!s.ok) return std::string(to_string(s.type)) + ", no signature: " + s.message;
  switch (s.type) {
    case SignatureType::torus:
      std::snprintf(buf, sizeof buf, "torus, modulus tau = %.9g %+.9g i", s.lattice.tau.real(), s.lattice.tau.imag());
      return buf;
    case SignatureType::circle_domain:
      if (s.annulus_radius_ratio) {
        std::snprintf(buf, sizeof buf, "circle domain (annulus), radius ratio %.9g", *s.annulus_radius_ratio);
      } else {
        std::snprintf(buf, sizeof buf, "circle domain, %zu circles (max fit residual %.2g)", s.circles.size(),
                      s.max_circle_fit_residual);
      }
      return buf;
    case SignatureType::polygon:
      std::snprintf(buf, sizeof buf, "fundamental polygon, %zu sides, corner angles sum %.9g pi",
                    s.polygon.sides.size(), s.polygon.angle_sum / std::numbers::pi);
      return buf;
    case SignatureType::disk:
    case SignatureType::sphere:
      break;
  }
  return std::string(to_string(s.type)) + ", conformally trivial";
}

int run_signature(const SignatureCommandOptions& o, const CLI::App& sub) {
  RunContext ctx("signature", o.common, o.json);
  Progress& progress = ctx.progress();
  const auto t0 = std::chrono::steady_clock::now();
  const TriangleMesh mesh = load_surface(o.mesh, o.format, o.repair, ctx, "signature").mesh;
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  ConformalSignatureOptions so;
  so.flow.tolerance = o.tolerance;
  so.flow.max_iterations = o.max_iterations;
  so.flow.progress = &progress;
  if (o.singular_vertex >= 0) so.singular_vertex = o.singular_vertex;
  const ConformalSignature s = compute_conformal_signature(mesh, so);
  if (s.genus < 2 || s.boundary_loops > 0)
    ctx.warn_ignored(sub, "--singular-vertex", "it applies to closed surfaces of genus >= 2 only");

  std::printf("%s: genus %d, %d boundary loop%s: %s%s\n", o.mesh.c_str(), s.genus, s.boundary_loops,
              s.boundary_loops == 1 ? "" : "s", summary(s).c_str(), s.metric.ok ? "" : " (metric NOT converged)");
  if (!s.metric.ok) std::fprintf(stderr, "msp signature: %s: %s\n", o.mesh.c_str(), s.message.c_str());
  ctx.write_report(report_json(o, s, read_seconds));
  return s.ok ? exit_code::success : exit_code::solver_failed;
}

}  // namespace

Command add_signature_command(CLI::App& app) {
  auto o = std::make_shared<SignatureCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "signature",
      "Conformal signature: the modulus of a torus, the normalised circle domain of a genus-0 surface "
      "with boundaries, or the fundamental polygon's sides and angles");
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl; - reads standard input, with --format)")->required();
  add_stdin_format(sub, o->format);
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  sub->add_option("--tol", o->tolerance, "Flat metric: stop when max |K - K_target| is below this (radians)")
      ->check(positive_number());
  sub->add_option("--max-iterations", o->max_iterations, "Iteration budget per flow")->check(integer_range(1, 100000000));
  sub->add_option("--singular-vertex", o->singular_vertex, "Closed genus >= 2: vertex to carry the cone")
      ->check(integer_range(0, 2147483647));
  add_repair_options(sub, o->repair, "largest");
  add_common_options(sub, o->common);
  sub->footer(
      "Open surfaces get the uniform flat metric (every boundary a circle), closed ones the flat metric with "
      "one cone (none for tori).\nExit status: 0 done; 5 the metric did not converge or the signature could "
      "not be computed (the report is still written); 3 file errors; 4 unusable mesh; 2 bad command line.");
  return {sub, [o, sub] { return run_signature(*o, *sub); }};
}

}  // namespace msp::cli
