#include "apps/hyperbolic_export.h"

#include <cmath>
#include <cstddef>
#include <numbers>

#include "apps/atlas_export.h"
#include "atlas/hyperbolic_geometry.h"

namespace msp::cli {

namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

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
  SvgTriangleLayer domain;
  domain.points = L.copy_poincare;
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h = tri.face_halfedge(f);
    domain.triangles.push_back(
        {L.corner_copy[at(h)], L.corner_copy[at(tri.next(h))], L.corner_copy[at(tri.next(tri.next(h)))]});
  }
  domain.fill = {0.62, 0.72, 0.90};
  const bool filled_tiles = static_cast<long>(tiles.size() + 1) * tri.n_faces() <= o.max_tile_faces;
  if (filled_tiles)
    for (std::size_t i = 0; i < tiles.size(); ++i) {
      SvgTriangleLayer copy = domain;
      for (Eigen::Vector2d& p : copy.points) p = moved(tiles[i], p);
      copy.fill = 0.55 * Eigen::Vector3d(1, 1, 1) + 0.45 * palette(static_cast<int>(i));
      copy.fill_opacity = 0.55;
      pic.triangle_layers.push_back(std::move(copy));
    }
  pic.triangle_layers.push_back(std::move(domain));
  SvgPolyline circle;
  const int n_circle = 720;
  for (int k = 0; k < n_circle; ++k) {
    const double t = 2 * std::numbers::pi * k / n_circle;
    circle.points.emplace_back(std::cos(t), std::sin(t));
  }
  circle.closed = true;
  circle.width = 1.5;
  pic.polylines.push_back(circle);
  std::vector<Eigen::Vector2d> corner_z(L.corner_copy.size());
  for (std::size_t h = 0; h < corner_z.size(); ++h) corner_z[h] = L.copy_poincare[at(L.corner_copy[h])];
  for (std::size_t k = 0; k < r.cut.loops.size(); ++k)
    for (const std::vector<Eigen::Vector2d>& line : cut_loop_polylines(tri, r.cut, corner_z, static_cast<int>(k))) {
      SvgPolyline p;
      p.points = line;
      p.colour = palette(static_cast<int>(k));
      p.width = 2.0;
      pic.polylines.push_back(p);
      for (const Eigen::Matrix3d& m : tiles) {
        SvgPolyline q = p;
        for (Eigen::Vector2d& x : q.points) x = moved(m, x);
        q.width = 0.8;
        q.opacity = 0.7;
        pic.polylines.push_back(std::move(q));
      }
    }
  return pic;
}

}  // namespace msp::cli
