#include "core/text_scan.h"

#include <locale.h>

#include <algorithm>
#include <cctype>
#include <clocale>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"

namespace autocage {
namespace text {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    // Equal bytes need no tolower, a call into the C library per byte.
    if (a[i] != b[i] && std::tolower(static_cast<unsigned char>(a[i])) !=
                            std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

std::string quote(std::string_view token) {
  constexpr size_t kMax = 24;
  std::string out = "'";
  for (size_t i = 0; i < token.size() && i < kMax; ++i) {
    unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (token.size() > kMax) out += "...";
  return out + "'";
}

Number parse_real(std::string_view token, double& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  // from_chars rejects a leading '+', which OBJ and OFF writers do emit.
  if (begin != end && *begin == '+' && end - begin > 1 && begin[1] != '-') ++begin;
  const char* stop = begin;
  if (parse_short_decimal(stop, end, value) && stop == end) return Number::Ok;
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ptr != end || begin == end) return Number::NotANumber;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports underflow (1e-400) like overflow; an underflow is a legal zero. strtod
    // tells them apart, in the "C" locale whatever the program's locale is.
    static const locale_t c_locale = ::newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(0));
    std::string copy(begin, end);
    value = ::strtod_l(copy.c_str(), nullptr, c_locale);
    return std::isfinite(value) ? Number::Ok : Number::OutOfRange;
  }
  return ec == std::errc() ? Number::Ok : Number::NotANumber;
}

bool parse_integer(std::string_view token, long& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+' && end - begin > 1 && begin[1] != '-') ++begin;
  long long v = 0;
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ptr != end || begin == end) return false;
  if (ec == std::errc::result_out_of_range) {
    v = *begin == '-' ? std::numeric_limits<long long>::min()
                      : std::numeric_limits<long long>::max();
  } else if (ec != std::errc()) {
    return false;
  }
  value = static_cast<long>(std::clamp<long long>(v, -kMaxElements - 1, kMaxElements + 1));
  return true;
}

void split(std::string_view line, std::string_view separators, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0;
  while (i < line.size()) {
    size_t start = line.find_first_not_of(separators, i);
    if (start == std::string_view::npos) break;
    size_t stop = line.find_first_of(separators, start);
    if (stop == std::string_view::npos) stop = line.size();
    out.push_back(line.substr(start, stop - start));
    i = stop;
  }
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  size_t stop = text_.find_first_of("\r\n", pos_);
  if (stop == std::string_view::npos) stop = text_.size();
  line = text_.substr(pos_, stop - pos_);
  pos_ = stop;
  if (pos_ < text_.size() && text_[pos_] == '\r') ++pos_;
  if (pos_ < text_.size() && text_[pos_] == '\n' && (stop == pos_ || text_[pos_ - 1] == '\r'))
    ++pos_;
  ++number_;
  return true;
}

std::string_view strip_bom(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

long line_of(std::string_view text, size_t pos) {
  long line = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n')))
      ++line;
  }
  return line;
}

namespace {

bool is_control(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') || c == 0x7f;
}

}  // namespace

// Every byte of a file goes through here, so blocks of 64 are tested without a branch per byte
// (the compiler makes vector code of that) and only a block that holds a bad byte is searched.
size_t first_control(std::string_view text) {
  const auto* bytes = reinterpret_cast<const uint8_t*>(text.data());
  constexpr size_t kBlock = 64;
  size_t from = 0;
  for (; from + kBlock <= text.size(); from += kBlock) {
    // is_control without branches, in byte arithmetic so that a vector lane is one byte: below
    // '\t', from 0x0e to 0x1f, or DEL.
    uint8_t bad = 0;
    for (size_t i = from; i < from + kBlock; ++i) {
      const uint8_t c = bytes[i];
      bad |= static_cast<uint8_t>(c < 0x09) | static_cast<uint8_t>(uint8_t(c - 0x0e) < 0x12) |
             static_cast<uint8_t>(c == 0x7f);
    }
    if (bad) break;
  }
  while (from < text.size() && !is_control(bytes[from])) ++from;
  return from;
}

void reject_binary(std::string_view text, const std::string& name, const char* format) {
  const size_t bad = first_control(text);
  if (bad == text.size()) return;
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[bad]));
  throw InputError(name,
                   std::string("binary data (byte ") + byte + ") in a text " + format + " file",
                   line_of(text, bad));
}

Vec3 read_position(const std::vector<std::string_view>& tokens, size_t first,
                   const std::string& name, long line) {
  if (tokens.size() < first + 3)
    throw InputError(
        name, "vertex needs 3 coordinates, found " + std::to_string(tokens.size() - first), line);
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    std::string_view t = tokens[first + k];
    switch (parse_real(t, p[k])) {
      case Number::NotANumber:
        throw InputError(name, "coordinate " + quote(t) + " is not a number", line);
      case Number::OutOfRange:
        throw InputError(name, "coordinate " + quote(t) + " is out of range", line);
      case Number::Ok:
        break;
    }
    if (!std::isfinite(p[k]))
      throw InputError(name, "coordinate " + quote(t) + " is not finite", line);
  }
  return p;
}

void append_real(std::string& out, double v) {
  char buf[32];
  auto result = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, result.ptr);
}

}  // namespace text
}  // namespace autocage
