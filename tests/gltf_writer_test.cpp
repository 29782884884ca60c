// write_gltf: a textured, coloured torus with a cut loop, written as .glb and .gltf, read back
// with tinygltf's loader (an independent JSON/GLB parser and stb PNG decoder), checked by the
// Khronos glTF-Validator, and refused (with nothing written) on bad input.
#include "msp/io/gltf_writer.h"
#include "msp/io/length_unit.h"

#include "msp/core/errors.h"
#include "tests/test_support.h"

#include <stb_image.h>  // Debian's libstb: decoder compiled into the library
#include <tiny_gltf.h>  // Debian's libtinygltf.so: the loader, no implementation here

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sys/wait.h>

namespace msp {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int torus_n = 24, torus_m = 12;  // make_torus: vertex i * m + j at angles (2 pi i/n, 2 pi j/m)

//! The torus with angle coordinates as TEXCOORD_0 (4 x 2 checkerboard repeats), the unit
//! square as TEXCOORD_1, a colour ramp, a checkerboard, and the loop j = 0 as lines.
GltfScene make_scene() {
  const TriangleMesh torus = test::make_torus(torus_n, torus_m);
  GltfScene scene;
  scene.name = "torus";
  scene.positions = torus.points;
  scene.triangles = torus.triangles;
  for (int i = 0; i < torus_n; ++i)
    for (int j = 0; j < torus_m; ++j) {
      scene.texcoord0.emplace_back(4.0 * i / torus_n, 2.0 * j / torus_m);
      scene.texcoord1.emplace_back(double(i) / torus_n, double(j) / torus_m);
      scene.colours.emplace_back(double(i) / torus_n, double(j) / torus_m, 0.5);
    }
  scene.checkerboard = GltfCheckerboard{64, 8, {1, 1, 1}, {0, 0, 1}};
  GltfScalarAttribute height{"_HEIGHT", {}};  // a custom attribute (glTF 2.0 3.7.2.1)
  for (const Vec3& p : torus.points) height.values.push_back(p.z());
  scene.scalar_attributes.push_back(height);
  scene.extras_json = R"({"colour_scale": {"min": 0, "max": 2.5, "units": "model units", "ramp": [0.25, 1]}})";
  GltfLines loop;
  loop.name = "cut loop";
  loop.colour = {1, 0.5, 0};
  for (int i = 0; i < torus_n; ++i) {
    loop.positions.push_back(torus.points[static_cast<std::size_t>(i * torus_m)]);
    loop.segments.push_back({i, (i + 1) % torus_n});
  }
  scene.lines.push_back(loop);
  return scene;
}

//! The accessor's data as doubles (float32 or uint32 components only).
std::vector<double> read_accessor(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& a = model.accessors.at(static_cast<std::size_t>(index));
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const unsigned char* data = model.buffers.at(static_cast<std::size_t>(view.buffer)).data.data() + view.byteOffset + a.byteOffset;
  const std::size_t n = a.count * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)));
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      float f;
      std::memcpy(&f, data + 4 * i, 4);
      values[i] = f;
    } else {
      EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
      std::uint32_t u;
      std::memcpy(&u, data + 4 * i, 4);
      values[i] = u;
    }
  }
  return values;
}

template <int Dim>
void expect_floats(const tinygltf::Model& model, int accessor, const std::vector<Eigen::Matrix<double, Dim, 1>>& expected,
                   const std::string& what) {
  SCOPED_TRACE(what);
  const std::vector<double> values = read_accessor(model, accessor);
  ASSERT_EQ(values.size(), expected.size() * Dim);
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (int k = 0; k < Dim; ++k)
      ASSERT_EQ(values[i * Dim + static_cast<std::size_t>(k)], static_cast<float>(expected[i][k])) << "vertex " << i;
}

void check_model(const tinygltf::Model& model, const GltfScene& scene) {
  ASSERT_EQ(model.meshes.size(), 2u);
  ASSERT_EQ(model.nodes.size(), 2u);
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.scenes[0].nodes, (std::vector<int>{0, 1}));
  EXPECT_EQ(model.nodes[0].name, "torus");
  EXPECT_EQ(model.meshes[1].name, "cut loop");

  const tinygltf::Primitive& surface = model.meshes[0].primitives.at(0);
  EXPECT_EQ(surface.mode, TINYGLTF_MODE_TRIANGLES);
  const int position = surface.attributes.at("POSITION");
  expect_floats(model, position, scene.positions, "POSITION");
  expect_floats(model, surface.attributes.at("TEXCOORD_0"), scene.texcoord0, "TEXCOORD_0");
  expect_floats(model, surface.attributes.at("TEXCOORD_1"), scene.texcoord1, "TEXCOORD_1");
  expect_floats(model, surface.attributes.at("COLOR_0"), scene.colours, "COLOR_0");
  const int height = surface.attributes.at("_HEIGHT");
  EXPECT_EQ(model.accessors.at(static_cast<std::size_t>(height)).type, TINYGLTF_TYPE_SCALAR);
  const std::vector<double> heights = read_accessor(model, height);
  ASSERT_EQ(heights.size(), scene.positions.size());
  for (std::size_t i = 0; i < heights.size(); ++i)
    ASSERT_EQ(heights[i], static_cast<float>(scene.positions[i].z())) << "_HEIGHT of vertex " << i;
  const tinygltf::Value& extras = model.meshes[0].extras;
  ASSERT_TRUE(extras.Has("colour_scale"));
  EXPECT_EQ(extras.Get("colour_scale").Get("max").GetNumberAsDouble(), 2.5);
  EXPECT_EQ(extras.Get("colour_scale").Get("units").Get<std::string>(), "model units");
  EXPECT_EQ(extras.Get("colour_scale").Get("ramp").Get(0).GetNumberAsDouble(), 0.25);
  const tinygltf::Accessor& pa = model.accessors[static_cast<std::size_t>(position)];
  ASSERT_EQ(pa.minValues.size(), 3u);
  EXPECT_FLOAT_EQ(pa.maxValues[0], 2.7f);  // R + r of make_torus's defaults
  EXPECT_FLOAT_EQ(pa.minValues[2], -0.7f);

  // Computed area-weighted normals of a fine torus point along the analytic normal.
  const std::vector<double> normals = read_accessor(model, surface.attributes.at("NORMAL"));
  ASSERT_EQ(normals.size(), 3 * scene.positions.size());
  for (int i = 0; i < torus_n; ++i)
    for (int j = 0; j < torus_m; ++j) {
      const double u = 2 * pi * i / torus_n, v = 2 * pi * j / torus_m;
      const Eigen::Vector3d analytic(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      const auto k = 3 * static_cast<std::size_t>(i * torus_m + j);
      const Eigen::Vector3d n(normals[k], normals[k + 1], normals[k + 2]);
      EXPECT_NEAR(n.norm(), 1.0, 1e-6);
      EXPECT_GT(n.dot(analytic), 0.99) << "vertex " << i * torus_m + j;
    }

  const std::vector<double> indices = read_accessor(model, surface.indices);
  ASSERT_EQ(indices.size(), 3 * scene.triangles.size());
  for (std::size_t f = 0; f < scene.triangles.size(); ++f)
    for (std::size_t k = 0; k < 3; ++k) ASSERT_EQ(indices[3 * f + k], scene.triangles[f][k]);

  const tinygltf::Primitive& lines = model.meshes[1].primitives.at(0);
  EXPECT_EQ(lines.mode, TINYGLTF_MODE_LINE);
  EXPECT_EQ(read_accessor(model, lines.indices).size(), 2u * torus_n);
  expect_floats(model, lines.attributes.at("POSITION"), scene.lines[0].positions, "lines POSITION");
  const tinygltf::Material& line_material = model.materials.at(static_cast<std::size_t>(lines.material));
  EXPECT_EQ(line_material.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{1, 0.5, 0, 1}));

  const tinygltf::Material& material = model.materials.at(static_cast<std::size_t>(surface.material));
  EXPECT_EQ(material.pbrMetallicRoughness.metallicFactor, 0.0);
  EXPECT_TRUE(material.doubleSided);
  const int texture = material.pbrMetallicRoughness.baseColorTexture.index;
  ASSERT_EQ(texture, 0);
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.texCoord, 0);
  const tinygltf::Sampler& sampler = model.samplers.at(static_cast<std::size_t>(model.textures[0].sampler));
  EXPECT_EQ(sampler.wrapS, TINYGLTF_TEXTURE_WRAP_REPEAT);
  EXPECT_EQ(sampler.wrapT, TINYGLTF_TEXTURE_WRAP_REPEAT);

  // The image sits in a buffer view (no data: URI) and decodes to the 64 x 64 checkerboard.
  const tinygltf::Image& image = model.images.at(static_cast<std::size_t>(model.textures[0].source));
  EXPECT_TRUE(image.uri.empty());
  EXPECT_EQ(image.mimeType, "image/png");
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 64);
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(image.bufferView));
  int w = 0, h = 0, comp = 0;
  unsigned char* pixels = stbi_load_from_memory(model.buffers[0].data.data() + view.byteOffset,
                                                static_cast<int>(view.byteLength), &w, &h, &comp, 3);
  ASSERT_NE(pixels, nullptr) << "the image bytes are not a PNG";
  EXPECT_EQ(w, 64);
  EXPECT_EQ(h, 64);
  auto pixel = [&](int x, int y) {
    const unsigned char* p = pixels + 3 * (y * w + x);
    return std::vector<int>{p[0], p[1], p[2]};
  };
  EXPECT_EQ(pixel(0, 0), (std::vector<int>{255, 255, 255}));   // colour_a at the top left
  EXPECT_EQ(pixel(8, 0), (std::vector<int>{0, 0, 255}));       // squares are 64 / 8 = 8 pixels
  EXPECT_EQ(pixel(63, 63), (std::vector<int>{255, 255, 255})); // even count: tiles seamlessly
  stbi_image_free(pixels);
}

TEST(GltfWriter, GlbReadsBackWithTinyGltf) {
  test::ScratchDir dir;
  const GltfScene scene = make_scene();
  write_gltf(dir / "torus.glb", scene);
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (dir / "torus.glb").string())) << err;
  EXPECT_EQ(warn, "");
  check_model(model, scene);
}

// A model in mm is written unchanged with a node scale of 0.001 (glTF is metres); the default
// (metres) has no scale; a non-positive unit size is refused.
TEST(GltfWriter, UnitIsANodeScale) {
  test::ScratchDir dir;
  const GltfScene scene = make_scene();
  for (double unit : {1.0, metres_per_unit(LengthUnit::mm), metres_per_unit(LengthUnit::inch)}) {
    GltfOptions o;
    o.metres_per_unit = unit;
    write_gltf(dir / "u.glb", scene, o);
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (dir / "u.glb").string())) << err;
    ASSERT_FALSE(model.nodes.empty());
    for (const tinygltf::Node& n : model.nodes) {
      if (unit == 1.0) {
        EXPECT_TRUE(n.scale.empty());
      } else {
        EXPECT_EQ(n.scale, (std::vector<double>{unit, unit, unit}));
      }
    }
    check_model(model, scene);  // positions unchanged
  }
  GltfOptions bad;
  bad.metres_per_unit = 0;
  EXPECT_THROW(write_gltf(dir / "bad.glb", scene, bad), InvalidInput);
}

TEST(GltfWriter, GltfIsOneSelfContainedFile) {
  test::ScratchDir dir;
  const GltfScene scene = make_scene();
  write_gltf(dir / "torus.GLTF", scene);
  std::size_t n_files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++n_files;
  EXPECT_EQ(n_files, 1u) << "no .bin, no leftover temporary";
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadASCIIFromFile(&model, &err, &warn, (dir / "torus.GLTF").string())) << err;
  EXPECT_EQ(model.buffers.at(0).uri.rfind("data:", 0), 0u);
  check_model(model, scene);
}

TEST(GltfWriter, FlatDiskGetsUpNormalsAndNoNormalsWhenAsked) {
  test::ScratchDir dir;
  const TriangleMesh disk = test::make_disk(3, 10);
  GltfScene scene;
  scene.positions = disk.points;
  scene.triangles = disk.triangles;
  write_gltf(dir / "disk.glb", scene);
  GltfOptions no_normals;
  no_normals.compute_normals = false;
  write_gltf(dir / "flat.glb", scene, no_normals);

  tinygltf::TinyGLTF loader;
  tinygltf::Model model, flat;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (dir / "disk.glb").string())) << err;
  const std::vector<double> n = read_accessor(model, model.meshes.at(0).primitives.at(0).attributes.at("NORMAL"));
  ASSERT_EQ(n.size(), 3 * disk.points.size());
  for (std::size_t i = 0; i < n.size(); i += 3) EXPECT_EQ(Eigen::Vector3d(n[i], n[i + 1], n[i + 2]), Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(model.images.empty());
  ASSERT_TRUE(loader.LoadBinaryFromFile(&flat, &err, &warn, (dir / "flat.glb").string())) << err;
  EXPECT_EQ(flat.meshes.at(0).primitives.at(0).attributes.count("NORMAL"), 0u);
}

// IEC 61966-2-1 (sRGB): linear = c / 12.92 up to c = 0.04045, ((c + 0.055) / 1.055)^2.4 above;
// the reference values are that formula's, evaluated independently (and the tabulated 8-bit
// values: sRGB 128/255 is linear 0.2158605, 188/255 is 0.5028865).
TEST(GltfWriter, SrgbToLinearMatchesTheStandard) {
  EXPECT_EQ(srgb_to_linear(0.0), 0.0);
  EXPECT_NEAR(srgb_to_linear(1.0), 1.0, 1e-15);
  EXPECT_NEAR(srgb_to_linear(0.04045), 0.04045 / 12.92, 1e-15);  // the linear segment's end
  EXPECT_NEAR(srgb_to_linear(0.02), 0.02 / 12.92, 1e-15);
  EXPECT_NEAR(srgb_to_linear(0.5), 0.21404114048223255, 1e-12);
  EXPECT_NEAR(srgb_to_linear(0.2), 0.033104766570885055, 1e-12);
  EXPECT_NEAR(srgb_to_linear(128.0 / 255), 0.2158605, 1e-7);
  EXPECT_NEAR(srgb_to_linear(188.0 / 255), 0.5028865, 1e-7);
  // Continuous at the join (the two pieces meet to within 1e-7 there) and increasing.
  EXPECT_NEAR(srgb_to_linear(0.04045 + 1e-12), 0.04045 / 12.92, 1e-7);
  for (double c = 0; c < 1; c += 1.0 / 64) EXPECT_LT(srgb_to_linear(c), srgb_to_linear(c + 1.0 / 64));
  const Eigen::Vector3d v = srgb_to_linear(Eigen::Vector3d(0.0, 0.5, 1.0));
  EXPECT_NEAR(v.y(), 0.21404114048223255, 1e-12);
  EXPECT_NEAR(v.z(), 1.0, 1e-15);
}

TEST(GltfWriter, KhronosValidatorReportsNoErrorsOrWarnings) {
  test::ScratchDir dir;
  const GltfScene scene = make_scene();
  write_gltf(dir / "torus.glb", scene);
  write_gltf(dir / "torus.gltf", scene);
  GltfScene plain;  // no texture, colours or lines
  const TriangleMesh disk = test::make_disk(2, 8);
  plain.positions = disk.points;
  plain.triangles = disk.triangles;
  write_gltf(dir / "disk.gltf", plain);
  GltfScene lines_only;
  lines_only.lines = scene.lines;
  write_gltf(dir / "lines.glb", lines_only);
  test::expect_valid_gltf({dir / "torus.glb", dir / "torus.gltf", dir / "disk.gltf", dir / "lines.glb"});
}

//! write_gltf must throw E with `needle` in the message and leave the directory empty.
template <typename E>
void expect_refused(const GltfScene& scene, const std::string& name, const std::string& needle) {
  test::ScratchDir dir;
  try {
    write_gltf(dir / name, scene);
    ADD_FAILURE() << "no exception for " << needle;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << "the message names the file: " << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "something was written for " << needle;
}

TEST(GltfWriter, RefusesBadInputAndWritesNothing) {
  GltfScene scene = make_scene();
  scene.triangles[5][1] = static_cast<int>(scene.positions.size());
  expect_refused<InvalidInput>(scene, "index.glb", "triangle 5 has vertex index 288");

  scene = make_scene();
  scene.positions[7].y() = std::nan("");
  expect_refused<InvalidInput>(scene, "nan.gltf", "position 7");

  scene = make_scene();
  scene.positions[0].x() = 1e39;  // finite, but not a float32
  expect_refused<InvalidInput>(scene, "huge.glb", "position 0");

  scene = make_scene();
  scene.texcoord1.pop_back();
  expect_refused<InvalidInput>(scene, "size.glb", "texcoord1 has 287 entries");

  scene = make_scene();
  scene.colours[3].z() = 1.5;
  expect_refused<InvalidInput>(scene, "colour.glb", "colour 3");

  scene = make_scene();
  scene.lines[0].segments[2][0] = -1;
  expect_refused<InvalidInput>(scene, "lines.glb", "segment 2");

  scene = make_scene();
  scene.texcoord0.clear();
  scene.texcoord1.clear();
  expect_refused<InvalidInput>(scene, "texture.glb", "checkerboard texture needs texcoord0");

  scene = make_scene();
  scene.scalar_attributes[0].name = "HEIGHT";
  expect_refused<InvalidInput>(scene, "name.glb", "must start with '_'");

  scene = make_scene();
  scene.scalar_attributes[0].values.pop_back();
  expect_refused<InvalidInput>(scene, "values.glb", "attribute '_HEIGHT' has 287 values");

  scene = make_scene();
  scene.scalar_attributes[0].values[4] = std::nan("");
  expect_refused<InvalidInput>(scene, "nanvalue.glb", "value 4");

  scene = make_scene();
  scene.extras_json = "[1, 2]";
  expect_refused<InvalidInput>(scene, "extras.glb", "not a JSON object");

  expect_refused<InvalidInput>(GltfScene{}, "empty.glb", "nothing to write");
  expect_refused<IOError>(make_scene(), "torus.obj", "unknown extension");
}

TEST(GltfWriter, FailedWriteKeepsTheOldFile) {
  test::ScratchDir dir;
  test::write_text(dir / "keep.glb", "old");
  GltfScene scene = make_scene();
  scene.normals.assign(scene.positions.size(), Vec3::Zero());
  EXPECT_THROW(write_gltf(dir / "keep.glb", scene), InvalidInput);
  std::ifstream in(dir / "keep.glb");
  std::string contents((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(contents, "old");
  EXPECT_THROW(write_gltf(dir / "missing" / "x.glb", make_scene()), IOError);
}

TEST(GltfWriter, CheckerboardPngChecksItsArguments) {
  const std::vector<std::uint8_t> png = checkerboard_png(16, 4, {0, 0, 0}, {1, 1, 1});
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8), 0);
  EXPECT_THROW(checkerboard_png(16, 3, {0, 0, 0}, {1, 1, 1}), InvalidInput);   // odd: seams when repeated
  EXPECT_THROW(checkerboard_png(16, 32, {0, 0, 0}, {1, 1, 1}), InvalidInput);  // squares > size
  EXPECT_THROW(checkerboard_png(16, 4, {0, 0, 2}, {1, 1, 1}), InvalidInput);
}

}  // namespace
}  // namespace msp
