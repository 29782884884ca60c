#pragma once
//! msp's own parsers of OBJ, OFF, PLY and STL (internal to io/): the file's bytes in, a
//! "soup" out — the points and polygons exactly as stored, nothing welded or dropped, so that
//! validation can count every defect. Coordinates are parsed in double with std::from_chars
//! (correctly rounded: the nearest double to the decimal in the file); binary files keep the
//! width they store (float32 is widened exactly, double kept). Every malformed input ends in an
//! IOError naming the file, the element (and line for text formats) and the problem; counts in
//! headers are checked against the file size before anything is reserved.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "msp/core/triangle_mesh.h"

namespace msp {
class Progress;
}

namespace msp::detail {

struct MeshSoup {
  std::vector<Vec3> points;
  std::vector<std::int64_t> face_vertices;  //!< polygons concatenated; 0-based, unchecked
  std::vector<std::size_t> face_start{0};   //!< polygon f is [face_start[f], face_start[f+1])
  std::vector<std::array<double, 2>> uv;    //!< OBJ `vt` (u, v)
  std::vector<std::int64_t> face_uv;        //!< empty, or parallel to face_vertices (-1: none)
  //! The count of vertices / faces the header declares (OFF, PLY), compared after reading.
  std::int64_t declared_vertices = -1, declared_faces = -1;
  bool binary = false;
  std::size_t n_faces() const { return face_start.size() - 1; }
};

//! Reading context: the path (for messages), the bytes, an optional progress display.
struct ParseInput {
  const std::string& path;
  std::string_view data;
  Progress* progress = nullptr;
};

void parse_obj(const ParseInput& in, MeshSoup& soup);
void parse_off(const ParseInput& in, MeshSoup& soup);
void parse_ply(const ParseInput& in, MeshSoup& soup);
void parse_stl(const ParseInput& in, MeshSoup& soup);

// ---- shared by the parsers ----

[[noreturn]] void fail(const std::string& path, const std::string& what);

//! The whole token is a decimal (or hexadecimal-free scientific) number that is finite and in
//! range: std::from_chars for double (a leading '+' is accepted, as strtod does).
bool parse_double(std::string_view token, double& x);
//! The whole token is a decimal integer (optional sign) that fits in 64 bits.
bool parse_int(std::string_view token, std::int64_t& x);

//! A forward cursor over text with line numbers. Tokens are runs of characters other than
//! space, tab, CR, LF; a token never crosses a line end.
class TextCursor {
 public:
  //! \param first_line the line number of data's first line (data may start inside a file)
  TextCursor(std::string_view data, bool backslash_continues_line, std::uint64_t first_line = 1)
      : p_(data.data()),
        begin_(data.data()),
        end_(data.data() + data.size()),
        continuation_(backslash_continues_line),
        line_(first_line) {}
  //! The next token on the current line, or empty at the line's end (or at a '#' comment when
  //! comments_end_line). Does not move to the next line.
  std::string_view token(bool comments_end_line = true);
  //! True when no token is left on the current line.
  bool at_line_end(bool comments_end_line = true);
  //! Skips the rest of the current line and its newline.
  void next_line();
  //! Skips empty lines and lines whose first token starts with '#'.
  void skip_blank_and_comment_lines();
  bool at_end() const { return p_ >= end_; }
  //! True when the file ends on the current line (no newline after it): a truncated file.
  bool on_last_unterminated_line() const;
  std::uint64_t line() const { return line_; }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }

 private:
  void skip_blanks();
  const char* p_;
  const char* begin_;
  const char* end_;
  bool continuation_;
  std::uint64_t line_;
};

//! Checks that `count` elements of at least `min_bytes` each fit in `available` bytes.
//! \throw IOError "truncated or corrupt header: it declares N <what>, which need ..."
void check_plausible(const std::string& path, const std::string& what, std::uint64_t count, std::uint64_t min_bytes,
                     std::uint64_t available);

//! The message for a coordinate token that is not a finite number.
[[noreturn]] void fail_coordinate(const std::string& path, std::string_view token, std::uint64_t vertex,
                                  std::uint64_t line);

}  // namespace msp::detail
