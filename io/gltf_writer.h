#pragma once
//! Writing one triangle surface (with optional normals, two texture-coordinate sets, vertex
//! colours and a checkerboard texture) plus optional line meshes as glTF 2.0.
//!
//! The container is chosen by the extension: `.glb` is binary glTF (JSON chunk + BIN chunk);
//! `.gltf` is one self-contained JSON file whose buffer is embedded as a base64 `data:` URI
//! (no `.bin` beside it, so the atomic write covers everything). Attributes are float32,
//! indices uint32; the checkerboard PNG lives in a buffer view (never a `data:` URI), which
//! keeps the Khronos glTF-Validator at 0 errors and 0 warnings (tests/gltf_writer_test.cpp).
//! tinygltf (a private dependency of msp::io) serialises the model.
#include "msp/core/triangle_mesh.h"

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace msp {

//! A checkerboard texture applied to TEXCOORD_0 with REPEAT wrapping: one copy of the image
//! covers the unit square of texture coordinates.
struct GltfCheckerboard {
  int size = 512;                                   //!< image width = height, pixels (2..8192)
  int squares = 8;                                  //!< squares per image side: even, <= size
  Eigen::Vector3d colour_a{0.95, 0.95, 0.92};       //!< sRGB in [0,1]; the square at (0,0)
  Eigen::Vector3d colour_b{0.20, 0.33, 0.60};       //!< sRGB in [0,1]
};

//! A polyline set drawn as glTF primitive mode LINES, in its own mesh and node (cut loops,
//! a spline control net).
struct GltfLines {
  std::string name = "lines";                //!< node and mesh name
  std::vector<Vec3> positions;               //!< one per line vertex
  std::vector<std::array<int, 2>> segments;  //!< index pairs into positions
  Eigen::Vector3d colour{0.8, 0.1, 0.1};     //!< linear RGB in [0,1] (material base colour)
};

//! A per-vertex float SCALAR attribute of the surface with an application-specific name (glTF
//! 2.0 §3.7.2.1: it must start with an underscore), e.g. `_DEVIATION`.
struct GltfScalarAttribute {
  std::string name;
  std::vector<double> values;  //!< one per surface vertex, finite
};

//! What write_gltf writes. Every per-vertex array is either empty or has positions.size()
//! entries (the glTF vertex is the array index: split vertices at UV seams beforehand).
struct GltfScene {
  std::string name = "surface";             //!< node and mesh name of the surface
  std::vector<Vec3> positions;              //!< POSITION
  std::vector<Triangle> triangles;          //!< indices into positions, counter-clockwise
  std::vector<Vec3> normals;                //!< NORMAL (normalised on writing); empty: see options
  std::vector<Eigen::Vector2d> texcoord0;   //!< TEXCOORD_0, stored as given (glTF: v points down)
  std::vector<Eigen::Vector2d> texcoord1;   //!< TEXCOORD_1; needs texcoord0 (glTF numbers sets densely)
  std::vector<Eigen::Vector3d> colours;     //!< COLOR_0, linear RGB in [0,1] (srgb_to_linear of display colours)
  std::vector<GltfScalarAttribute> scalar_attributes;  //!< custom attributes of the surface
  std::string extras_json;                  //!< a JSON object stored as the surface mesh's `extras`; empty: none
  std::optional<GltfCheckerboard> checkerboard;  //!< base-colour texture; needs texcoord0
  std::vector<GltfLines> lines;             //!< extra LINES meshes, one node each
};

struct GltfOptions {
  //! With no scene.normals: true computes area-weighted vertex normals (a vertex on no
  //! non-degenerate triangle gets +z), false writes no NORMAL attribute (flat shading).
  bool compute_normals = true;
  bool pretty_print = true;             //!< indent the JSON of a `.gltf` (`.glb` is always compact)
  double roughness = 0.8;               //!< surface material roughnessFactor in [0,1]; metallic is 0
  std::string generator = "msp";        //!< asset.generator
  //! glTF positions are metres (glTF 2.0 §3.4): a model whose unit is not the metre is written
  //! unchanged with this uniform scale on every node (io/length_unit.h metres_per_unit: 0.001 for
  //! a model in mm), so that viewers show it at its size. 1: no scale.
  double metres_per_unit = 1.0;

  //! \return true if usable; otherwise false with the reason in *why (when given).
  bool is_valid(std::string* why = nullptr) const;
};

//! Write `scene` as glTF 2.0 to `path` (`.glb` or `.gltf`, case-insensitive), atomically.
//! The surface is omitted when it has no triangles; a scene with neither triangles nor lines
//! is invalid. Materials: metallic 0, doubleSided; the surface's base colour is white (times
//! COLOR_0 and the checkerboard), each line mesh's is its colour.
//! \throw InvalidInput naming the element (index out of range, non-finite value, array size
//!        mismatch, colour outside [0,1], zero normal, a custom attribute whose name does not
//!        start with '_' or is repeated, extras that are not a JSON object, bad options);
//!        nothing is written then.
//! \throw IOError naming the file (unknown extension, directory missing, write failure).
void write_gltf(const std::filesystem::path& path, const GltfScene& scene, const GltfOptions& options = {});

//! One sRGB channel value in [0,1] to linear light (IEC 61966-2-1): c / 12.92 for c ≤ 0.04045,
//! ((c + 0.055) / 1.055)^2.4 above. glTF's COLOR_0 and material factors are linear; textures are sRGB.
double srgb_to_linear(double c);
Eigen::Vector3d srgb_to_linear(const Eigen::Vector3d& c);

//! PNG bytes (RGB, 8 bit) of a size x size checkerboard with `squares` squares per side,
//! colour_a at the top-left square. Square k covers pixels [floor(k*size/squares),
//! floor((k+1)*size/squares)), so the pattern tiles seamlessly when squares is even.
//! \throw InvalidInput unless 2 <= size <= 8192, squares is even and 2 <= squares <= size,
//!        and both colours lie in [0,1].
std::vector<std::uint8_t> checkerboard_png(int size, int squares, const Eigen::Vector3d& colour_a,
                                           const Eigen::Vector3d& colour_b);

}  // namespace msp
