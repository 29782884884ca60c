// msp's OBJ and OFF parsers (io/mesh_parsers.h).
//
// OBJ (Wavefront): `v x y z [w | r g b]`, `vt u [v [w]]`, `f` with corners `a`, `a/b`, `a//c`,
// `a/b/c` (1-based; negative indices count back from the latest element), `#` comments, a
// backslash at a line's end continuing it; every other statement (vn, o, g, s, usemtl, mtllib,
// l, p, ...) is skipped.
// OFF (Geomview): the keyword [ST][C][N]OFF, counts `vertices faces [edges]`, one vertex per line
// (x y z first; normals, colours, texture coordinates after them are skipped), one face per line
// (`n i_1 ... i_n`, colours after are skipped), `#` comments. `OFF BINARY`: int32 counts, float32
// points, int32 faces, in little-endian byte order (as OpenMesh read them: host order on x86).
#include <cstring>

#include "msp/core/progress.h"
#include "msp/io/mesh_parsers.h"

namespace msp::detail {

namespace {

constexpr std::size_t kProgressEvery = 0x3fff;

std::string at_line(std::uint64_t line) { return " (line " + std::to_string(line) + ")"; }

//! One OBJ face corner `a`, `a/b`, `a//c` or `a/b/c`; returns false if malformed.
bool parse_obj_corner(std::string_view tok, std::int64_t& v, std::int64_t& t, bool& has_t) {
  const std::size_t s1 = tok.find('/');
  if (!parse_int(tok.substr(0, s1), v)) return false;
  has_t = false;
  if (s1 == std::string_view::npos) return true;
  const std::string_view rest = tok.substr(s1 + 1);
  const std::size_t s2 = rest.find('/');
  const std::string_view tt = rest.substr(0, s2);
  if (!tt.empty()) {
    if (!parse_int(tt, t)) return false;
    has_t = true;
  }
  if (s2 != std::string_view::npos) {
    std::int64_t n = 0;
    const std::string_view nn = rest.substr(s2 + 1);
    if (!nn.empty() && !parse_int(nn, n)) return false;
  }
  return true;
}

//! OBJ index (1-based, or negative: relative to `count`, the elements read so far) to 0-based.
std::int64_t resolve_obj_index(std::int64_t i, std::size_t count) {
  return i < 0 ? static_cast<std::int64_t>(count) + i : i - 1;
}

void parse_obj_face(const ParseInput& in, TextCursor& c, MeshSoup& soup, bool& any_uv) {
  const std::size_t f = soup.n_faces();
  std::size_t corners = 0;
  for (std::string_view tok = c.token(); !tok.empty(); tok = c.token()) {
    std::int64_t v = 0, t = 0;
    bool has_t = false;
    if (!parse_obj_corner(tok, v, t, has_t) || v == 0 || (has_t && t == 0))
      fail(in.path, "face " + std::to_string(f) + at_line(c.line()) + " has corner '" + std::string(tok.substr(0, 64)) +
                        "', which is not a vertex index (v, v/vt, v//vn or v/vt/vn; OBJ indices start at 1)");
    soup.face_vertices.push_back(resolve_obj_index(v, soup.points.size()));
    if (has_t && !any_uv) {  // the first corner with a texture coordinate: the earlier ones had none
      soup.face_uv.assign(soup.face_vertices.size() - 1, -1);
      any_uv = true;
    }
    if (any_uv) soup.face_uv.push_back(has_t ? resolve_obj_index(t, soup.uv.size()) : -1);
    ++corners;
  }
  if (corners < 3)
    fail(in.path, "face " + std::to_string(f) + at_line(c.line()) + " has " + std::to_string(corners) +
                      " vertices (at least 3 needed; a truncated or malformed face line?)");
  soup.face_start.push_back(soup.face_vertices.size());
  if (in.progress && (soup.n_faces() & kProgressEvery) == 0) in.progress->update(c.offset());
}

}  // namespace

void parse_obj(const ParseInput& in, MeshSoup& soup) {
  TextCursor c(in.data, true);
  soup.points.reserve(in.data.size() / 64);
  soup.face_vertices.reserve(in.data.size() / 16);
  soup.face_start.reserve(in.data.size() / 48);
  bool any_uv = false;
  while (!c.at_end()) {
    const std::string_view key = c.token();
    if (key == "v") {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view tok = c.token();
        if (tok.empty())
          fail(in.path,
               "vertex " + std::to_string(soup.points.size()) + at_line(c.line()) + " has fewer than 3 coordinates");
        if (!parse_double(tok, p[k])) fail_coordinate(in.path, tok, soup.points.size(), c.line());
      }
      soup.points.push_back(p);
    } else if (key == "vt") {
      std::array<double, 2> uv{0, 0};
      for (int k = 0; k < 2; ++k) {
        const std::string_view tok = c.token();
        if (tok.empty() && k == 1) break;  // `vt u`: v = 0
        if (!parse_double(tok, uv[static_cast<std::size_t>(k)]))
          fail(in.path, "texture coordinate " + std::to_string(soup.uv.size()) + at_line(c.line()) + " has value '" +
                            std::string(tok.substr(0, 64)) + "', which is not a finite number");
      }
      soup.uv.push_back(uv);
    } else if (key == "f") {
      parse_obj_face(in, c, soup, any_uv);
    }
    c.next_line();
  }
}

namespace {

template <class T>
bool read_le(std::string_view data, std::size_t& pos, T& x) {
  if (pos > data.size() || data.size() - pos < sizeof(T)) return false;
  std::memcpy(&x, data.data() + pos, sizeof(T));  // x86 and ARM hosts are little-endian
  pos += sizeof(T);
  return true;
}

void parse_off_binary(const ParseInput& in, TextCursor& c, MeshSoup& soup) {
  c.next_line();
  std::size_t pos = c.offset();
  std::int32_t nv = 0, nf = 0, ne = 0;
  if (!read_le(in.data, pos, nv) || !read_le(in.data, pos, nf) || !read_le(in.data, pos, ne) || nv < 0 || nf < 0)
    fail(in.path, "malformed binary OFF header: expected non-negative int32 counts 'vertices faces edges'");
  const std::uint64_t after = in.data.size() - pos + 1;
  check_plausible(in.path, "vertices", static_cast<std::uint64_t>(nv), 12, after);
  check_plausible(in.path, "faces", static_cast<std::uint64_t>(nf), 16, after);
  soup.declared_vertices = nv;
  soup.declared_faces = nf;
  soup.points.reserve(static_cast<std::size_t>(nv));
  for (std::int32_t v = 0; v < nv; ++v) {
    float xyz[3];
    for (float& x : xyz)
      if (!read_le(in.data, pos, x))
        fail(in.path, "truncated binary OFF: the file ends in vertex " + std::to_string(v));
    soup.points.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  for (std::int32_t f = 0; f < nf; ++f) {
    std::int32_t n = 0, colours = 0;
    if (!read_le(in.data, pos, n) || n < 0 || static_cast<std::uint64_t>(n) > (in.data.size() - pos) / 4)
      fail(in.path, "truncated or corrupt binary OFF: the file ends in face " + std::to_string(f));
    for (std::int32_t k = 0; k < n; ++k) {
      std::int32_t i = 0;
      read_le(in.data, pos, i);
      soup.face_vertices.push_back(i);
    }
    soup.face_start.push_back(soup.face_vertices.size());
    if (!read_le(in.data, pos, colours) || colours < 0 ||
        static_cast<std::uint64_t>(colours) > (in.data.size() - pos) / 4)
      fail(in.path, "truncated or corrupt binary OFF: the file ends in face " + std::to_string(f));
    pos += 4 * static_cast<std::size_t>(colours);
  }
}

//! The OFF keyword: [ST][C][N]OFF; returns false for anything else (4OFF and nOFF included).
bool off_keyword(std::string_view kw, bool& plain) {
  if (kw.size() < 3 || kw.substr(kw.size() - 3) != "OFF") return false;
  std::string_view prefix = kw.substr(0, kw.size() - 3);
  plain = prefix.empty();
  for (std::string_view part : {"ST", "C", "N"})
    if (prefix.substr(0, part.size()) == part) prefix.remove_prefix(part.size());
  return prefix.empty();
}

[[noreturn]] void fail_off_truncated(const ParseInput& in, std::uint64_t total, std::uint64_t lines) {
  fail(in.path, "truncated: the header declares " + std::to_string(total) +
                    " element lines (vertices and faces), the file has " + std::to_string(lines));
}

void parse_off_face(const ParseInput& in, TextCursor& c, MeshSoup& soup, std::uint64_t total, std::uint64_t lines) {
  const std::size_t f = soup.n_faces();
  std::int64_t n = 0;
  const std::string_view count = c.token();
  if (!parse_int(count, n))
    fail(in.path, "face " + std::to_string(f) + at_line(c.line()) + " starts with '" +
                      std::string(count.substr(0, 64)) + "', which is not a vertex count");
  if (n < 3)
    fail(in.path, "face " + std::to_string(f) + at_line(c.line()) + " has " + std::to_string(n) +
                      " vertices (at least 3 needed; a truncated or malformed face line?)");
  for (std::int64_t k = 0; k < n; ++k) {
    const std::string_view tok = c.token();
    std::int64_t i = 0;
    if (tok.empty() && c.on_last_unterminated_line()) fail_off_truncated(in, total, lines);
    if (tok.empty())
      fail(in.path, "face " + std::to_string(f) + at_line(c.line()) + " declares " + std::to_string(n) +
                        " vertices but lists " + std::to_string(k));
    if (!parse_int(tok, i))
      fail(in.path, "face " + std::to_string(f) + at_line(c.line()) + " has vertex index '" +
                        std::string(tok.substr(0, 64)) + "', which is not an integer");
    soup.face_vertices.push_back(i);
  }
  soup.face_start.push_back(soup.face_vertices.size());
  if (in.progress && (soup.n_faces() & kProgressEvery) == 0) in.progress->update(c.offset());
}

}  // namespace

void parse_off(const ParseInput& in, MeshSoup& soup) {
  TextCursor c(in.data, false);
  c.skip_blank_and_comment_lines();
  const std::string_view kw = c.token();
  bool plain = true;
  if (!off_keyword(kw, plain))
    fail(in.path,
         "not an OFF file (the first word is not OFF, COFF, NOFF, CNOFF or STOFF; 4OFF and nOFF are not read)");
  if (TextCursor peek = c; peek.token() == "BINARY") {
    c = peek;
    if (!plain)
      fail(in.path, "binary " + std::string(kw) + " is not supported (msp reads binary OFF without attributes)");
    soup.binary = true;
    parse_off_binary(in, c, soup);
    return;
  }
  std::string_view counts[2];
  for (auto& t : counts) {
    while (c.at_line_end() && !c.at_end()) {
      c.next_line();
      c.skip_blank_and_comment_lines();
    }
    t = c.token();
  }
  std::int64_t nv = -1, nf = -1;
  if (!parse_int(counts[0], nv) || !parse_int(counts[1], nf) || nv < 0 || nf < 0)
    fail(in.path, "malformed OFF header: expected non-negative counts 'vertices faces edges'");
  c.next_line();  // the edge count, if any, is not used
  const std::uint64_t after = in.data.size() - c.offset() + 1;
  // Smallest ASCII vertex "0 0 0\n" is 6 bytes, smallest face "3 0 1 2\n" 8 bytes.
  check_plausible(in.path, "vertices", static_cast<std::uint64_t>(nv), 6, after);
  check_plausible(in.path, "faces", static_cast<std::uint64_t>(nf), 8, after);
  soup.declared_vertices = nv;
  soup.declared_faces = nf;
  soup.points.reserve(static_cast<std::size_t>(nv));
  soup.face_start.reserve(static_cast<std::size_t>(nf) + 1);
  soup.face_vertices.reserve(3 * static_cast<std::size_t>(nf));
  const auto total = static_cast<std::uint64_t>(nv + nf);
  std::uint64_t lines = 0;
  for (; lines < total; ++lines) {
    c.skip_blank_and_comment_lines();
    if (c.at_end()) fail_off_truncated(in, total, lines);
    if (lines < static_cast<std::uint64_t>(nv)) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view tok = c.token();
        if (tok.empty() && c.on_last_unterminated_line()) fail_off_truncated(in, total, lines);
        if (tok.empty())
          fail(in.path, "vertex " + std::to_string(lines) + at_line(c.line()) + " has fewer than 3 coordinates");
        if (!parse_double(tok, p[k])) {
          if (c.on_last_unterminated_line() && c.at_line_end()) fail_off_truncated(in, total, lines);
          fail_coordinate(in.path, tok, lines, c.line());
        }
      }
      soup.points.push_back(p);
    } else {
      parse_off_face(in, c, soup, total, lines);
    }
    c.next_line();
  }
}

}  // namespace msp::detail
