#include "msp/spline/spline_gltf_scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "msp/core/errors.h"
#include "msp/spline/dms_space.h"

namespace msp {

std::vector<std::pair<double, Eigen::Vector3d>> deviation_colour_stops() {
  return {{0.0, Eigen::Vector3d(0.05, 0.15, 0.85)},
          {1.0 / 3, Eigen::Vector3d(0.10, 0.75, 0.25)},
          {2.0 / 3, Eigen::Vector3d(0.95, 0.85, 0.05)},
          {1.0, Eigen::Vector3d(0.85, 0.08, 0.08)}};
}

Eigen::Vector3d deviation_colour_srgb(double x) {
  static const std::vector<std::pair<double, Eigen::Vector3d>> stops = deviation_colour_stops();
  x = std::clamp(x, 0.0, 1.0);
  const double s = 3 * x;
  const int k = std::min(2, static_cast<int>(s));
  return (1 - (s - k)) * stops[static_cast<std::size_t>(k)].second + (s - k) * stops[static_cast<std::size_t>(k + 1)].second;
}

Eigen::Vector3d deviation_colour(double x) { return srgb_to_linear(deviation_colour_srgb(x)); }

namespace {
//! The colour scale for the mesh's extras (documented in spline_gltf_scene.h and docs/cli.md).
std::string colour_scale_json(double colour_max) {
  nlohmann::json ramp = nlohmann::json::array();
  for (const auto& [at, c] : deviation_colour_stops()) ramp.push_back({{"at", at}, {"srgb", {c.x(), c.y(), c.z()}}});
  const nlohmann::json scale{{"attribute", "_DEVIATION"},
                             {"min", 0.0},
                             {"max", colour_max},
                             {"units", "fraction of the scan's bounding-box diagonal"},
                             {"colour_space", "ramp interpolated in sRGB; COLOR_0 is its linear-light value"},
                             {"ramp", ramp}};
  return nlohmann::json{{"deviation_colour_scale", scale}}.dump();
}

//! The control net of each DMS face: the triangular grid of its (n+1)(n+2)/2 control points.
void append_dms_control_net(const DmsSpace& space, std::vector<std::array<int, 2>>& segments) {
  const std::vector<std::array<int, 3>>& beta = space.multi_indices();
  std::map<std::array<int, 3>, int> index_of;
  for (std::size_t k = 0; k < beta.size(); ++k) index_of[beta[k]] = static_cast<int>(k);
  for (int f = 0; f < space.n_faces(); ++f) {
    if (!space.in_domain(f)) continue;
    for (const std::array<int, 3>& b : beta) {  // β → β − e_0 + e_1, β − e_0 + e_2, β − e_1 + e_2
      const int here = space.control_index(f, index_of.at(b));
      const std::array<std::array<int, 2>, 3> moves{{{0, 1}, {0, 2}, {1, 2}}};
      for (const auto& m : moves) {
        if (b[static_cast<std::size_t>(m[0])] == 0) continue;
        std::array<int, 3> c = b;
        --c[static_cast<std::size_t>(m[0])];
        ++c[static_cast<std::size_t>(m[1])];
        segments.push_back({here, space.control_index(f, index_of.at(c))});
      }
    }
  }
}
}  // namespace

GltfScene spline_gltf_scene(const ScanFitResult& fit, const SplineGltfOptions& options, double* uv_scale_out) {
  if (!fit.spline) throw InvalidInput("spline_gltf_scene: the fit has no spline (" + fit.message + ")");
  const SplineTessellation& t = fit.surface;
  if (fit.output_vertex_deviation.size() != t.mesh.n_vertices())
    throw InvalidInput("spline_gltf_scene: " + std::to_string(fit.output_vertex_deviation.size()) +
                       " deviations for " + std::to_string(t.mesh.n_vertices()) + " surface vertices");
  // One checkerboard image (8 squares) per 8 mean domain edges of the central chart.
  const IntrinsicTriangulation& tri = fit.spline->triangulation();
  double edge_sum = 0;
  for (int e = 0; e < tri.n_edges(); ++e) edge_sum += tri.length(e);
  const double uv_scale = 1.0 / (8.0 * edge_sum / std::max(1, tri.n_edges()));
  if (uv_scale_out) *uv_scale_out = uv_scale;

  GltfScene scene;
  scene.name = "spline";
  scene.extras_json = colour_scale_json(options.colour_max);
  GltfScalarAttribute deviation{"_DEVIATION", {}};
  std::map<std::tuple<int, double, double>, int> vertex_of;
  for (std::size_t k = 0; k < t.mesh.triangles.size(); ++k) {
    Triangle out{};
    for (int c = 0; c < 3; ++c) {
      const int v = t.mesh.triangles[k][static_cast<std::size_t>(c)];
      const Eigen::Vector2d uv = t.corner_uv[k][static_cast<std::size_t>(c)] * uv_scale;
      const auto key = std::make_tuple(v, uv.x(), uv.y());
      auto it = vertex_of.find(key);
      if (it == vertex_of.end()) {
        it = vertex_of.emplace(key, static_cast<int>(scene.positions.size())).first;
        scene.positions.push_back(t.mesh.points[static_cast<std::size_t>(v)]);
        // A vertex without a normal (a degenerate spot) takes its first triangle's.
        Vec3 n = t.normals[static_cast<std::size_t>(v)];
        if (!(n.norm() > 0)) {
          const Triangle& tr = t.mesh.triangles[k];
          n = (t.mesh.points[tr[1]] - t.mesh.points[tr[0]]).cross(t.mesh.points[tr[2]] - t.mesh.points[tr[0]]);
          if (!(n.norm() > 0)) n = Vec3::UnitZ();
        }
        scene.normals.push_back(n);
        scene.texcoord0.push_back(uv);
        const double d = fit.output_vertex_deviation[static_cast<std::size_t>(v)];
        scene.colours.push_back(deviation_colour(d / options.colour_max));
        deviation.values.push_back(d);
      }
      out[static_cast<std::size_t>(c)] = it->second;
    }
    scene.triangles.push_back(out);
  }
  scene.scalar_attributes.push_back(std::move(deviation));
  if (options.checkerboard) scene.checkerboard = GltfCheckerboard{};
  if (options.control_net) {
    GltfLines net;
    net.name = "control net";
    net.colour = Eigen::Vector3d(0.1, 0.1, 0.1);
    if (const PowellSabinSpace* s = fit.powell_sabin) {  // the PS triangles of the vertices
      for (int i = 0; i < s->n_domain_vertices(); ++i) {
        const int v = s->domain_vertex(i);
        const int base = static_cast<int>(net.positions.size());
        for (int j = 0; j < 3; ++j) net.positions.push_back(fit.fit.control[static_cast<std::size_t>(s->control_index(v, j))]);
        net.segments.push_back({base, base + 1});
        net.segments.push_back({base + 1, base + 2});
        net.segments.push_back({base + 2, base});
      }
    } else if (fit.scheme == "loop") {  // the control mesh: the domain's edges
      net.positions = fit.fit.control;
      for (int e = 0; e < tri.n_edges(); ++e) {
        const int h = tri.edge_halfedge(e);
        net.segments.push_back({tri.tail(h), tri.head(h)});
      }
    } else if (const DmsSpace* d = dynamic_cast<const DmsSpace*>(fit.spline.get())) {  // per face: its triangular net
      net.positions = fit.fit.control;
      append_dms_control_net(*d, net.segments);
    }
    if (!net.segments.empty()) scene.lines.push_back(std::move(net));
  }
  return scene;
}

}  // namespace msp
