#pragma once
//! Turning a computed flat atlas into files people look at: the glTF surface with the atlas
//! coordinates as texture coordinates under a checkerboard (the papers' figures of the
//! one-singularity atlas), the cut loops as line meshes, and an SVG picture of the fundamental
//! domain with its neighbouring copies under the deck transformations (the universal cover).
#include "msp/atlas/flat/flat_atlas.h"
#include "msp/io/gltf_writer.h"
#include "msp/io/svg_picture.h"

#include <functional>
#include <string>
#include <vector>

namespace msp::cli {

struct AtlasPictureOptions {
  double checker_squares = 40;  //!< checkerboard squares across the fundamental domain's diameter
  int tile_depth = 1;           //!< neighbouring copies: words of length ≤ this in the generators
  int max_tile_faces = 400000;  //!< above this many drawn faces, copies are drawn as outlines only
};

//! The surface as the flat metric's triangulation: one glTF vertex per layout copy (position
//! from mesh, the 3D points of the triangulation's vertices), TEXCOORD_0 = layout coordinates
//! scaled so the checkerboard shows checker_squares squares across the domain, one line mesh
//! per cut loop.
GltfScene atlas_gltf_scene(const FlatAtlasResult& r, const TriangleMesh& mesh, const AtlasPictureOptions& o);

//! The files of `msp atlas -o GLTF|OBJ --picture SVG` (empty names: not written; OBJ by the extension); a torus's picture
//! shows at least the 8 lattice neighbours. \pre r.metric.ok. \throw IOError as the writers.
void write_atlas_files(const FlatAtlasResult& r, const std::string& gltf, const std::string& svg, AtlasPictureOptions o);

//! The surface as the flat metric's triangulation in Wavefront OBJ: `v` per vertex (mesh.points),
//! `vt` per layout copy (the fundamental domain's planar coordinates, the chart coordinates of
//! the cut-disk development, so the cut's two sides are the seams and their transitions the deck
//! transformations), `f v/vt` per face; numbers with 17 significant digits (read back exactly).
std::string atlas_obj_text(const FlatAtlasResult& r, const TriangleMesh& mesh);

//! The fundamental domain (filled), its copies under the deck group words of length ≤
//! tile_depth (lighter), the cut loops in colour on both sides of the cut, the singular
//! vertex's copies as markers.
SvgPicture atlas_svg_picture(const FlatAtlasResult& r, const AtlasPictureOptions& o);

//! Group elements given by words of length 1..depth in letters (which should hold every
//! generator and its inverse), without repeats by `same`, without the identity.
std::vector<Eigen::Matrix3d> group_words(const std::vector<Eigen::Matrix3d>& letters, int depth,
                                         const std::function<bool(const Eigen::Matrix3d&, const Eigen::Matrix3d&)>& same);

//! Both copies of cut loop `loop` in the given per-halfedge corner coordinates, as polylines.
std::vector<std::vector<Eigen::Vector2d>> cut_loop_polylines(const IntrinsicTriangulation& tri, const CutGraph& cut,
                                                             const std::vector<Eigen::Vector2d>& corner_uv, int loop);

//! The surface with one glTF vertex per layout copy (position from mesh, normal from the
//! surface vertex shared by its copies) and tri's faces on the copies; no texture coordinates.
GltfScene copies_scene(const IntrinsicTriangulation& tri, const TriangleMesh& mesh, const std::vector<int>& copy_vertex,
                       const std::vector<int>& corner_copy);

//! One line mesh per cut loop, on the surface (mesh.points), coloured by palette.
std::vector<GltfLines> cut_loop_lines(const IntrinsicTriangulation& tri, const CutGraph& cut, const TriangleMesh& mesh);

//! Adds to pic the domain (filled; its faces on the copies), its n_tiles images move(i, ·)
//! (lighter, filled only while (n_tiles + 1) · faces ≤ max_tile_faces) and the cut loops' two
//! sides in colour on the domain and on every image.
void add_tiled_domain(SvgPicture& pic, const IntrinsicTriangulation& tri, const CutGraph& cut,
                      const std::vector<Eigen::Vector2d>& copy_uv, const std::vector<int>& corner_copy,
                      std::size_t n_tiles,
                      const std::function<Eigen::Vector2d(std::size_t, const Eigen::Vector2d&)>& move,
                      int max_tile_faces, double tile_line_width, double tile_line_opacity);

//! A distinct colour for index i (cut loops, tiles).
Eigen::Vector3d palette(int i);

}  // namespace msp::cli
