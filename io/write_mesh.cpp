#include "msp/io/write_mesh.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>

#include "msp/core/errors.h"
#include "msp/io/atomic_file.h"

namespace msp {

namespace {

//! The shortest decimal that reads back to x exactly (std::to_chars without a precision).
void put(std::string& s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

void put(std::string& s, int i) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, i);
  s.append(buf, r.ptr);
}

void put_point(std::string& s, const Vec3& p) { put(s, p.x()), s += ' ', put(s, p.y()), s += ' ', put(s, p.z()); }

std::string encode_obj(const TriangleMesh& m) {
  std::string s = "# msp\n";
  for (const Vec3& p : m.points) s += "v ", put_point(s, p), s += '\n';
  for (const Triangle& t : m.triangles)
    s += "f ", put(s, t[0] + 1), s += ' ', put(s, t[1] + 1), s += ' ', put(s, t[2] + 1), s += '\n';
  return s;
}

void put_faces_0(std::string& s, const TriangleMesh& m) {
  for (const Triangle& t : m.triangles)
    s += "3 ", put(s, t[0]), s += ' ', put(s, t[1]), s += ' ', put(s, t[2]), s += '\n';
}

std::string encode_off(const TriangleMesh& m) {
  std::string s = "OFF\n" + std::to_string(m.n_vertices()) + ' ' + std::to_string(m.n_faces()) + " 0\n";
  for (const Vec3& p : m.points) put_point(s, p), s += '\n';
  put_faces_0(s, m);
  return s;
}

std::string encode_ply(const TriangleMesh& m) {
  std::string s = "ply\nformat ascii 1.0\ncomment msp\nelement vertex " + std::to_string(m.n_vertices()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(m.n_faces()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& p : m.points) put_point(s, p), s += '\n';
  put_faces_0(s, m);
  return s;
}

std::string encode_stl(const TriangleMesh& m) {
  std::string s = "solid msp\n";
  for (const Triangle& t : m.triangles) {
    const Vec3 &a = m.points[static_cast<std::size_t>(t[0])], &b = m.points[static_cast<std::size_t>(t[1])],
               &c = m.points[static_cast<std::size_t>(t[2])];
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    s += "facet normal ", put_point(s, len > 0 ? Vec3(n / len) : Vec3::Zero()), s += "\n outer loop\n";
    for (const Vec3* p : {&a, &b, &c}) s += "  vertex ", put_point(s, *p), s += '\n';
    s += " endloop\nendfacet\n";
  }
  s += "endsolid msp\n";
  return s;
}

}  // namespace

void write_mesh(const TriangleMesh& mesh, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string bytes;
  if (ext == ".obj")
    bytes = encode_obj(mesh);
  else if (ext == ".off")
    bytes = encode_off(mesh);
  else if (ext == ".ply")
    bytes = encode_ply(mesh);
  else if (ext == ".stl")
    bytes = encode_stl(mesh);
  else
    throw IOError(path + ": unsupported file extension '" + ext + "' for a mesh (msp writes .obj, .off, .ply, .stl)");
  write_file_atomically(path, bytes);
}

}  // namespace msp
