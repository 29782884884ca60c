// Shared pieces of msp's mesh parsers (io/mesh_parsers.h): the text cursor, exact number
// parsing (std::from_chars), and the messages every parser uses.
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include "msp/core/errors.h"
#include "msp/io/mesh_parsers.h"

namespace msp::detail {

void fail(const std::string& path, const std::string& what) { throw IOError(path + ": " + what); }

bool parse_double(std::string_view token, double& x) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  if (token.empty()) return false;
  // GCC 12's from_chars for double is correctly rounded (it is Lemire's fast_float algorithm);
  // it refuses hexadecimal without a format flag and reports over- and underflow as out of range.
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), x);
  return ec == std::errc{} && ptr == token.data() + token.size() && std::isfinite(x);
}

bool parse_int(std::string_view token, std::int64_t& x) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), x);
  return ec == std::errc{} && ptr == token.data() + token.size();
}

namespace {
inline bool is_blank(char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f'; }
}  // namespace

void TextCursor::skip_blanks() {
  for (;;) {
    while (p_ < end_ && is_blank(*p_)) ++p_;
    if (!continuation_ || p_ >= end_ || *p_ != '\\') return;
    const char* q = p_ + 1;
    if (q < end_ && *q == '\r') ++q;
    if (q >= end_ || *q != '\n') return;
    p_ = q + 1;  // a backslash at the end of a line joins the next line to it
    ++line_;
  }
}

std::string_view TextCursor::token(bool comments_end_line) {
  skip_blanks();
  if (p_ >= end_ || *p_ == '\n' || (comments_end_line && *p_ == '#')) return {};
  const char* start = p_;
  while (p_ < end_ && *p_ != '\n' && !is_blank(*p_)) {
    if (continuation_ && *p_ == '\\' && (p_ + 1 == end_ || p_[1] == '\n' || p_[1] == '\r')) break;
    ++p_;
  }
  return {start, static_cast<std::size_t>(p_ - start)};
}

bool TextCursor::at_line_end(bool comments_end_line) {
  skip_blanks();
  return p_ >= end_ || *p_ == '\n' || (comments_end_line && *p_ == '#');
}

void TextCursor::next_line() {
  if (p_ >= end_) return;
  const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
  if (!nl) {
    p_ = end_;
    return;
  }
  p_ = static_cast<const char*>(nl) + 1;
  ++line_;
}

void TextCursor::skip_blank_and_comment_lines() {
  for (;;) {
    skip_blanks();
    if (p_ >= end_) return;
    if (*p_ == '\n') {
      ++p_;
      ++line_;
    } else if (*p_ == '#') {
      next_line();
    } else {
      return;
    }
  }
}

bool TextCursor::on_last_unterminated_line() const {
  return p_ >= end_ || std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)) == nullptr;
}

void check_plausible(const std::string& path, const std::string& what, std::uint64_t count, std::uint64_t min_bytes,
                     std::uint64_t available) {
  if (min_bytes > 0 && count > available / min_bytes)
    fail(path, "truncated or corrupt header: it declares " + std::to_string(count) + " " + what +
                   ", which need at least " + std::to_string(count) + " x " + std::to_string(min_bytes) +
                   " bytes, but the file has only " + std::to_string(available) + " bytes after the header");
}

void fail_coordinate(const std::string& path, std::string_view token, std::uint64_t vertex, std::uint64_t line) {
  fail(path, "vertex " + std::to_string(vertex) + " (line " + std::to_string(line) + ") has coordinate '" +
                 std::string(token.substr(0, 64)) +
                 "', which is not a finite number (NaN, infinite, out of range or malformed)");
}

}  // namespace msp::detail
