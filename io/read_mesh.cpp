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

}  // namespace

MeshFile read_mesh(const std::string& path, const ReadOptions& options) {
  namespace fs = std::filesystem;
  MeshFile file;
  file.path = path;
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext == ".obj") file.format = MeshFormat::obj;
  else if (ext == ".off") file.format = MeshFormat::off;
  else if (ext == ".ply") file.format = MeshFormat::ply;
  else if (ext == ".stl") file.format = MeshFormat::stl;
  else fail(path, "unsupported file extension '" + ext + "' (msp reads .obj, .off, .ply, .stl)");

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

  if (options.progress) options.progress->start("checking " + fs::path(path).filename().string());
  detail::FileExpectations expect;
  if (file.format == MeshFormat::obj) expect = detail::precheck_obj(path);
  if (file.format == MeshFormat::off) expect = detail::precheck_off(path, size);
  if (file.format == MeshFormat::ply) expect = detail::precheck_ply(path, size);
  if (file.format == MeshFormat::stl) expect = detail::precheck_stl(path, size);
  file.binary = expect.binary;

  SoupImporter soup;
  soup.progress = options.progress;
  if (options.progress) options.progress->start("reading " + fs::path(path).filename().string(), expect.faces.value_or(0));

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
  };
  om::IO::Options om_options;
  bool ok = false;
  {
    MuteOpenMeshLog mute;
    try {
      ok = om::IO::IOManager().read(path, soup, om_options);
    } catch (const std::exception& e) {
      fail(path, std::string("the ") + to_string(file.format) + " reader failed: " + e.what());
    }
  }
  if (options.progress) options.progress->finish();
  if (!ok) {
    std::string why = file.binary ? " (truncated or corrupt binary data?)" : "";
    fail(path, std::string("cannot parse the file as ") + to_string(file.format) + why);
  }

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
  if (file.format == MeshFormat::stl) weld_stl_corners(soup);

  // Fan triangulation of polygons (quads along their shorter diagonal).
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
  return file;
}

}  // namespace msp
