// msp's PLY and STL parsers (io/mesh_parsers.h).
//
// PLY (Turk 1994): ASCII, binary_little_endian and binary_big_endian; scalar properties of every
// type (char/int8 ... double/float64) and lists with any integer count and item types. The
// vertex element's x, y, z may be of any scalar type (float and double are read as stored); the
// face element's `vertex_indices` (or `vertex_index`) list gives the polygons; every other
// property and element is skipped.
// STL: binary (80-byte header, uint32 count, 50 bytes a triangle: float32 normal and corners, by
// the format's definition, so a binary STL holds about 7 significant digits) when the file size
// is exactly 84 + 50 n; ASCII (`solid ... facet ... outer loop vertex x y z ... endsolid`)
// otherwise. Each facet's corners are separate points here; read_mesh welds them.
#include <algorithm>
#include <cctype>
#include <cstring>

#include "msp/core/progress.h"
#include "msp/io/mesh_parsers.h"

namespace msp::detail {

namespace {

enum class PlyType { none, i8, u8, i16, u16, i32, u32, f32, f64 };

PlyType ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType::i8;
  if (t == "uchar" || t == "uint8") return PlyType::u8;
  if (t == "short" || t == "int16") return PlyType::i16;
  if (t == "ushort" || t == "uint16") return PlyType::u16;
  if (t == "int" || t == "int32") return PlyType::i32;
  if (t == "uint" || t == "uint32") return PlyType::u32;
  if (t == "float" || t == "float32") return PlyType::f32;
  if (t == "double" || t == "float64") return PlyType::f64;
  return PlyType::none;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
    case PlyType::none:
      return 0;
  }
  return 0;
}

bool ply_integer(PlyType t) { return t != PlyType::none && t != PlyType::f32 && t != PlyType::f64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::none;        //!< scalar type, or the list's item type
  PlyType count_type = PlyType::none;  //!< lists only
  int role = -1;                       //!< vertex: 0, 1, 2 for x, y, z; face: 3 for the index list
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { ascii, little, big };

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;         //!< byte offset of the first element
  std::uint64_t body_line = 1;  //!< its line (ASCII)
};

PlyHeader parse_ply_header(const ParseInput& in) {
  if (in.data.substr(0, 3) != "ply") fail(in.path, "not a PLY file (it does not start with 'ply')");
  if (in.data.substr(0, 1 << 16).find("end_header") == std::string_view::npos)
    fail(in.path, "truncated PLY header: no 'end_header' line");
  PlyHeader h;
  TextCursor c(in.data, false);
  for (c.next_line(); !c.at_end(); c.next_line()) {
    const std::string_view key = c.token(false);
    if (key == "end_header") break;
    if (key == "format") {
      const std::string_view f = c.token(false);
      if (f == "ascii")
        h.format = PlyFormat::ascii;
      else if (f == "binary_little_endian")
        h.format = PlyFormat::little;
      else if (f == "binary_big_endian")
        h.format = PlyFormat::big;
      else
        fail(in.path, "PLY header: unknown format '" + std::string(f.substr(0, 64)) + "'");
    } else if (key == "element") {
      PlyElement el;
      el.name = std::string(c.token(false));
      std::int64_t n = -1;
      if (!parse_int(c.token(false), n) || n < 0)
        fail(in.path,
             "malformed PLY header line " + std::to_string(c.line()) + ": 'element " + el.name + "' needs a count");
      el.count = static_cast<std::uint64_t>(n);
      h.elements.push_back(std::move(el));
    } else if (key == "property" && !h.elements.empty()) {
      PlyProperty p;
      const std::string_view type = c.token(false);
      if (type == "list") {
        p.count_type = ply_type(c.token(false));
        p.type = ply_type(c.token(false));
        if (!ply_integer(p.count_type) || p.type == PlyType::none)
          fail(in.path, "PLY header: unknown list type in line " + std::to_string(c.line()));
      } else {
        p.type = ply_type(type);
        if (p.type == PlyType::none)
          fail(in.path, "PLY header: unknown property type '" + std::string(type.substr(0, 64)) + "'");
      }
      p.name = std::string(c.token(false));
      h.elements.back().properties.push_back(std::move(p));
    }
  }
  if (c.at_end()) fail(in.path, "truncated PLY header: no 'end_header' line");
  c.next_line();
  h.body = c.offset();
  h.body_line = c.line();
  return h;
}

//! Marks x, y, z and the face list; checks the header's counts against the file size.
void prepare_ply(const ParseInput& in, PlyHeader& h, MeshSoup& soup) {
  const bool ascii = h.format == PlyFormat::ascii;
  std::uint64_t after = in.data.size() - h.body;
  bool seen_vertex = false, seen_face = false;
  for (PlyElement& el : h.elements) {
    const bool vertex = el.name == "vertex" && !seen_vertex, face = el.name == "face" && !seen_face;
    std::uint64_t min_bytes = 0;
    for (PlyProperty& p : el.properties) {
      const bool list = p.count_type != PlyType::none;
      if (vertex && !list && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z') p.role = p.name[0] - 'x';
      if (face && list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        if (!ply_integer(p.type))
          fail(in.path, "PLY header: the face list '" + p.name + "' has a non-integer item type");
        p.role = 3;
      }
      // A face lists at least 3 vertices; an ASCII value takes at least a digit and a separator.
      const std::uint64_t items = p.role == 3 ? 3 : 0;
      min_bytes += ascii ? (list ? 2 * (1 + items) : 2)
                         : (list ? ply_size(p.count_type) + items * ply_size(p.type) : ply_size(p.type));
    }
    if (vertex) {
      for (int k = 0; k < 3; ++k)
        if (std::none_of(el.properties.begin(), el.properties.end(), [&](const PlyProperty& p) { return p.role == k; }))
          fail(in.path, std::string("PLY header: the vertex element has no '") + char('x' + k) + "' property");
      soup.declared_vertices = static_cast<std::int64_t>(el.count);
      seen_vertex = true;
    }
    if (face) {
      if (std::none_of(el.properties.begin(), el.properties.end(), [](const PlyProperty& p) { return p.role == 3; }))
        fail(in.path, "PLY header: the face element has no 'vertex_indices' list");
      soup.declared_faces = static_cast<std::int64_t>(el.count);
      seen_face = true;
    }
    min_bytes = std::max<std::uint64_t>(min_bytes, 1);
    check_plausible(in.path, el.name + " elements", el.count, min_bytes, after + 1);
    after -= std::min(after, el.count * min_bytes);
  }
}

class BinaryReader {
 public:
  BinaryReader(std::string_view data, std::size_t pos, bool big) : data_(data), pos_(pos), swap_(big) {}
  //! False when the file ends before the value.
  bool read(PlyType t, double& x, std::int64_t& i) {
    const std::size_t n = ply_size(t);
    if (pos_ > data_.size() || data_.size() - pos_ < n) return false;
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (swap_) std::reverse(b, b + n);
    switch (t) {
      case PlyType::i8:
        i = static_cast<std::int8_t>(b[0]);
        break;
      case PlyType::u8:
        i = b[0];
        break;
      case PlyType::i16:
        i = get<std::int16_t>(b);
        break;
      case PlyType::u16:
        i = get<std::uint16_t>(b);
        break;
      case PlyType::i32:
        i = get<std::int32_t>(b);
        break;
      case PlyType::u32:
        i = get<std::uint32_t>(b);
        break;
      case PlyType::f32:
        x = static_cast<double>(get<float>(b));
        return true;
      case PlyType::f64:
        x = get<double>(b);
        return true;
      case PlyType::none:
        return false;
    }
    x = static_cast<double>(i);
    return true;
  }
  std::size_t pos() const { return pos_; }

 private:
  template <class T>
  static T get(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  std::string_view data_;
  std::size_t pos_;
  bool swap_;
};

[[noreturn]] void fail_ply_truncated(const ParseInput& in, const PlyElement& el, std::uint64_t k,
                                     const std::string& where) {
  fail(in.path, "truncated: the file ends in " + el.name + " element " + std::to_string(k) + " of " +
                    std::to_string(el.count) + where);
}

void parse_ply_binary(const ParseInput& in, const PlyHeader& h, MeshSoup& soup) {
  BinaryReader r(in.data, h.body, h.format == PlyFormat::big);
  const auto first_vertex =
      std::find_if(h.elements.begin(), h.elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
  for (auto it = h.elements.begin(); it != h.elements.end(); ++it) {
    const PlyElement& el = *it;
    const bool vertex = it == first_vertex;
    for (std::uint64_t k = 0; k < el.count; ++k) {
      Vec3 p = Vec3::Zero();
      bool has_face = false;
      for (const PlyProperty& prop : el.properties) {
        double x = 0;
        std::int64_t n = 0;
        if (prop.count_type == PlyType::none) {
          if (!r.read(prop.type, x, n)) fail_ply_truncated(in, el, k, " (binary)");
          if (prop.role >= 0) p[prop.role] = x;
          continue;
        }
        if (!r.read(prop.count_type, x, n) || n < 0) fail_ply_truncated(in, el, k, " (binary)");
        for (std::int64_t j = 0; j < n; ++j) {
          std::int64_t i = 0;
          if (!r.read(prop.type, x, i)) fail_ply_truncated(in, el, k, " (binary)");
          if (prop.role == 3) soup.face_vertices.push_back(i);
        }
        has_face = has_face || prop.role == 3;
      }
      if (vertex) soup.points.push_back(p);
      if (has_face) {
        soup.face_start.push_back(soup.face_vertices.size());
        if (in.progress && (soup.n_faces() & 0x3fff) == 0) in.progress->update(r.pos());
      }
    }
  }
}

void parse_ply_ascii_element(const ParseInput& in, TextCursor& c, const PlyElement& el, std::uint64_t k, bool vertex,
                             MeshSoup& soup) {
  Vec3 p = Vec3::Zero();
  bool has_face = false;
  for (const PlyProperty& prop : el.properties) {
    std::string_view tok = c.token(false);
    if (tok.empty()) {
      if (c.on_last_unterminated_line()) fail_ply_truncated(in, el, k, " (line " + std::to_string(c.line()) + ")");
      fail(in.path, el.name + " " + std::to_string(k) + " (line " + std::to_string(c.line()) +
                        ") has fewer values than the " + std::to_string(el.properties.size()) +
                        " properties the header declares");
    }
    if (prop.count_type == PlyType::none) {
      if (prop.role >= 0 && vertex && !parse_double(tok, p[prop.role])) {
        if (c.on_last_unterminated_line() && c.at_line_end(false))
          fail_ply_truncated(in, el, k, " (line " + std::to_string(c.line()) + ")");
        fail_coordinate(in.path, tok, k, c.line());
      }
      continue;
    }
    std::int64_t n = 0;
    if (!parse_int(tok, n) || n < 0)
      fail(in.path, el.name + " " + std::to_string(k) + " (line " + std::to_string(c.line()) + ") has list length '" +
                        std::string(tok.substr(0, 64)) + "', which is not a count");
    for (std::int64_t j = 0; j < n; ++j) {
      tok = c.token(false);
      std::int64_t i = 0;
      if (tok.empty() && c.on_last_unterminated_line())
        fail_ply_truncated(in, el, k, " (line " + std::to_string(c.line()) + ")");
      if (prop.role == 3 && !parse_int(tok, i))
        fail(in.path, el.name + " " + std::to_string(k) + " (line " + std::to_string(c.line()) +
                          ") has vertex index '" + std::string(tok.substr(0, 64)) + "', which is not an integer");
      if (prop.role == 3) soup.face_vertices.push_back(i);
    }
    has_face = has_face || prop.role == 3;
  }
  if (vertex) soup.points.push_back(p);
  if (has_face) soup.face_start.push_back(soup.face_vertices.size());
}

void parse_ply_ascii(const ParseInput& in, const PlyHeader& h, MeshSoup& soup) {
  TextCursor c(in.data.substr(h.body), false, h.body_line);
  bool seen_vertex = false;
  for (const PlyElement& el : h.elements) {
    const bool vertex = el.name == "vertex" && !seen_vertex;
    seen_vertex = seen_vertex || vertex;
    for (std::uint64_t k = 0; k < el.count; ++k) {
      while (!c.at_end() && c.at_line_end(false)) c.next_line();
      if (c.at_end()) fail_ply_truncated(in, el, k, "");
      parse_ply_ascii_element(in, c, el, k, vertex, soup);
      c.next_line();
      if (in.progress && (k & 0x3fff) == 0) in.progress->update(h.body + c.offset());
    }
  }
}

}  // namespace

void parse_ply(const ParseInput& in, MeshSoup& soup) {
  PlyHeader h = parse_ply_header(in);
  prepare_ply(in, h, soup);
  soup.binary = h.format != PlyFormat::ascii;
  if (soup.declared_vertices > 0) soup.points.reserve(static_cast<std::size_t>(soup.declared_vertices));
  if (soup.declared_faces > 0) {
    soup.face_start.reserve(static_cast<std::size_t>(soup.declared_faces) + 1);
    soup.face_vertices.reserve(3 * static_cast<std::size_t>(soup.declared_faces));
  }
  if (soup.binary)
    parse_ply_binary(in, h, soup);
  else
    parse_ply_ascii(in, h, soup);
}

namespace {

bool equals_lower(std::string_view tok, std::string_view word) {
  return tok.size() == word.size() && std::equal(tok.begin(), tok.end(), word.begin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(a)) == b;
         });
}

void parse_stl_binary(const ParseInput& in, std::uint32_t n, MeshSoup& soup) {
  soup.binary = true;
  soup.declared_faces = n;
  soup.points.reserve(3 * static_cast<std::size_t>(n));
  soup.face_vertices.reserve(3 * static_cast<std::size_t>(n));
  soup.face_start.reserve(static_cast<std::size_t>(n) + 1);
  const char* p = in.data.data() + 84;
  for (std::uint32_t f = 0; f < n; ++f, p += 50) {
    float v[12];
    std::memcpy(v, p, sizeof v);  // little-endian by the format; x86 and ARM hosts are too
    for (int k = 0; k < 3; ++k) {
      soup.face_vertices.push_back(static_cast<std::int64_t>(soup.points.size()));
      soup.points.emplace_back(v[3 + 3 * k], v[4 + 3 * k], v[5 + 3 * k]);
    }
    soup.face_start.push_back(soup.face_vertices.size());
    if (in.progress && (f & 0x3fff) == 0) in.progress->update(84 + 50 * static_cast<std::size_t>(f));
  }
}

void parse_stl_ascii(const ParseInput& in, MeshSoup& soup) {
  TextCursor c(in.data, false);
  std::size_t in_loop = 0;
  while (!c.at_end()) {
    const std::string_view tok = c.token(false);
    if (tok.empty()) {
      c.next_line();
    } else if (equals_lower(tok, "vertex")) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view x = c.token(false);
        if (!parse_double(x, p[k])) fail_coordinate(in.path, x, soup.points.size(), c.line());
      }
      soup.face_vertices.push_back(static_cast<std::int64_t>(soup.points.size()));
      soup.points.push_back(p);
      ++in_loop;
    } else if (equals_lower(tok, "endloop") || (equals_lower(tok, "endfacet") && in_loop > 0)) {
      soup.face_start.push_back(soup.face_vertices.size());  // fewer than 3 corners: refused later
      in_loop = 0;
      if (in.progress && (soup.n_faces() & 0x3fff) == 0) in.progress->update(c.offset());
    }
  }
  if (in_loop > 0) soup.face_start.push_back(soup.face_vertices.size());
}

}  // namespace

void parse_stl(const ParseInput& in, MeshSoup& soup) {
  const std::string_view head = in.data.substr(0, 84);
  std::uint32_t n = 0;
  if (head.size() >= 84) std::memcpy(&n, head.data() + 80, 4);
  const std::uint64_t size = in.data.size();
  if (head.size() >= 84 && 84 + 50 * static_cast<std::uint64_t>(n) == size) return parse_stl_binary(in, n, soup);
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && equals_lower(head.substr(first, 5), "solid")) {
    std::string tail(in.data.substr(size - std::min<std::uint64_t>(size, 4096)));
    std::transform(tail.begin(), tail.end(), tail.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (tail.find("endsolid") == std::string::npos)
      fail(in.path, "truncated ASCII STL: no 'endsolid' at the end of the file");
    return parse_stl_ascii(in, soup);
  }
  if (head.size() < 84) fail(in.path, "not an STL file: too short for a binary STL and not starting with 'solid'");
  fail(in.path, "truncated or corrupt binary STL: the header declares " + std::to_string(n) + " triangles (" +
                    std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) + " bytes) but the file has " +
                    std::to_string(size) + " bytes");
}

}  // namespace msp::detail
