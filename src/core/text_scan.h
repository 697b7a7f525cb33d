// The strict scanning of untrusted text that the OBJ, OFF, ASCII STL and ASCII PLY readers share:
// numbers read as std::from_chars reads them (correctly rounded), lines numbered the way every
// reader numbers them, tokens quoted safely into one-line messages, and a forward cursor for
// the plain lines that make up nearly all of a real file (the fast path, below).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/mesh.h"

namespace autocage {
namespace text {

/// The most elements (vertices, faces) a mesh may have: indices are ints.
constexpr long kMaxElements = std::numeric_limits<int>::max();

std::string lower(std::string_view s);
bool iequals(std::string_view a, std::string_view b);

/// A token from the file, shortened and with control bytes escaped, so messages stay one line.
std::string quote(std::string_view token);

enum class Number { Ok, NotANumber, OutOfRange };

/// A whole token as a real: a leading '+' is allowed, an underflow is a legal zero, an overflow
/// is OutOfRange.
Number parse_real(std::string_view token, double& value);

/// A whole token as an integer, clamped to just beyond int's range so that any count or index too
/// large fails a later range check; false if it is not an integer.
bool parse_integer(std::string_view token, long& value);

/// Splits at any of `separators`, dropping empty pieces.
void split(std::string_view line, std::string_view separators, std::vector<std::string_view>& out);

/// Lines ending in "\n", "\r\n" or "\r", numbered from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line);
  long number() const { return number_; }
  size_t position() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  long number_ = 0;
};

std::string_view strip_bom(std::string_view text);

/// The line (numbered as LineReader numbers them) that holds byte `pos`.
long line_of(std::string_view text, size_t pos);

/// Where the first control byte (not a tab, line or page break) is, or the text's size.
size_t first_control(std::string_view text);

/// A text format holding control bytes is binary data or corruption: InputError naming the byte
/// and its line.
void reject_binary(std::string_view text, const std::string& name, const char* format);

/// Coordinates `tokens[first, first + 3)` of a vertex; InputError unless they are finite numbers.
Vec3 read_position(const std::vector<std::string_view>& tokens, size_t first,
                   const std::string& name, long line);

/// Appends the shortest text that reads back to exactly `v`.
void append_real(std::string& out, double v);

// ---------------------------------------------------------------------------------------------
// The fast path: a pointer moving forward over the text parses numbers where they stand, with no
// token list and no copy. It accepts only the plain shape of a line and gives up on anything
// else, which the token-splitting code then reads again from the start of the line.

inline bool is_eol(char c) { return c == '\n' || c == '\r'; }

/// What separates tokens: OBJ splits at space and tab only (as tinyobjloader does); OFF and STL
/// also at \v and \f, and a '#' ends OFF's tokens for the rest of the line.
struct ObjSyntax {
  static bool is_space(char c) { return c == ' ' || c == '\t'; }
  static bool ends_token(char c) { return is_space(c) || is_eol(c); }
};
struct OffSyntax {
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
  static bool ends_token(char c) { return is_space(c) || is_eol(c) || c == '#'; }
};

/// A cursor over lines numbered as LineReader numbers them.
struct LineCursor {
  const char* p;      // inside the current line
  const char* end;    // of the text
  const char* start;  // of the current line
  long number;        // of the current line

  LineCursor(std::string_view text, size_t pos, long lines_before)
      : p(text.data() + pos), end(text.data() + text.size()), start(p), number(lines_before) {}

  /// Moves to the line at p; false at the end of the text.
  bool begin_line() {
    if (p == end) return false;
    start = p;
    ++number;
    return true;
  }
  /// Moves p past the current line's end ("\n", "\r\n" or "\r").
  void end_line() {
    while (p != end && !is_eol(*p)) ++p;
    if (p == end) return;
    if (*p++ == '\r' && p != end && *p == '\n') ++p;
  }
  std::string_view line() const {
    const char* stop = start;
    while (stop != end && !is_eol(*stop)) ++stop;
    return std::string_view(start, static_cast<size_t>(stop - start));
  }
  template <class Syntax>
  void skip_spaces() {
    while (p != end && Syntax::is_space(*p)) ++p;
  }
  template <class Syntax>
  bool at_token_end() const {
    return p == end || Syntax::ends_token(*p);
  }
};

// Powers of ten that doubles hold exactly.
constexpr double kExactPowersOfTen[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

/// A decimal with no exponent and at most 15 digits (as coordinates are mostly written), p moved
/// past it; false for anything else. Its value is m / 10^k with m < 10^15 < 2^53 and k <= 15,
/// both exact doubles, so one division, correctly rounded, gives the correctly rounded value: the
/// very double from_chars gives (Clinger's fast path), for a third of the time.
inline bool parse_short_decimal(const char*& p, const char* end, double& value) {
  const char* q = p;
  const bool negative = q != end && *q == '-';
  if (negative) ++q;
  uint64_t m = 0;
  int digits = 0, fraction = 0;
  for (; q != end && static_cast<unsigned char>(*q - '0') < 10; ++q, ++digits)
    m = 10 * m + static_cast<uint64_t>(*q - '0');
  if (q != end && *q == '.') {
    for (++q; q != end && static_cast<unsigned char>(*q - '0') < 10; ++q, ++digits, ++fraction)
      m = 10 * m + static_cast<uint64_t>(*q - '0');
  }
  if (digits == 0 || digits > 15 || (q != end && (*q == 'e' || *q == 'E'))) return false;
  const double v = static_cast<double>(m) / kExactPowersOfTen[fraction];
  value = negative ? -v : v;
  p = q;
  return true;
}

/// A finite coordinate that parse_real would read the same way, p moved past it; false for
/// anything else. from_chars may be given the rest of the text: no token end is part of a number.
template <class Syntax>
bool scan_real(LineCursor& in, double& value) {
  const char* begin = in.p;
  if (*begin == '+' && begin + 1 != in.end && begin[1] != '-' && !Syntax::ends_token(begin[1]))
    ++begin;
  if (parse_short_decimal(begin, in.end, value)) {
    in.p = begin;
    return in.at_token_end<Syntax>();
  }
  const auto [stop, ec] = std::from_chars(begin, in.end, value);
  if (ec != std::errc() || !std::isfinite(value)) return false;
  in.p = stop;
  return in.at_token_end<Syntax>();
}

/// The next token's first three coordinates, p moved past them; false if the line has fewer
/// tokens or one of them is not a plain finite number.
template <class Syntax>
bool scan_position(LineCursor& in, Vec3& position) {
  for (int k = 0; k < 3; ++k) {
    in.skip_spaces<Syntax>();
    if (in.at_token_end<Syntax>() || !scan_real<Syntax>(in, position[k])) return false;
  }
  return true;
}

/// Faces with more corners than this are left to the token-splitting code.
constexpr int kFastCorners = 16;

/// 1 to 9 decimal digits (so below int's range), p moved past them.
inline bool scan_digits(LineCursor& in, long& value) {
  const char* first = in.p;
  long v = 0;
  while (in.p != in.end && static_cast<unsigned char>(*in.p - '0') < 10 && in.p - first < 10)
    v = 10 * v + (*in.p++ - '0');
  value = v;
  return in.p != first && in.p - first <= 9;
}

}  // namespace text
}  // namespace autocage
