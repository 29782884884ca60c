#include "msp/io/uv_mesh_file.h"

#include <tiny_gltf.h>  // Debian's libtinygltf.so (no TINYGLTF_IMPLEMENTATION here)

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include "msp/core/errors.h"

namespace msp {

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

//! Splits a line into whitespace-separated tokens.
std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t j = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > j) out.push_back(line.substr(j, i - j));
  }
  return out;
}

struct ObjParser {
  const std::string& path;
  std::size_t line = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw IOError(path + ":" + std::to_string(line) + ": " + what);
  }
  double number(std::string_view s) const {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars takes no '+'
    double x = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x))
      fail("not a finite number: '" + std::string(s) + "'");
    return x;
  }
  //! A 1-based (or negative, relative) OBJ index into a list of `count` elements → 0-based.
  int index(std::string_view s, std::size_t count, const char* what) const {
    long i = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
    if (ec != std::errc() || end != s.data() + s.size() || i == 0)
      fail(std::string("bad ") + what + " index '" + std::string(s) + "'");
    const long n = static_cast<long>(count), k = i > 0 ? i - 1 : n + i;
    if (k < 0 || k >= n)
      fail(std::string(what) + " index " + std::to_string(i) + " out of range (" + std::to_string(n) +
           " defined so far)");
    return static_cast<int>(k);
  }
};

UvMeshFile read_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot open the file");
  UvMeshFile f;
  f.path = path;
  ObjParser p{path};
  std::string text;
  while (std::getline(in, text)) {
    ++p.line;
    const std::vector<std::string_view> t = tokens(text);
    if (t.empty() || t[0].front() == '#') continue;
    if (t[0] == "v") {
      if (t.size() < 4) p.fail("a vertex needs 3 coordinates");
      f.mesh.points.emplace_back(p.number(t[1]), p.number(t[2]), p.number(t[3]));
    } else if (t[0] == "vt") {
      if (t.size() < 3) p.fail("a texture coordinate needs 2 values");
      f.uvs.emplace_back(p.number(t[1]), p.number(t[2]));
    } else if (t[0] == "f") {
      if (t.size() < 4) p.fail("a face needs at least 3 corners");
      std::vector<std::array<int, 2>> corners;
      for (std::size_t k = 1; k < t.size(); ++k) {
        const std::string_view c = t[k];
        const std::size_t s1 = c.find('/');
        if (s1 == std::string_view::npos || s1 + 1 >= c.size() || c[s1 + 1] == '/')
          p.fail("face corner '" + std::string(c) + "' has no texture coordinate (expected v/vt or v/vt/vn)");
        const std::size_t s2 = c.find('/', s1 + 1);
        const std::string_view vt =
            c.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
        corners.push_back({p.index(c.substr(0, s1), f.mesh.points.size(), "vertex"),
                           p.index(vt, f.uvs.size(), "texture coordinate")});
      }
      if (corners.size() > 3) ++f.polygons_triangulated;
      for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
        f.mesh.triangles.push_back({corners[0][0], corners[k][0], corners[k + 1][0]});
        f.corner_uv.insert(f.corner_uv.end(), {corners[0][1], corners[k][1], corners[k + 1][1]});
      }
    }
  }
  if (in.bad()) throw IOError(path + ": read error");
  if (f.mesh.triangles.empty()) throw IOError(path + ": no faces");
  return f;
}

//! Element i, component c of a float (or normalised integer) accessor.
double accessor_value(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t i, int c, int n_components,
                      const std::string& path) {
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const tinygltf::Buffer& b = m.buffers.at(static_cast<std::size_t>(v.buffer));
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  const std::size_t stride = v.byteStride ? v.byteStride : static_cast<std::size_t>(size * n_components);
  const std::size_t at = v.byteOffset + a.byteOffset + i * stride + static_cast<std::size_t>(c * size);
  if (size <= 0 || at + static_cast<std::size_t>(size) > b.data.size())
    throw IOError(path + ": accessor outside its buffer");
  const unsigned char* d = b.data.data() + at;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float x;
      std::memcpy(&x, d, 4);
      return x;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return a.normalized ? d[0] / 255.0 : d[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t x;
      std::memcpy(&x, d, 2);
      return a.normalized ? x / 65535.0 : x;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t x;
      std::memcpy(&x, d, 4);
      return x;
    }
    default:
      throw IOError(path + ": unsupported accessor component type " + std::to_string(a.componentType));
  }
}

const tinygltf::Accessor& attribute(const tinygltf::Model& m, const tinygltf::Primitive& p, const char* name,
                                    const std::string& path) {
  const auto it = p.attributes.find(name);
  if (it == p.attributes.end()) throw IOError(path + ": a triangle primitive has no " + std::string(name));
  const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(it->second));
  if (a.bufferView < 0) throw IOError(path + ": " + name + " accessor without a buffer view");
  return a;
}

UvMeshFile read_gltf(const std::string& path, bool binary) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const bool loaded =
      binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path) : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!loaded) throw IOError(path + ": cannot read glTF: " + err);
  UvMeshFile f;
  f.path = path;
  std::map<std::array<double, 3>, int> weld;  // bit-identical positions → one mesh vertex
  for (const tinygltf::Mesh& mesh : m.meshes)
    for (const tinygltf::Primitive& prim : mesh.primitives) {
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES) continue;  // lines, points: no surface
      const tinygltf::Accessor& pos = attribute(m, prim, "POSITION", path);
      const tinygltf::Accessor& tex = attribute(m, prim, "TEXCOORD_0", path);
      if (tex.count != pos.count) throw IOError(path + ": TEXCOORD_0 and POSITION differ in count");
      std::vector<int> vertex(pos.count), uv(pos.count);
      for (std::size_t i = 0; i < pos.count; ++i) {
        std::array<double, 3> x{};
        for (int c = 0; c < 3; ++c) x[static_cast<std::size_t>(c)] = accessor_value(m, pos, i, c, 3, path);
        const auto [it, fresh] = weld.emplace(x, static_cast<int>(f.mesh.points.size()));
        if (fresh)
          f.mesh.points.emplace_back(x[0], x[1], x[2]);
        else
          ++f.welded_vertices;
        vertex[i] = it->second;
        uv[i] = static_cast<int>(f.uvs.size());
        f.uvs.emplace_back(accessor_value(m, tex, i, 0, 2, path), accessor_value(m, tex, i, 1, 2, path));
      }
      std::vector<std::size_t> index;
      if (prim.indices >= 0) {
        const tinygltf::Accessor& ia = m.accessors.at(static_cast<std::size_t>(prim.indices));
        for (std::size_t i = 0; i < ia.count; ++i)
          index.push_back(static_cast<std::size_t>(accessor_value(m, ia, i, 0, 1, path)));
      } else {
        for (std::size_t i = 0; i < pos.count; ++i) index.push_back(i);
      }
      if (index.size() % 3 != 0) throw IOError(path + ": triangle index count not a multiple of 3");
      for (std::size_t i = 0; i < index.size(); i += 3) {
        for (std::size_t k = 0; k < 3; ++k)
          if (index[i + k] >= pos.count)
            throw IOError(path + ": index " + std::to_string(index[i + k]) + " out of range");
        f.mesh.triangles.push_back({vertex[index[i]], vertex[index[i + 1]], vertex[index[i + 2]]});
        f.corner_uv.insert(f.corner_uv.end(), {uv[index[i]], uv[index[i + 1]], uv[index[i + 2]]});
      }
    }
  if (f.mesh.triangles.empty()) throw IOError(path + ": no triangle primitives");
  return f;
}

//! Merge vertices with bit-identical positions (the first of each keeps its index order).
void weld_positions(UvMeshFile& f) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> to(f.mesh.points.size());
  std::vector<Vec3> points;
  for (std::size_t v = 0; v < f.mesh.points.size(); ++v) {
    const Vec3& p = f.mesh.points[v];
    const auto [it, fresh] = index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(points.size()));
    if (fresh) points.push_back(p);
    to[v] = it->second;
  }
  f.welded_vertices += f.mesh.points.size() - points.size();
  f.mesh.points = std::move(points);
  for (Triangle& t : f.mesh.triangles)
    for (int& v : t) v = to[static_cast<std::size_t>(v)];
}

}  // namespace

UvMeshFile read_uv_mesh(const std::string& path, const UvMeshReadOptions& options) {
  if (std::filesystem::is_directory(path)) throw IOError(path + ": is a directory, not a mesh file");
  if (!std::filesystem::exists(path)) throw IOError(path + ": no such file");
  const std::string e = lower_extension(path);
  if (e == ".obj") {
    UvMeshFile f = read_obj(path);
    if (options.weld) weld_positions(f);
    return f;
  }
  if (e == ".gltf" || e == ".glb") return read_gltf(path, e == ".glb");
  throw IOError(path + ": unsupported extension '" + e + "' for a mesh with UVs (expected .obj, .gltf or .glb)");
}

}  // namespace msp
