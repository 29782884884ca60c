#include "apps/atlas_export.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include "apps/atlas_report.h"
#include "msp/io/atomic_file.h"

namespace msp::cli {

namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

//! The applicable deck transformations and their inverses.
std::vector<Eigen::Matrix3d> deck_letters(const DeckTransformations& deck) {
  std::vector<Eigen::Matrix3d> letters;
  for (const DeckTransformation& g : deck.loops)
    if (g.applicable) {
      letters.push_back(g.matrix);
      letters.push_back(rigid_inverse(g.matrix));
    }
  return letters;
}

}  // namespace

std::vector<Eigen::Matrix3d> group_words(const std::vector<Eigen::Matrix3d>& letters, int depth,
                                         const std::function<bool(const Eigen::Matrix3d&, const Eigen::Matrix3d&)>& same) {
  std::vector<Eigen::Matrix3d> all{Eigen::Matrix3d::Identity()}, frontier = all;
  for (int d = 0; d < depth; ++d) {
    std::vector<Eigen::Matrix3d> next;
    for (const Eigen::Matrix3d& w : frontier)
      for (const Eigen::Matrix3d& l : letters) {
        const Eigen::Matrix3d x = w * l;
        if (std::none_of(all.begin(), all.end(), [&](const Eigen::Matrix3d& y) { return same(x, y); })) {
          all.push_back(x);
          next.push_back(x);
        }
      }
    frontier = std::move(next);
  }
  all.erase(all.begin());
  return all;
}

std::vector<std::vector<Eigen::Vector2d>> cut_loop_polylines(const IntrinsicTriangulation& tri, const CutGraph& cut,
                                                             const std::vector<Eigen::Vector2d>& corner_uv, int loop) {
  std::vector<std::vector<Eigen::Vector2d>> lines;
  auto add_segment = [&](std::vector<Eigen::Vector2d>& open, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    if (open.empty() || open.back() != a) {
      if (open.size() >= 2) lines.push_back(open);
      open = {a};
    }
    open.push_back(b);
  };
  std::vector<Eigen::Vector2d> left, right;
  for (int s : cut.loops[at(loop)]) {
    if (s < 0 || tri.twin(s) < 0) continue;  // along a boundary: no cut
    const int t = tri.twin(s);
    add_segment(left, corner_uv[at(s)], corner_uv[at(tri.next(s))]);
    add_segment(right, corner_uv[at(tri.next(t))], corner_uv[at(t)]);
  }
  if (left.size() >= 2) lines.push_back(left);
  if (right.size() >= 2) lines.push_back(right);
  return lines;
}

GltfScene copies_scene(const IntrinsicTriangulation& tri, const TriangleMesh& mesh, const std::vector<int>& copy_vertex,
                       const std::vector<int>& corner_copy) {
  GltfScene scene;
  for (int v : copy_vertex) scene.positions.push_back(mesh.points[at(v)]);
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h = tri.face_halfedge(f);
    scene.triangles.push_back({corner_copy[at(h)], corner_copy[at(tri.next(h))], corner_copy[at(tri.next(tri.next(h)))]});
  }
  // Normals per surface vertex (shared by its copies, so seams shade smoothly).
  std::vector<Vec3> vertex_normal(mesh.points.size(), Vec3::Zero());
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h = tri.face_halfedge(f);
    const Vec3 &a = mesh.points[at(tri.tail(h))], &b = mesh.points[at(tri.head(h))],
               &c = mesh.points[at(tri.head(tri.next(h)))];
    const Vec3 n = (b - a).cross(c - a);
    for (int v : {tri.tail(h), tri.head(h), tri.head(tri.next(h))}) vertex_normal[at(v)] += n;
  }
  for (int v : copy_vertex) {
    const Vec3 n = vertex_normal[at(v)];
    scene.normals.push_back(n.norm() > 0 ? Vec3(n.normalized()) : Vec3(0, 0, 1));
  }
  return scene;
}

std::vector<GltfLines> cut_loop_lines(const IntrinsicTriangulation& tri, const CutGraph& cut, const TriangleMesh& mesh) {
  std::vector<GltfLines> out;
  for (std::size_t k = 0; k < cut.loops.size(); ++k) {
    GltfLines lines;
    lines.name = "cut_loop_" + std::to_string(k);
    lines.colour = palette(static_cast<int>(k));
    for (int s : cut.loops[k]) {
      lines.positions.push_back(mesh.points[at(side_tail(tri, s))]);
      lines.positions.push_back(mesh.points[at(side_head(tri, s))]);
      const int n = static_cast<int>(lines.positions.size());
      lines.segments.push_back({n - 2, n - 1});
    }
    if (!lines.segments.empty()) out.push_back(std::move(lines));
  }
  return out;
}

void add_tiled_domain(SvgPicture& pic, const IntrinsicTriangulation& tri, const CutGraph& cut,
                      const std::vector<Eigen::Vector2d>& copy_uv, const std::vector<int>& corner_copy,
                      std::size_t n_tiles,
                      const std::function<Eigen::Vector2d(std::size_t, const Eigen::Vector2d&)>& move,
                      int max_tile_faces, double tile_line_width, double tile_line_opacity) {
  SvgTriangleLayer domain;
  domain.points = copy_uv;
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h = tri.face_halfedge(f);
    domain.triangles.push_back({corner_copy[at(h)], corner_copy[at(tri.next(h))], corner_copy[at(tri.next(tri.next(h)))]});
  }
  domain.fill = {0.62, 0.72, 0.90};
  if (static_cast<long>(n_tiles + 1) * tri.n_faces() <= max_tile_faces)
    for (std::size_t i = 0; i < n_tiles; ++i) {
      SvgTriangleLayer copy = domain;
      for (Eigen::Vector2d& p : copy.points) p = move(i, p);
      copy.fill = 0.55 * Eigen::Vector3d(1, 1, 1) + 0.45 * palette(static_cast<int>(i));
      copy.fill_opacity = 0.55;
      pic.triangle_layers.push_back(std::move(copy));
    }
  pic.triangle_layers.push_back(std::move(domain));
  std::vector<Eigen::Vector2d> corner_uv(corner_copy.size());
  for (std::size_t h = 0; h < corner_uv.size(); ++h) corner_uv[h] = copy_uv[at(corner_copy[h])];
  for (std::size_t k = 0; k < cut.loops.size(); ++k)
    for (const std::vector<Eigen::Vector2d>& line : cut_loop_polylines(tri, cut, corner_uv, static_cast<int>(k))) {
      SvgPolyline p;
      p.points = line;
      p.colour = palette(static_cast<int>(k));
      p.width = 2.0;
      pic.polylines.push_back(p);
      for (std::size_t i = 0; i < n_tiles; ++i) {
        SvgPolyline q = p;
        for (Eigen::Vector2d& x : q.points) x = move(i, x);
        q.width = tile_line_width;
        q.opacity = tile_line_opacity;
        pic.polylines.push_back(std::move(q));
      }
    }
}

Eigen::Vector3d palette(int i) {
  static const Eigen::Vector3d colours[] = {{0.85, 0.16, 0.16}, {0.13, 0.55, 0.13}, {0.12, 0.35, 0.85},
                                            {0.90, 0.55, 0.05}, {0.55, 0.20, 0.70}, {0.05, 0.65, 0.70},
                                            {0.75, 0.35, 0.45}, {0.45, 0.45, 0.10}};
  return colours[static_cast<std::size_t>(i) % (sizeof colours / sizeof colours[0])];
}

GltfScene atlas_gltf_scene(const FlatAtlasResult& r, const TriangleMesh& mesh, const AtlasPictureOptions& o) {
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  const PlanarLayout& L = r.layout;
  GltfScene scene = copies_scene(tri, mesh, L.copy_vertex, L.corner_copy);
  scene.name = "atlas";
  const double scale = o.checker_squares / 8.0 / std::max(L.diameter, 1e-300);  // the image holds 8 squares
  Eigen::Vector2d lo = L.copy_uv.empty() ? Eigen::Vector2d::Zero() : L.copy_uv[0];
  for (const Eigen::Vector2d& p : L.copy_uv) lo = lo.cwiseMin(p);
  for (const Eigen::Vector2d& p : L.copy_uv) scene.texcoord0.push_back((p - lo) * scale);
  scene.checkerboard = GltfCheckerboard{};
  scene.lines = cut_loop_lines(tri, r.cut, mesh);
  return scene;
}

std::string atlas_obj_text(const FlatAtlasResult& r, const TriangleMesh& mesh) {
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  const PlanarLayout& L = r.layout;
  std::string out = "# msp atlas: the fundamental domain's layout coordinates as texture coordinates\n";
  char line[128];
  for (int v = 0; v < tri.n_vertices(); ++v) {
    const Vec3& p = mesh.points[at(v)];
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    out += line;
  }
  for (const Eigen::Vector2d& uv : L.copy_uv) {
    std::snprintf(line, sizeof line, "vt %.17g %.17g\n", uv.x(), uv.y());
    out += line;
  }
  for (int f = 0; f < tri.n_faces(); ++f) {
    out += "f";
    for (int h : tri.face_halfedges(f)) out += " " + std::to_string(tri.tail(h) + 1) + "/" + std::to_string(L.corner_copy[at(h)] + 1);
    out += "\n";
  }
  return out;
}

SvgPicture atlas_svg_picture(const FlatAtlasResult& r, const AtlasPictureOptions& o) {
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  const PlanarLayout& L = r.layout;
  SvgPicture pic;
  pic.title = "fundamental domain and neighbouring copies under the deck transformations";
  const double scale = L.diameter;
  const std::vector<Eigen::Matrix3d> tiles =
      group_words(deck_letters(r.deck), o.tile_depth, [scale](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
        return (a.topLeftCorner<2, 2>() - b.topLeftCorner<2, 2>()).cwiseAbs().maxCoeff() < 1e-6 &&
               (a.topRightCorner<2, 1>() - b.topRightCorner<2, 1>()).norm() < 1e-6 * scale;
      });
  const std::function<Eigen::Vector2d(std::size_t, const Eigen::Vector2d&)> move =
      [&tiles](std::size_t i, const Eigen::Vector2d& p) { return apply_motion(tiles[i], p); };
  add_tiled_domain(pic, tri, r.cut, L.copy_uv, L.corner_copy, tiles.size(), move, o.max_tile_faces, 1.0, 0.6);
  if (r.atlas.singular_vertex >= 0) {
    SvgMarkers cone;
    for (std::size_t c = 0; c < L.copy_vertex.size(); ++c)
      if (L.copy_vertex[c] == r.atlas.singular_vertex) cone.points.push_back(L.copy_uv[c]);
    cone.colour = {0.1, 0.1, 0.1};
    if (!cone.points.empty()) pic.markers.push_back(std::move(cone));
  }
  return pic;
}

void write_atlas_files(const FlatAtlasResult& r, const std::string& gltf, const std::string& svg, AtlasPictureOptions o) {
  if (r.deck.all_translations && o.tile_depth < 2) o.tile_depth = 2;  // the 8 lattice neighbours
  if (!gltf.empty() && output_is_obj(gltf))
    write_file_atomically(gltf, atlas_obj_text(r, r.metric.mesh));
  else if (!gltf.empty())
    write_gltf(gltf, atlas_gltf_scene(r, r.metric.mesh, o));
  if (!svg.empty()) {
    SvgOptions so;
    so.background = SvgColour(1, 1, 1);
    write_svg_picture(svg, atlas_svg_picture(r, o), so);
  }
}

}  // namespace msp::cli
