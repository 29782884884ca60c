#include "apps/hyperbolic_export.h"

#include <cmath>
#include <cstddef>
#include <numbers>

#include "apps/atlas_export.h"
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"

namespace msp::cli {

namespace {


//! The side pairings (Lorentz matrices) and their inverses.
std::vector<Eigen::Matrix3d> group_letters(const FuchsianGroup& g) {
  std::vector<Eigen::Matrix3d> letters;
  for (const FuchsianGenerator& s : g.generators) {
    letters.push_back(s.element.lorentz);
    letters.push_back(lorentz_inverse(s.element.lorentz));
  }
  return letters;
}

//! Lorentz matrices are equal as isometries when their entries agree relative to their size.
bool same_isometry(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff() <= 1e-7 * std::max(1.0, a.cwiseAbs().maxCoeff());
}

Eigen::Vector2d moved(const Eigen::Matrix3d& lorentz, const Eigen::Vector2d& z) {
  return hyperboloid_to_poincare(lorentz * poincare_to_hyperboloid(z));
}

}  // namespace

GltfScene hyperbolic_gltf_scene(const HyperbolicAtlasResult& r, const TriangleMesh& mesh,
                                const HyperbolicPictureOptions& o) {
  const HyperbolicLayout& L = r.layout;
  GltfScene scene = copies_scene(r.triangulation, mesh, L.copy_vertex, L.corner_copy);
  scene.name = "hyperbolic";
  const double scale = o.checker_squares / 8.0;  // the image holds 8 squares; the disk is 1 wide in uv
  for (std::size_t c = 0; c < L.copy_vertex.size(); ++c) {
    scene.texcoord0.push_back((L.copy_poincare[c] + Eigen::Vector2d(1, 1)) * 0.5 * scale);
    scene.texcoord1.push_back((L.copy_klein[c] + Eigen::Vector2d(1, 1)) * 0.5);
  }
  scene.checkerboard = GltfCheckerboard{};
  scene.lines = cut_loop_lines(r.triangulation, r.cut, mesh);
  return scene;
}

SvgPicture poincare_tiling_picture(const HyperbolicAtlasResult& r, const HyperbolicPictureOptions& o) {
  const IntrinsicTriangulation& tri = r.triangulation;
  const HyperbolicLayout& L = r.layout;
  SvgPicture pic;
  pic.title = "fundamental domain in the Poincare disk and its copies under the Fuchsian group";
  const std::vector<Eigen::Matrix3d> tiles =
      r.group.applicable ? group_words(group_letters(r.group), o.tile_depth, same_isometry)
                         : std::vector<Eigen::Matrix3d>{};
  SvgPolyline circle;
  const int n_circle = 720;
  for (int k = 0; k < n_circle; ++k) {
    const double t = 2 * std::numbers::pi * k / n_circle;
    circle.points.emplace_back(std::cos(t), std::sin(t));
  }
  circle.closed = true;
  circle.width = 1.5;
  pic.polylines.push_back(circle);
  const std::function<Eigen::Vector2d(std::size_t, const Eigen::Vector2d&)> move_tile =
      [&tiles](std::size_t i, const Eigen::Vector2d& z) { return moved(tiles[i], z); };
  add_tiled_domain(pic, tri, r.cut, L.copy_poincare, L.corner_copy, tiles.size(), move_tile, o.max_tile_faces, 0.8,
                   0.7);
  return pic;
}

void write_hyperbolic_files(const HyperbolicAtlasResult& r, const TriangleMesh& mesh, const std::string& gltf,
                            const std::string& svg, const HyperbolicPictureOptions& o) {
  if (!gltf.empty()) write_gltf(gltf, hyperbolic_gltf_scene(r, mesh, o));
  if (!svg.empty()) {
    SvgOptions so;
    so.background = SvgColour(1, 1, 1);
    write_svg_picture(svg, poincare_tiling_picture(r, o), so);
  }
}

}  // namespace msp::cli
