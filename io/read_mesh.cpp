#include "io/read_mesh.h"

#include "io/errors.h"
#include "io/progress.h"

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
#include <sstream>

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
  void set_point(om::VertexHandle, const om::Vec3f&) override {}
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

//! Element counts a file's header promises, checked before OpenMesh sees the file so that a
//! corrupt header can neither exhaust memory (OpenMesh reserves what the header says) nor
//! pass for a complete file.
struct HeaderCounts {
  bool known = false;
  std::uint64_t vertices = 0;
  std::uint64_t faces = 0;
  bool binary = false;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string read_prefix(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string buf(n, '\0');
  in.read(buf.data(), static_cast<std::streamsize>(n));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return buf;
}

// A count is plausible when the smallest possible encoding of that many elements fits in the
// file; `min_bytes` is that smallest encoding per element.
void check_plausible(const std::string& path, const char* what, std::uint64_t count, std::uint64_t min_bytes,
                     std::uint64_t available) {
  if (min_bytes > 0 && count > available / min_bytes)
    fail(path, "truncated or corrupt header: it declares " + std::to_string(count) + " " + what + ", which need at least " +
                   std::to_string(count) + " x " + std::to_string(min_bytes) + " bytes, but the file has only " +
                   std::to_string(available) + " bytes after the header");
}

HeaderCounts sniff_off(const std::string& path, std::uint64_t size) {
  const std::string head = read_prefix(path, 4096);
  std::istringstream in(head);
  std::string tok;
  auto next = [&]() -> bool {
    while (in >> tok) {
      if (tok[0] == '#') {
        std::string rest;
        std::getline(in, rest);
        continue;
      }
      return true;
    }
    return false;
  };
  HeaderCounts h;
  if (!next() || tok.size() < 3 || tok.compare(tok.size() - 3, 3, "OFF") != 0)
    fail(path, "not an OFF file (the first word is not OFF, COFF, NOFF, STOFF or 4OFF)");
  const auto header_pos = in.tellg();
  if (next() && tok == "BINARY") {
    h.binary = true;
  } else {
    in.clear();
    in.seekg(header_pos);
  }
  long long nv = -1, nf = -1, ne = -1;
  if (h.binary) return h;  // binary counts are binary integers; OpenMesh checks them, we check after reading
  if (!(in >> nv >> nf >> ne) || nv < 0 || nf < 0)
    fail(path, "malformed OFF header: expected three non-negative counts (vertices faces edges)");
  const std::uint64_t after = in.tellg() < 0 ? 0 : size - static_cast<std::uint64_t>(in.tellg());
  // Smallest ASCII vertex "0 0 0\n" is 6 bytes, smallest face "3 0 1 2\n" 8 bytes.
  check_plausible(path, "vertices", static_cast<std::uint64_t>(nv), 6, after + 1);
  check_plausible(path, "faces", static_cast<std::uint64_t>(nf), 8, after + 1);
  h.known = true;
  h.vertices = static_cast<std::uint64_t>(nv);
  h.faces = static_cast<std::uint64_t>(nf);
  return h;
}

std::uint64_t ply_type_size(const std::string& t) {
  static const std::map<std::string, std::uint64_t> sizes{
      {"char", 1},   {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},  {"ushort", 2},
      {"int16", 2},  {"uint16", 2}, {"int", 4},    {"uint", 4},    {"int32", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

HeaderCounts sniff_ply(const std::string& path, std::uint64_t size) {
  const std::string head = read_prefix(path, 1 << 16);
  const auto end = head.find("end_header");
  if (head.compare(0, 3, "ply") != 0) fail(path, "not a PLY file (it does not start with 'ply')");
  if (end == std::string::npos) fail(path, "truncated PLY header: no 'end_header' line");
  std::istringstream in(head.substr(0, end));
  std::string line;
  HeaderCounts h;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t min_bytes = 0;
  };
  std::vector<Element> elements;
  bool ascii = true;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format") {
      std::string f;
      ls >> f;
      ascii = f == "ascii";
      h.binary = !ascii;
    } else if (key == "element") {
      Element e;
      long long n = -1;
      ls >> e.name >> n;
      if (n < 0) fail(path, "malformed PLY header line '" + line + "'");
      e.count = static_cast<std::uint64_t>(n);
      elements.push_back(e);
    } else if (key == "property" && !elements.empty()) {
      std::string type;
      ls >> type;
      std::uint64_t bytes = 2;  // ASCII: a digit and a separator
      if (!ascii) {
        if (type == "list") {
          std::string count_type;
          ls >> count_type;
          type = count_type;
        }
        bytes = ply_type_size(type);
        if (bytes == 0) fail(path, "PLY header: unknown property type '" + type + "'");
      }
      elements.back().min_bytes += bytes;
    }
  }
  std::uint64_t after = size - std::min<std::uint64_t>(size, end + 10);
  for (const Element& e : elements) {
    check_plausible(path, (e.name + " elements").c_str(), e.count, std::max<std::uint64_t>(e.min_bytes, 1), after + 1);
    const std::uint64_t used = e.count * std::max<std::uint64_t>(e.min_bytes, 1);
    after -= std::min(after, used);
    if (e.name == "vertex") h.vertices = e.count;
    if (e.name == "face") h.faces = e.count;
  }
  h.known = true;
  return h;
}

HeaderCounts sniff_stl(const std::string& path, std::uint64_t size) {
  const std::string head = read_prefix(path, 84);
  HeaderCounts h;
  std::uint32_t n = 0;
  if (head.size() >= 84) std::memcpy(&n, head.data() + 80, 4);
  const bool binary_size_matches = head.size() >= 84 && 84 + 50 * static_cast<std::uint64_t>(n) == size;
  std::size_t first = head.find_first_not_of(" \t\r\n");
  const bool says_solid = first != std::string::npos && lower(head.substr(first, 5)) == "solid";
  if (binary_size_matches) {
    h.binary = true;
    h.known = true;
    h.faces = n;
    return h;
  }
  if (says_solid) {
    const std::uint64_t tail_len = std::min<std::uint64_t>(size, 4096);
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(size - tail_len));
    std::string tail(tail_len, '\0');
    in.read(tail.data(), static_cast<std::streamsize>(tail_len));
    if (lower(tail).find("endsolid") == std::string::npos)
      fail(path, "truncated ASCII STL: no 'endsolid' at the end of the file");
    return h;
  }
  if (head.size() < 84) fail(path, "not an STL file: too short for a binary STL and not starting with 'solid'");
  fail(path, "truncated or corrupt binary STL: the header declares " + std::to_string(n) + " triangles (" +
                 std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) + " bytes) but the file has " +
                 std::to_string(size) + " bytes");
}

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

  HeaderCounts header;
  if (file.format == MeshFormat::off) header = sniff_off(path, size);
  if (file.format == MeshFormat::ply) header = sniff_ply(path, size);
  if (file.format == MeshFormat::stl) header = sniff_stl(path, size);
  file.binary = header.binary;

  SoupImporter soup;
  soup.progress = options.progress;
  if (options.progress) options.progress->start("reading " + fs::path(path).filename().string(), header.faces);

  // OpenMesh reports problems on its log streams; collect them for our message instead.
  std::ostringstream om_log;
  omerr().connect(om_log);
  omerr().disable();
  omlog().disable();
  omout().disable();
  om::IO::Options om_options;
  bool ok = false;
  try {
    ok = om::IO::IOManager().read(path, soup, om_options);
  } catch (const std::exception& e) {
    omerr().disconnect(om_log);
    fail(path, std::string("the ") + to_string(file.format) + " reader failed: " + e.what());
  }
  omerr().disconnect(om_log);
  if (options.progress) options.progress->finish();
  if (!ok) {
    std::string why = om_log.str();
    if (!why.empty()) why = " (" + why.substr(0, why.find('\n')) + ")";
    fail(path, std::string("cannot parse the file as ") + to_string(file.format) + why);
  }

  const std::size_t n_faces = soup.face_start.size() - 1;
  if (header.known && header.vertices > 0 && soup.points.size() < header.vertices)
    fail(path, "truncated: the header declares " + std::to_string(header.vertices) + " vertices but only " +
                   std::to_string(soup.points.size()) + " could be read");
  if (header.known && header.faces > 0 && n_faces < header.faces)
    fail(path, "truncated: the header declares " + std::to_string(header.faces) + " faces but only " +
                   std::to_string(n_faces) + " could be read");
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
