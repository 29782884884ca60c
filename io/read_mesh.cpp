#include "msp/io/read_mesh.h"

#include "msp/core/errors.h"
#include "msp/io/file_precheck.h"
#include "msp/core/progress.h"

// OpenMesh: MeshIO.hh must come first (it registers the readers).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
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

namespace om = OpenMesh;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw IOError(path + ": " + what); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

//! Collects what OpenMesh's readers find, exactly as stored: no welding, no face refused.
class SoupImporter final : public om::IO::BaseImporter {
 public:
  std::vector<Vec3> points;
  std::vector<int> face_vertices;       // concatenated polygons
  std::vector<std::size_t> face_start{0};
  std::size_t expected_faces = 0;       // for the progress display only
  Progress* progress = nullptr;

  om::VertexHandle add_vertex(const om::Vec3f& p) override { return add_vertex(om::Vec3d(p)); }
  om::VertexHandle add_vertex(const om::Vec3d& p) override {
    points.emplace_back(p[0], p[1], p[2]);
    return om::VertexHandle(static_cast<int>(points.size() - 1));
  }
  om::VertexHandle add_vertex() override { return add_vertex(om::Vec3d(0, 0, 0)); }
  void set_point(om::VertexHandle vh, const om::Vec3f& p) override {  // ASCII PLY: add_vertex(), then set_point
    if (vh.idx() >= 0 && static_cast<std::size_t>(vh.idx()) < points.size())
      points[static_cast<std::size_t>(vh.idx())] = Vec3(p[0], p[1], p[2]);
  }
  om::FaceHandle add_face(const VHandles& indices) override {
    for (const auto& vh : indices) face_vertices.push_back(vh.idx());
    face_start.push_back(face_vertices.size());
    const std::size_t n = face_start.size() - 1;
    if (progress && (n & 0x3fff) == 0) progress->update(n);
    return om::FaceHandle(static_cast<int>(n - 1));
  }
  std::size_t n_vertices() const override { return points.size(); }
  std::size_t n_faces() const override { return face_start.size() - 1; }
  std::size_t n_edges() const override { return 0; }
  void reserve(unsigned int, unsigned int, unsigned int) override {}  // counts are untrusted
  bool is_triangle_mesh() const override { return false; }

  // Attributes msp does not use: accepted and ignored.
  om::HalfedgeHandle add_edge(om::VertexHandle, om::VertexHandle) override { return om::HalfedgeHandle(-1); }
  om::FaceHandle add_face(om::HalfedgeHandle) override { return om::FaceHandle(-1); }
  void add_face_texcoords(om::FaceHandle, om::VertexHandle, const std::vector<om::Vec2f>&) override {}
  void add_face_texcoords(om::FaceHandle, om::VertexHandle, const std::vector<om::Vec3f>&) override {}
  void set_face_texindex(om::FaceHandle, int) override {}
  void set_halfedge(om::VertexHandle, om::HalfedgeHandle) override {}
  void set_normal(om::VertexHandle, const om::Vec3f&) override {}
  void set_normal(om::VertexHandle, const om::Vec3d&) override {}
  void set_color(om::VertexHandle, const om::Vec3uc&) override {}
  void set_color(om::VertexHandle, const om::Vec4uc&) override {}
  void set_color(om::VertexHandle, const om::Vec3f&) override {}
  void set_color(om::VertexHandle, const om::Vec4f&) override {}
  void set_texcoord(om::VertexHandle, const om::Vec2f&) override {}
  void set_status(om::VertexHandle, const om::Attributes::StatusInfo&) override {}
  void set_next(om::HalfedgeHandle, om::HalfedgeHandle) override {}
  void set_face(om::HalfedgeHandle, om::FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(om::HalfedgeHandle, const om::Vec2f&) override {}
  void set_texcoord(om::VertexHandle, const om::Vec3f&) override {}
  void set_texcoord(om::HalfedgeHandle, const om::Vec3f&) override {}
  void set_status(om::HalfedgeHandle, const om::Attributes::StatusInfo&) override {}
  void set_color(om::EdgeHandle, const om::Vec3uc&) override {}
  void set_color(om::EdgeHandle, const om::Vec4uc&) override {}
  void set_color(om::EdgeHandle, const om::Vec3f&) override {}
  void set_color(om::EdgeHandle, const om::Vec4f&) override {}
  void set_status(om::EdgeHandle, const om::Attributes::StatusInfo&) override {}
  void set_normal(om::FaceHandle, const om::Vec3f&) override {}
  void set_normal(om::FaceHandle, const om::Vec3d&) override {}
  void set_color(om::FaceHandle, const om::Vec3uc&) override {}
  void set_color(om::FaceHandle, const om::Vec4uc&) override {}
  void set_color(om::FaceHandle, const om::Vec3f&) override {}
  void set_color(om::FaceHandle, const om::Vec4f&) override {}
  void set_status(om::FaceHandle, const om::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
};

//! Exact-coordinate welding of STL corners (STL stores every triangle with its own corners).
void weld_stl_corners(SoupImporter& soup) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(soup.points.size());
  std::vector<Vec3> unique;
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Vec3& p = soup.points[i];
    auto [it, inserted] = index.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(unique.size()));
    if (inserted) unique.push_back(p);
    remap[i] = it->second;
  }
  for (int& v : soup.face_vertices)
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

detail::FileExpectations precheck(const std::string& path, MeshFormat format, std::uint64_t size) {
  switch (format) {
    case MeshFormat::obj: return detail::precheck_obj(path);
    case MeshFormat::off: return detail::precheck_off(path, size);
    case MeshFormat::ply: return detail::precheck_ply(path, size);
    case MeshFormat::stl: return detail::precheck_stl(path, size);
  }
  return {};
}

// OpenMesh writes its complaints to its global log streams; msp reports its own errors,
// so they are muted during the read and restored afterwards.
struct MuteOpenMeshLog {
  bool err = omerr().is_enabled(), log = omlog().is_enabled(), out = omout().is_enabled();
  MuteOpenMeshLog() {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~MuteOpenMeshLog() {
    if (err) omerr().enable();
    if (log) omlog().enable();
    if (out) omout().enable();
  }
  MuteOpenMeshLog(const MuteOpenMeshLog&) = delete;
  MuteOpenMeshLog& operator=(const MuteOpenMeshLog&) = delete;
};

void read_with_openmesh(const MeshFile& file, SoupImporter& soup) {
  om::IO::Options om_options;
  bool ok = false;
  {
    MuteOpenMeshLog mute;
    try {
      ok = om::IO::IOManager().read(file.path, soup, om_options);
    } catch (const std::exception& e) {
      fail(file.path, std::string("the ") + to_string(file.format) + " reader failed: " + e.what());
    }
  }
  if (!ok) {
    std::string why = file.binary ? " (truncated or corrupt binary data?)" : "";
    fail(file.path, std::string("cannot parse the file as ") + to_string(file.format) + why);
  }
}

//! What was read agrees with what the file declares, every face has ≥ 3 vertices in range.
void check_soup(const MeshFile& file, const detail::FileExpectations& expect, const SoupImporter& soup) {
  const std::string& path = file.path;
  const std::size_t n_faces = soup.face_start.size() - 1;
  const char* declared = file.format == MeshFormat::obj ? "has" : "declares";
  if (expect.vertices && soup.points.size() != *expect.vertices && file.format != MeshFormat::stl)
    fail(path, std::string("truncated or malformed: the file ") + declared + " " + std::to_string(*expect.vertices) +
                   " vertices but " + std::to_string(soup.points.size()) + " could be read");
  if (expect.faces && n_faces != *expect.faces)
    fail(path, std::string("truncated or malformed: the file ") + declared + " " + std::to_string(*expect.faces) +
                   " faces but " + std::to_string(n_faces) + " could be read");
  if (n_faces == 0) fail(path, "contains no faces (an empty mesh, a point cloud, or not a mesh file)");

  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::size_t b = soup.face_start[f], e = soup.face_start[f + 1];
    if (e - b < 3)
      fail(path, "face " + std::to_string(f) + " has " + std::to_string(e - b) +
                     " vertices (at least 3 needed; a truncated or malformed face line?)");
    for (std::size_t k = b; k < e; ++k) {
      const int v = soup.face_vertices[k];
      if (v < 0 || static_cast<std::size_t>(v) >= soup.points.size())
        fail(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " but the file has " +
                       std::to_string(soup.points.size()) + " vertices (indices from 0)");
    }
  }
}

//! Fan triangulation of polygons (quads along their shorter diagonal) into file.mesh.
void triangulate_soup(SoupImporter& soup, MeshFile& file) {
  const std::size_t n_faces = soup.face_start.size() - 1;
  file.file_faces = n_faces;
  file.mesh.points = std::move(soup.points);
  auto& tris = file.mesh.triangles;
  tris.reserve(n_faces);
  file.source_face.reserve(n_faces);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const int* v = soup.face_vertices.data() + soup.face_start[f];
    const std::size_t n = soup.face_start[f + 1] - soup.face_start[f];
    if (n > 3) ++file.polygons_triangulated;
    if (n == 4) {
      const auto& P = file.mesh.points;
      const bool d02 = (P[v[0]] - P[v[2]]).squaredNorm() <= (P[v[1]] - P[v[3]]).squaredNorm();
      const int s = d02 ? 0 : 1;
      tris.push_back({v[s], v[s + 1], v[(s + 2) % 4]});
      tris.push_back({v[s], v[(s + 2) % 4], v[(s + 3) % 4]});
      file.source_face.insert(file.source_face.end(), 2, static_cast<int>(f));
      continue;
    }
    for (std::size_t k = 1; k + 1 < n; ++k) {
      tris.push_back({v[0], v[k], v[k + 1]});
      file.source_face.push_back(static_cast<int>(f));
    }
  }
}

}  // namespace

MeshFile read_mesh(const std::string& path, const ReadOptions& options) {
  const std::string name = std::filesystem::path(path).filename().string();
  MeshFile file;
  file.path = path;
  file.format = format_of(path);
  const std::uint64_t size = check_readable_file(path);

  if (options.progress) options.progress->start("checking " + name);
  const detail::FileExpectations expect = precheck(path, file.format, size);
  file.binary = expect.binary;

  SoupImporter soup;
  soup.progress = options.progress;
  if (options.progress) options.progress->start("reading " + name, expect.faces.value_or(0));
  read_with_openmesh(file, soup);
  if (options.progress) options.progress->finish();

  check_soup(file, expect, soup);
  if (file.format == MeshFormat::stl) weld_stl_corners(soup);
  triangulate_soup(soup, file);
  return file;
}

}  // namespace msp
