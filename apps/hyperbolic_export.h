#pragma once
//! Files people look at for a hyperbolic structure: the surface as glTF with its Poincaré-disk
//! coordinates (TEXCOORD_0, under a checkerboard) and Klein-disk coordinates (TEXCOORD_1), and
//! an SVG of the fundamental polygon in the Poincaré disk with a tiling of neighbouring copies
//! under the Fuchsian group (the papers' figures).
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/io/gltf_writer.h"
#include "msp/io/svg_picture.h"

#include <string>

namespace msp::cli {

struct HyperbolicPictureOptions {
  double checker_squares = 32;  //!< checkerboard squares across the Poincaré disk's diameter
  int tile_depth = 2;           //!< copies: words of length ≤ this in the side pairings
  int max_tile_faces = 400000;  //!< above this many drawn faces, copies are drawn as outlines only
};

//! One glTF vertex per layout copy; TEXCOORD_0 = (z + (1, 1))/2 · checker_squares/8 (Poincaré),
//! TEXCOORD_1 = (k + (1, 1))/2 (Klein), both in the same frame; the cut loops as line meshes.
GltfScene hyperbolic_gltf_scene(const HyperbolicAtlasResult& r, const TriangleMesh& mesh,
                                const HyperbolicPictureOptions& o);

//! The files of `msp hyperbolic -o GLTF --picture SVG` (empty names: not written); mesh is the
//! input surface. \pre r.flow.ok. \throw IOError as the writers.
void write_hyperbolic_files(const HyperbolicAtlasResult& r, const TriangleMesh& mesh, const std::string& gltf,
                            const std::string& svg, const HyperbolicPictureOptions& o);

//! The unit circle, the fundamental domain (filled), its images under the group words of
//! length ≤ tile_depth (lighter; outlines only beyond max_tile_faces), and the cut loops in
//! colour on every copy. Needs the Fuchsian group (closed surfaces); with boundary only the
//! domain is drawn.
SvgPicture poincare_tiling_picture(const HyperbolicAtlasResult& r, const HyperbolicPictureOptions& o);

}  // namespace msp::cli
