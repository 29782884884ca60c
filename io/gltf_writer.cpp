#include "msp/io/gltf_writer.h"

#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"

#include <stb_image_write.h>  // Debian's libstb (compiled library: no STB_*_IMPLEMENTATION here)
#include <tiny_gltf.h>        // Debian's libtinygltf.so (no TINYGLTF_IMPLEMENTATION here)
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace msp {

namespace {

constexpr double float_max = std::numeric_limits<float>::max();

//! Finite and representable as float32 (the glTF attributes are float32).
template <typename Derived>
bool fits_float(const Eigen::MatrixBase<Derived>& v) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= float_max;
}

template <typename Derived>
std::string format_vector(const Eigen::MatrixBase<Derived>& v) {
  std::ostringstream s;
  s.precision(17);
  s << '(';
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ')';
  return s.str();
}

bool is_colour(const Eigen::Vector3d& c) { return c.allFinite() && c.minCoeff() >= 0 && c.maxCoeff() <= 1; }

//! Throws InvalidInput with the file named, for every problem found by the checks below.
struct Checker {
  std::string prefix;
  [[noreturn]] void fail(const std::string& what) const { throw InvalidInput(prefix + what); }

  template <typename Vector>
  void check_values(const std::vector<Vector>& values, const std::string& what) const {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!fits_float(values[i]))
        fail(what + " " + std::to_string(i) + " is " + format_vector(values[i]) +
             ": not finite or outside the float32 range");
  }
  template <typename T>
  void check_size(const std::vector<T>& values, std::size_t n, const std::string& what) const {
    if (!values.empty() && values.size() != n)
      fail(what + " has " + std::to_string(values.size()) + " entries but there are " + std::to_string(n) +
           " positions");
  }
  void check_index(int index, std::size_t n, const std::string& where) const {
    if (index < 0 || static_cast<std::size_t>(index) >= n)
      fail(where + " has vertex index " + std::to_string(index) + ", outside [0, " + std::to_string(n) + ")");
  }
};

void check_scene(const GltfScene& scene, const GltfOptions& options, const Checker& c) {
  std::string why;
  if (!options.is_valid(&why)) c.fail("invalid options: " + why);
  const std::size_t n = scene.positions.size();
  c.check_values(scene.positions, "position");
  c.check_size(scene.normals, n, "normals");
  c.check_values(scene.normals, "normal");
  for (std::size_t i = 0; i < scene.normals.size(); ++i)
    if (scene.normals[i].norm() == 0) c.fail("normal " + std::to_string(i) + " is zero");
  c.check_size(scene.texcoord0, n, "texcoord0");
  c.check_values(scene.texcoord0, "texcoord0");
  c.check_size(scene.texcoord1, n, "texcoord1");
  c.check_values(scene.texcoord1, "texcoord1");
  if (!scene.texcoord1.empty() && scene.texcoord0.empty())
    c.fail("texcoord1 is given without texcoord0 (glTF numbers TEXCOORD_n sets densely)");
  c.check_size(scene.colours, n, "colours");
  for (std::size_t i = 0; i < scene.colours.size(); ++i)
    if (!is_colour(scene.colours[i]))
      c.fail("colour " + std::to_string(i) + " is " + format_vector(scene.colours[i]) + ", outside [0,1]");
  for (std::size_t a = 0; a < scene.scalar_attributes.size(); ++a) {
    const GltfScalarAttribute& attribute = scene.scalar_attributes[a];
    const std::string name = "attribute '" + attribute.name + "'";
    if (attribute.name.size() < 2 || attribute.name[0] != '_')
      c.fail(name + ": a custom attribute's name must start with '_' (glTF 2.0 3.7.2.1)");
    for (std::size_t b = 0; b < a; ++b)
      if (scene.scalar_attributes[b].name == attribute.name) c.fail(name + " is given twice");
    if (attribute.values.size() != n)
      c.fail(name + " has " + std::to_string(attribute.values.size()) + " values but there are " + std::to_string(n) +
             " positions");
    for (std::size_t i = 0; i < n; ++i)
      if (!(std::abs(attribute.values[i]) <= float_max))
        c.fail(name + " value " + std::to_string(i) + " is not finite or outside the float32 range");
  }
  if (!scene.extras_json.empty()) {
    const nlohmann::json extras = nlohmann::json::parse(scene.extras_json, nullptr, false);
    if (!extras.is_object()) c.fail("extras_json is not a JSON object");
  }
  for (std::size_t f = 0; f < scene.triangles.size(); ++f)
    for (int k : scene.triangles[f]) c.check_index(k, n, "triangle " + std::to_string(f));
  if (scene.checkerboard && scene.texcoord0.empty()) c.fail("a checkerboard texture needs texcoord0");
  if (scene.triangles.empty() && !scene.positions.empty())
    c.fail("the surface has " + std::to_string(n) + " positions but no triangles");

  bool any_segment = !scene.triangles.empty();
  for (std::size_t l = 0; l < scene.lines.size(); ++l) {
    const GltfLines& lines = scene.lines[l];
    const std::string name = "lines " + std::to_string(l) + " '" + lines.name + "'";
    c.check_values(lines.positions, name + ": position");
    for (std::size_t s = 0; s < lines.segments.size(); ++s)
      for (int k : lines.segments[s]) c.check_index(k, lines.positions.size(), name + ": segment " + std::to_string(s));
    if (!is_colour(lines.colour)) c.fail(name + ": colour " + format_vector(lines.colour) + " is outside [0,1]");
    any_segment = any_segment || !lines.segments.empty();
  }
  if (!any_segment) c.fail("nothing to write: no triangles and no line segments");
}

//! Unit vertex normals: given ones normalised, or area-weighted face normals (the face
//! normal's cross product carries twice the area), +z where that sum vanishes.
std::vector<Vec3> vertex_normals(const GltfScene& scene) {
  if (!scene.normals.empty()) {
    std::vector<Vec3> normals;
    normals.reserve(scene.normals.size());
    for (const Vec3& n : scene.normals) normals.push_back(n.normalized());
    return normals;
  }
  std::vector<Vec3> sum(scene.positions.size(), Vec3::Zero());
  for (const Triangle& t : scene.triangles) {
    const Vec3& p0 = scene.positions[static_cast<std::size_t>(t[0])];
    const Vec3 cross = (scene.positions[static_cast<std::size_t>(t[1])] - p0)
                           .cross(scene.positions[static_cast<std::size_t>(t[2])] - p0);
    for (int k : t) sum[static_cast<std::size_t>(k)] += cross;
  }
  for (Vec3& n : sum) {
    const double length = n.norm();
    n = length > 0 && std::isfinite(length) ? Vec3(n / length) : Vec3::UnitZ();
  }
  return sum;
}

//! Appends buffer views and accessors to a model whose buffer 0 holds all the bytes.
class ModelBuilder {
 public:
  explicit ModelBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.resize(1); }

  //! A buffer view over `bytes` (4-byte aligned); target 0 for non-vertex data (images).
  int add_view(const void* bytes, std::size_t size, int target) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = size;
    view.target = target;
    const auto* first = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), first, first + size);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }

  //! A float32 VEC2/VEC3 accessor; with_bounds adds min/max (required for POSITION).
  template <int Dim>
  int add_floats(const std::vector<Eigen::Matrix<double, Dim, 1>>& values, bool with_bounds) {
    std::vector<float> packed;
    packed.reserve(values.size() * Dim);
    for (const auto& v : values)
      for (int k = 0; k < Dim; ++k) packed.push_back(static_cast<float>(v[k]));
    tinygltf::Accessor accessor;
    accessor.bufferView = add_view(packed.data(), packed.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = Dim == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_VEC3;
    accessor.count = values.size();
    if (with_bounds) {  // bounds of the float32 values as stored, so they match exactly
      accessor.minValues.assign(Dim, std::numeric_limits<double>::infinity());
      accessor.maxValues.assign(Dim, -std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < packed.size(); ++i) {
        double& lo = accessor.minValues[i % Dim];
        double& hi = accessor.maxValues[i % Dim];
        lo = std::min(lo, static_cast<double>(packed[i]));
        hi = std::max(hi, static_cast<double>(packed[i]));
      }
    }
    return push(accessor);
  }

  //! A float32 SCALAR vertex attribute accessor (a custom attribute).
  int add_scalars(const std::vector<double>& values) {
    std::vector<float> packed(values.begin(), values.end());
    tinygltf::Accessor accessor;
    accessor.bufferView = add_view(packed.data(), packed.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = TINYGLTF_TYPE_SCALAR;
    accessor.count = values.size();
    return push(accessor);
  }

  //! A uint32 SCALAR index accessor.
  int add_indices(const std::vector<std::uint32_t>& indices) {
    tinygltf::Accessor accessor;
    accessor.bufferView = add_view(indices.data(), indices.size() * sizeof(std::uint32_t),
                                   TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    accessor.type = TINYGLTF_TYPE_SCALAR;
    accessor.count = indices.size();
    return push(accessor);
  }

  int add_material(const std::string& name, const Eigen::Vector3d& colour, double roughness, int texture) {
    tinygltf::Material material;
    material.name = name;
    material.pbrMetallicRoughness.baseColorFactor = {colour.x(), colour.y(), colour.z(), 1.0};
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = roughness;
    material.pbrMetallicRoughness.baseColorTexture.index = texture;  // -1: none
    material.doubleSided = true;
    model_.materials.push_back(material);
    return static_cast<int>(model_.materials.size() - 1);
  }

  //! A mesh with one primitive, and a root node showing it.
  double node_scale = 1.0;  //!< every root node's uniform scale (GltfOptions::metres_per_unit)
  void add_mesh_node(const std::string& name, tinygltf::Primitive primitive) {
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(std::move(primitive));
    model_.meshes.push_back(std::move(mesh));
    tinygltf::Node node;
    node.name = name;
    node.mesh = static_cast<int>(model_.meshes.size() - 1);
    if (node_scale != 1.0) node.scale = {node_scale, node_scale, node_scale};
    model_.nodes.push_back(node);
    model_.scenes[0].nodes.push_back(static_cast<int>(model_.nodes.size() - 1));
  }

 private:
  int push(const tinygltf::Accessor& accessor) {
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size() - 1);
  }
  tinygltf::Model& model_;
};

//! The checkerboard as an embedded PNG image (in a buffer view, not a data: URI), with a
//! REPEAT sampler; returns the texture index.
int add_checkerboard(tinygltf::Model& model, ModelBuilder& builder, const GltfCheckerboard& board) {
  const std::vector<std::uint8_t> png = checkerboard_png(board.size, board.squares, board.colour_a, board.colour_b);
  tinygltf::Image image;
  image.name = "checkerboard";
  image.mimeType = "image/png";
  image.bufferView = builder.add_view(png.data(), png.size(), 0);
  model.images.push_back(image);
  tinygltf::Sampler sampler;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  model.samplers.push_back(sampler);
  tinygltf::Texture texture;
  texture.source = static_cast<int>(model.images.size() - 1);
  texture.sampler = static_cast<int>(model.samplers.size() - 1);
  model.textures.push_back(texture);
  return static_cast<int>(model.textures.size() - 1);
}

//! nlohmann's JSON as tinygltf's Value (for extras).
tinygltf::Value to_value(const nlohmann::json& j) {
  if (j.is_object()) {
    tinygltf::Value::Object o;
    for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = to_value(it.value());
    return tinygltf::Value(std::move(o));
  }
  if (j.is_array()) {
    tinygltf::Value::Array a;
    for (const nlohmann::json& e : j) a.push_back(to_value(e));
    return tinygltf::Value(std::move(a));
  }
  if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
  if (j.is_number_integer() && j.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
      j.get<std::int64_t>() <= std::numeric_limits<int>::max())
    return tinygltf::Value(j.get<int>());
  if (j.is_number()) return tinygltf::Value(j.get<double>());
  if (j.is_string()) return tinygltf::Value(j.get<std::string>());
  return tinygltf::Value();
}

tinygltf::Model build_model(const GltfScene& scene, const GltfOptions& options) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  model.scenes.resize(1);
  model.defaultScene = 0;
  ModelBuilder builder(model);
  builder.node_scale = options.metres_per_unit;

  if (!scene.triangles.empty()) {
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.attributes["POSITION"] = builder.add_floats(scene.positions, true);
    if (!scene.normals.empty() || options.compute_normals)
      primitive.attributes["NORMAL"] = builder.add_floats(vertex_normals(scene), false);
    if (!scene.texcoord0.empty()) primitive.attributes["TEXCOORD_0"] = builder.add_floats(scene.texcoord0, false);
    if (!scene.texcoord1.empty()) primitive.attributes["TEXCOORD_1"] = builder.add_floats(scene.texcoord1, false);
    if (!scene.colours.empty()) primitive.attributes["COLOR_0"] = builder.add_floats(scene.colours, false);
    for (const GltfScalarAttribute& a : scene.scalar_attributes)
      primitive.attributes[a.name] = builder.add_scalars(a.values);
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * scene.triangles.size());
    for (const Triangle& t : scene.triangles)
      for (int k : t) indices.push_back(static_cast<std::uint32_t>(k));
    primitive.indices = builder.add_indices(indices);
    const int texture = scene.checkerboard ? add_checkerboard(model, builder, *scene.checkerboard) : -1;
    primitive.material = builder.add_material(scene.name, Eigen::Vector3d::Ones(), options.roughness, texture);
    builder.add_mesh_node(scene.name, std::move(primitive));
    if (!scene.extras_json.empty()) model.meshes.back().extras = to_value(nlohmann::json::parse(scene.extras_json));
  }
  for (const GltfLines& lines : scene.lines) {
    if (lines.segments.empty()) continue;
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_LINE;
    primitive.attributes["POSITION"] = builder.add_floats(lines.positions, true);
    std::vector<std::uint32_t> indices;
    indices.reserve(2 * lines.segments.size());
    for (const auto& s : lines.segments)
      for (int k : s) indices.push_back(static_cast<std::uint32_t>(k));
    primitive.indices = builder.add_indices(indices);
    primitive.material = builder.add_material(lines.name, lines.colour, 1.0, -1);
    builder.add_mesh_node(lines.name, std::move(primitive));
  }
  std::vector<unsigned char>& data = model.buffers[0].data;
  data.resize((data.size() + 3) / 4 * 4, 0);
  return model;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* first = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), first, first + size);
}

}  // namespace

bool GltfOptions::is_valid(std::string* why) const {
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit)) {
    if (why) *why = "metres_per_unit " + std::to_string(metres_per_unit) + " must be positive and finite";
    return false;
  }
  if (!(roughness >= 0 && roughness <= 1)) {
    if (why) *why = "roughness " + std::to_string(roughness) + " is outside [0,1]";
    return false;
  }
  return true;
}

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

Eigen::Vector3d srgb_to_linear(const Eigen::Vector3d& c) {
  return {srgb_to_linear(c.x()), srgb_to_linear(c.y()), srgb_to_linear(c.z())};
}

std::vector<std::uint8_t> checkerboard_png(int size, int squares, const Eigen::Vector3d& colour_a,
                                           const Eigen::Vector3d& colour_b) {
  const std::string prefix = "checkerboard_png: ";
  if (size < 2 || size > 8192) throw InvalidInput(prefix + "size " + std::to_string(size) + " is outside [2, 8192]");
  if (squares < 2 || squares > size || squares % 2 != 0)
    throw InvalidInput(prefix + "squares " + std::to_string(squares) + " must be even and in [2, size]");
  if (!is_colour(colour_a) || !is_colour(colour_b))
    throw InvalidInput(prefix + "colours " + format_vector(colour_a) + " and " + format_vector(colour_b) +
                       " must lie in [0,1]");
  auto to_bytes = [](const Eigen::Vector3d& c) {
    std::array<std::uint8_t, 3> b{};
    for (int k = 0; k < 3; ++k) b[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(255 * c[k]));
    return b;
  };
  const auto a = to_bytes(colour_a), b = to_bytes(colour_b);
  const auto n = static_cast<std::size_t>(size);
  std::vector<std::uint8_t> pixels(n * n * 3);
  for (std::size_t y = 0; y < n; ++y)
    for (std::size_t x = 0; x < n; ++x) {
      const std::size_t sx = x * static_cast<std::size_t>(squares) / n, sy = y * static_cast<std::size_t>(squares) / n;
      std::memcpy(&pixels[(y * n + x) * 3], ((sx + sy) % 2 == 0 ? a : b).data(), 3);
    }
  std::vector<std::uint8_t> png;
  if (!stbi_write_png_to_func(append_bytes, &png, size, size, 3, pixels.data(), 3 * size) || png.empty())
    throw Error(prefix + "PNG encoding failed");
  return png;
}

void write_gltf(const std::filesystem::path& path, const GltfScene& scene, const GltfOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw IOError(path.string() + ": cannot write glTF: unknown extension '" + path.extension().string() +
                  "' (use .glb or .gltf)");
  check_scene(scene, options, Checker{path.string() + ": cannot write glTF: "});
  const tinygltf::Model model = build_model(scene, options);
  if (model.buffers[0].data.size() > std::numeric_limits<std::uint32_t>::max() / 2)
    throw InvalidInput(path.string() + ": cannot write glTF: " + std::to_string(model.buffers[0].data.size()) +
                       " bytes of buffer data exceed the 2 GiB this writer supports");
  const bool binary = ext == ".glb";
  tinygltf::TinyGLTF writer;
  std::ostringstream out(std::ios::binary);
  if (!writer.WriteGltfSceneToStream(&model, out, options.pretty_print && !binary, binary) || !out)
    throw IOError(path.string() + ": cannot write glTF: serialisation failed");
  write_file_atomically(path, out.str());
}

}  // namespace msp
