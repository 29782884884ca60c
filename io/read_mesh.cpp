#include "msp/io/read_mesh.h"

#include "msp/core/errors.h"
#include "msp/core/progress.h"
#include "msp/io/mesh_parsers.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

namespace msp {

const char* to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return "OBJ";
    case MeshFormat::off: return "OFF";
    case MeshFormat::ply: return "PLY";
    case MeshFormat::stl: return "STL";
  }
  return "?";
}

namespace {

using detail::fail;
using detail::MeshSoup;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

//! Exact-coordinate welding of STL corners (STL stores every triangle with its own corners).
void weld_stl_corners(MeshSoup& soup) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(soup.points.size());
  std::vector<Vec3> unique;
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Vec3& p = soup.points[i];
    auto [it, inserted] = index.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(unique.size()));
    if (inserted) unique.push_back(p);
    remap[i] = it->second;
  }
  for (std::int64_t& v : soup.face_vertices)
    if (v >= 0 && static_cast<std::size_t>(v) < remap.size()) v = remap[static_cast<std::size_t>(v)];
  soup.points = std::move(unique);
}

MeshFormat format_of(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  fail(path, "unsupported file extension '" + ext + "' (msp reads .obj, .off, .ply, .stl)");
}

//! The file exists, is a readable regular file and not empty; returns its size in bytes.
std::uint64_t check_readable_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (!fs::is_regular_file(path, ec)) fail(path, "not a regular file");
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot determine the file size: " + ec.message());
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail(path, "cannot open the file for reading (permissions?)");
  }
  if (size == 0) fail(path, "the file is empty");
  return size;
}

//! The file's bytes, mapped read-only (no copy; the parsers work on the bytes).
class MappedFile {
 public:
  MappedFile(const std::string& path, std::uint64_t size) : size_(static_cast<std::size_t>(size)) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, std::string("cannot open the file for reading: ") + std::strerror(errno));
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (p == MAP_FAILED) fail(path, std::string("cannot map the file into memory: ") + std::strerror(errno));
    data_ = static_cast<const char*>(p);
  }
  ~MappedFile() { ::munmap(const_cast<char*>(data_), size_); }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view bytes() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_;
};

void parse(const MeshFile& file, std::string_view bytes, Progress* progress, MeshSoup& soup) {
  const detail::ParseInput in{file.path, bytes, progress};
  switch (file.format) {
    case MeshFormat::obj: return detail::parse_obj(in, soup);
    case MeshFormat::off: return detail::parse_off(in, soup);
    case MeshFormat::ply: return detail::parse_ply(in, soup);
    case MeshFormat::stl: return detail::parse_stl(in, soup);
  }
}

//! What was read agrees with what the file declares, every face has ≥ 3 vertices in range.
void check_soup(const MeshFile& file, const MeshSoup& soup) {
  const std::string& path = file.path;
  const std::size_t n_faces = soup.n_faces();
  if (soup.declared_vertices >= 0 && soup.points.size() != static_cast<std::size_t>(soup.declared_vertices))
    fail(path, "truncated or malformed: the file declares " + std::to_string(soup.declared_vertices) + " vertices but " +
                   std::to_string(soup.points.size()) + " could be read");
  if (soup.declared_faces >= 0 && n_faces != static_cast<std::size_t>(soup.declared_faces))
    fail(path, "truncated or malformed: the file declares " + std::to_string(soup.declared_faces) + " faces but " +
                   std::to_string(n_faces) + " could be read");
  if (n_faces == 0) fail(path, "contains no faces (an empty mesh, a point cloud, or not a mesh file)");
  if (soup.points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    fail(path, "has " + std::to_string(soup.points.size()) + " vertices, more than msp's 32-bit indices hold");

  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::size_t b = soup.face_start[f], e = soup.face_start[f + 1];
    if (e - b < 3)
      fail(path, "face " + std::to_string(f) + " has " + std::to_string(e - b) +
                     " vertices (at least 3 needed; a truncated or malformed face line?)");
    for (std::size_t k = b; k < e; ++k) {
      const std::int64_t v = soup.face_vertices[k];
      if (v < 0 || static_cast<std::uint64_t>(v) >= soup.points.size())
        fail(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " but the file has " +
                       std::to_string(soup.points.size()) + " vertices (indices from 0)");
      const std::int64_t t = soup.face_uv.empty() ? -1 : soup.face_uv[k];
      if (!soup.face_uv.empty() && t != -1 && (t < 0 || static_cast<std::uint64_t>(t) >= soup.uv.size()))
        fail(path, "face " + std::to_string(f) + " refers to texture coordinate " + std::to_string(t) +
                       " but the file has " + std::to_string(soup.uv.size()) + " (indices from 0)");
    }
  }
}

//! Fan triangulation of polygons (quads along their shorter diagonal) into file.mesh, with each
//! triangle corner's OBJ texture coordinate when the file has them.
void triangulate_soup(MeshSoup& soup, MeshFile& file) {
  const std::size_t n_faces = soup.n_faces();
  file.file_faces = n_faces;
  file.mesh.points = std::move(soup.points);
  auto& tris = file.mesh.triangles;
  tris.reserve(soup.face_vertices.size() - 2 * n_faces);
  file.source_face.reserve(tris.capacity());
  const bool uv = !soup.face_uv.empty();
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  auto add = [&](std::size_t f, std::size_t a, std::size_t b, std::size_t c) {  // corner positions in the soup
    tris.push_back({static_cast<int>(soup.face_vertices[a]), static_cast<int>(soup.face_vertices[b]),
                    static_cast<int>(soup.face_vertices[c])});
    file.source_face.push_back(static_cast<int>(f));
    if (!uv) return;
    for (std::size_t k : {a, b, c}) {
      const std::int64_t t = soup.face_uv[k];
      file.corner_uv.push_back(t < 0 ? std::array<double, 2>{nan, nan} : soup.uv[static_cast<std::size_t>(t)]);
    }
  };
  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::size_t b = soup.face_start[f], n = soup.face_start[f + 1] - b;
    if (n > 3) ++file.polygons_triangulated;
    if (n == 4) {
      const auto& P = file.mesh.points;
      auto at = [&](std::size_t k) { return P[static_cast<std::size_t>(soup.face_vertices[b + k])]; };
      const std::size_t s = (at(0) - at(2)).squaredNorm() <= (at(1) - at(3)).squaredNorm() ? 0 : 1;
      add(f, b + s, b + s + 1, b + (s + 2) % 4);
      add(f, b + s, b + (s + 2) % 4, b + (s + 3) % 4);
      continue;
    }
    for (std::size_t k = 1; k + 1 < n; ++k) add(f, b, b + k, b + k + 1);
  }
}

}  // namespace

MeshFile read_mesh(const std::string& path, const ReadOptions& options) {
  const std::string name = std::filesystem::path(path).filename().string();
  MeshFile file;
  file.path = path;
  file.format = format_of(path);
  const std::uint64_t size = check_readable_file(path);
  MeshSoup soup;
  {
    const MappedFile bytes(path, size);
    if (options.progress) options.progress->start("reading " + name, static_cast<std::size_t>(size));
    parse(file, bytes.bytes(), options.progress, soup);
    if (options.progress) options.progress->finish();
  }
  file.binary = soup.binary;

  check_soup(file, soup);
  if (file.format == MeshFormat::stl) weld_stl_corners(soup);
  triangulate_soup(soup, file);
  return file;
}

}  // namespace msp
