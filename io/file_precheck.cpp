#include "msp/io/file_precheck.h"

#include "msp/core/errors.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace msp::detail {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw IOError(path + ": " + what); }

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

//! A coordinate token must be a finite decimal number (OpenMesh drops or misreads others).
void check_coordinate(const std::string& path, const std::string& token, std::uint64_t vertex, std::uint64_t line) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(token.c_str(), &end);
  const bool parsed = end != token.c_str() && *end == '\0';
  if (!parsed || !std::isfinite(x) || errno == ERANGE)
    fail(path, "vertex " + std::to_string(vertex) + " (line " + std::to_string(line) + ") has coordinate '" + token +
                   "', which is not a finite number (NaN, infinite, out of range or malformed)");
}

// A count is plausible when the smallest possible encoding of that many elements fits in the
// file; `min_bytes` is that smallest encoding per element.
void check_plausible(const std::string& path, const std::string& what, std::uint64_t count, std::uint64_t min_bytes,
                     std::uint64_t available) {
  if (min_bytes > 0 && count > available / min_bytes)
    fail(path, "truncated or corrupt header: it declares " + std::to_string(count) + " " + what + ", which need at least " +
                   std::to_string(count) + " x " + std::to_string(min_bytes) + " bytes, but the file has only " +
                   std::to_string(available) + " bytes after the header");
}

bool is_data_line(const std::string& line) {
  const auto p = line.find_first_not_of(" \t\r");
  return p != std::string::npos && line[p] != '#';
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> t;
  for (std::string s; in >> s;) t.push_back(s);
  return t;
}

//! Counts the data lines after the header and checks the coordinates of the vertex lines.
//! \param first_vertex_line index (among data lines) of the first vertex line
//! \param xyz token positions of x, y, z within a vertex line
void scan_ascii_elements(const std::string& path, std::ifstream& in, std::uint64_t line_no, std::uint64_t first_vertex_line,
                         std::uint64_t vertices, std::uint64_t total, const std::array<std::size_t, 3>& xyz) {
  std::uint64_t data = 0;
  for (std::string line; data < total && std::getline(in, line);) {
    ++line_no;
    if (!is_data_line(line)) continue;
    if (data >= first_vertex_line && data < first_vertex_line + vertices) {
      const auto t = tokens(line);
      const std::uint64_t v = data - first_vertex_line;
      for (std::size_t k : xyz) {
        if (k >= t.size())
          fail(path, "vertex " + std::to_string(v) + " (line " + std::to_string(line_no) + ") has fewer than 3 coordinates");
        check_coordinate(path, t[k], v, line_no);
      }
    }
    ++data;
  }
  if (data < total)
    fail(path, "truncated: the header declares " + std::to_string(total) + " element lines (vertices and faces), the file has " +
                   std::to_string(data));
}

}  // namespace

FileExpectations precheck_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  FileExpectations e;
  std::uint64_t vertices = 0, faces = 0, line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.size() < 2 || (line[1] != ' ' && line[1] != '\t')) continue;
    if (line[0] == 'v') {
      const auto t = tokens(line);
      if (t.size() < 4) fail(path, "vertex " + std::to_string(vertices) + " (line " + std::to_string(line_no) + ") has fewer than 3 coordinates");
      for (int k = 1; k <= 3; ++k) check_coordinate(path, t[static_cast<std::size_t>(k)], vertices, line_no);
      ++vertices;
    } else if (line[0] == 'f') {
      const auto t = tokens(line);
      if (t.size() < 4)
        fail(path, "face " + std::to_string(faces) + " (line " + std::to_string(line_no) + ") has " +
                       std::to_string(t.size() - 1) + " vertices (at least 3 needed; a truncated or malformed face line?)");
      ++faces;
    }
  }
  e.vertices = vertices;
  e.faces = faces;
  return e;
}

FileExpectations precheck_off(const std::string& path, std::uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  FileExpectations e;
  std::uint64_t line_no = 0;
  std::vector<std::string> head;  // keyword and counts, from the first data lines
  for (std::string line; head.size() < 4 && std::getline(in, line);) {
    ++line_no;
    if (!is_data_line(line)) continue;
    for (auto& t : tokens(line)) head.push_back(t);
    if (head.size() == 1 && head[0].size() >= 3 && head[0].compare(head[0].size() - 3, 3, "OFF") != 0) break;
    if (head.size() >= 2 && head[1] == "BINARY") {
      e.binary = true;
      return e;  // binary counts are checked against what was read
    }
  }
  if (head.empty() || head[0].size() < 3 || head[0].compare(head[0].size() - 3, 3, "OFF") != 0)
    fail(path, "not an OFF file (the first word is not OFF, COFF, NOFF, STOFF or 4OFF)");
  if (head[0] != "OFF" && head[0] != "COFF" && head[0] != "NOFF" && head[0] != "CNOFF")
    return e;  // texture/4D variants: leave them to OpenMesh, checked after reading
  long long nv = -1, nf = -1;
  try {
    if (head.size() >= 3) {
      nv = std::stoll(head[1]);
      nf = std::stoll(head[2]);
    }
  } catch (const std::exception&) {
  }
  if (nv < 0 || nf < 0) fail(path, "malformed OFF header: expected non-negative counts 'vertices faces edges'");
  const std::uint64_t after = size - std::min<std::uint64_t>(size, static_cast<std::uint64_t>(std::max<std::streamoff>(in.tellg(), 0)));
  // Smallest ASCII vertex "0 0 0\n" is 6 bytes, smallest face "3 0 1 2\n" 8 bytes.
  check_plausible(path, "vertices", static_cast<std::uint64_t>(nv), 6, after + 1);
  check_plausible(path, "faces", static_cast<std::uint64_t>(nf), 8, after + 1);
  e.vertices = static_cast<std::uint64_t>(nv);
  e.faces = static_cast<std::uint64_t>(nf);
  scan_ascii_elements(path, in, line_no, 0, *e.vertices, *e.vertices + *e.faces, {0, 1, 2});
  return e;
}

namespace {
std::uint64_t ply_type_size(const std::string& t) {
  static const std::map<std::string, std::uint64_t> sizes{
      {"char", 1},  {"uchar", 1},  {"int8", 1},  {"uint8", 1},   {"short", 2},   {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4},   {"uint", 4},    {"int32", 4},   {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}
}  // namespace

FileExpectations precheck_ply(const std::string& path, std::uint64_t size) {
  const std::string head = read_prefix(path, 1 << 16);
  if (head.compare(0, 3, "ply") != 0) fail(path, "not a PLY file (it does not start with 'ply')");
  const auto end = head.find("end_header");
  if (end == std::string::npos) fail(path, "truncated PLY header: no 'end_header' line");
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t min_bytes = 0;  // smallest encoding of one element
    std::vector<std::string> properties;
  };
  std::vector<Element> elements;
  FileExpectations e;
  bool ascii = true;
  std::uint64_t header_lines = 0;
  std::istringstream in(head.substr(0, end));
  for (std::string line; std::getline(in, line);) {
    ++header_lines;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format") {
      std::string f;
      ls >> f;
      ascii = f == "ascii";
      e.binary = !ascii;
    } else if (key == "element") {
      Element el;
      long long n = -1;
      ls >> el.name >> n;
      if (n < 0) fail(path, "malformed PLY header line '" + line + "'");
      el.count = static_cast<std::uint64_t>(n);
      elements.push_back(el);
    } else if (key == "property" && !elements.empty()) {
      std::string type, name;
      ls >> type;
      std::uint64_t bytes = 2;  // ASCII: a digit and a separator
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type >> name;
        // A face lists at least 3 vertices.
        bytes = ascii ? 2 * 4 : ply_type_size(count_type) + 3 * ply_type_size(item_type);
        if (!ascii && (ply_type_size(count_type) == 0 || ply_type_size(item_type) == 0))
          fail(path, "PLY header: unknown list type in '" + line + "'");
      } else {
        ls >> name;
        if (!ascii) bytes = ply_type_size(type);
        if (bytes == 0) fail(path, "PLY header: unknown property type '" + type + "'");
      }
      elements.back().min_bytes += bytes;
      elements.back().properties.push_back(name);
    }
  }
  const std::uint64_t header_bytes = end + std::string("end_header").size() + 1;
  std::uint64_t after = size - std::min<std::uint64_t>(size, header_bytes);
  std::uint64_t total = 0, first_vertex = 0;
  std::array<std::size_t, 3> xyz{0, 1, 2};
  for (const Element& el : elements) {
    check_plausible(path, el.name + " elements", el.count, std::max<std::uint64_t>(el.min_bytes, 1), after + 1);
    after -= std::min(after, el.count * std::max<std::uint64_t>(el.min_bytes, 1));
    if (el.name == "vertex") {
      e.vertices = el.count;
      first_vertex = total;
      for (int k = 0; k < 3; ++k) {
        const auto it = std::find(el.properties.begin(), el.properties.end(), std::string(1, static_cast<char>('x' + k)));
        if (it == el.properties.end()) fail(path, std::string("PLY header: the vertex element has no '") + char('x' + k) + "' property");
        xyz[static_cast<std::size_t>(k)] = static_cast<std::size_t>(it - el.properties.begin());
      }
    }
    if (el.name == "face") e.faces = el.count;
    total += el.count;
  }
  if (ascii) {
    std::ifstream file(path, std::ios::binary);
    std::uint64_t line_no = 0;
    for (std::string line; std::getline(file, line);) {
      ++line_no;
      if (line.rfind("end_header", 0) == 0) break;
    }
    scan_ascii_elements(path, file, line_no, first_vertex, e.vertices.value_or(0), total, xyz);
  }
  return e;
}

FileExpectations precheck_stl(const std::string& path, std::uint64_t size) {
  const std::string head = read_prefix(path, 84);
  FileExpectations e;
  std::uint32_t n = 0;
  if (head.size() >= 84) std::memcpy(&n, head.data() + 80, 4);
  const bool binary_size_matches = head.size() >= 84 && 84 + 50 * static_cast<std::uint64_t>(n) == size;
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  const bool says_solid = first != std::string::npos && lower(head.substr(first, 5)) == "solid";
  if (binary_size_matches) {
    e.binary = true;
    e.faces = n;
    return e;
  }
  if (says_solid) {
    const std::uint64_t tail_len = std::min<std::uint64_t>(size, 4096);
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(size - tail_len));
    std::string tail(tail_len, '\0');
    in.read(tail.data(), static_cast<std::streamsize>(tail_len));
    if (lower(tail).find("endsolid") == std::string::npos)
      fail(path, "truncated ASCII STL: no 'endsolid' at the end of the file");
    return e;
  }
  if (head.size() < 84) fail(path, "not an STL file: too short for a binary STL and not starting with 'solid'");
  fail(path, "truncated or corrupt binary STL: the header declares " + std::to_string(n) + " triangles (" +
                 std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) + " bytes) but the file has " +
                 std::to_string(size) + " bytes");
}

}  // namespace msp::detail
