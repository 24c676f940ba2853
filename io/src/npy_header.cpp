// The .npy header: a preamble and a Python dict literal. Only the literal forms np.save writes
// are accepted: string values in single or double quotes, True/False, tuples of integers
// (with Python 2's "L" suffix tolerated), optional trailing commas.
#include <fmt/format.h>

#include <cctype>
#include <cstring>
#include <limits>

#include "mgcd/io/error.hpp"
#include "mgcd/io/npy.hpp"

namespace mgcd::io {
namespace {
constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicLen = 6;
constexpr std::size_t kAlign = 64;

class DictParser {
 public:
  DictParser(std::string_view text, std::string_view source) : s_(text), source_(source) {}

  NpyHeader parse() {
    NpyHeader h;
    bool have_descr = false, have_order = false, have_shape = false;
    expect('{');
    for (;;) {
      skip_ws();
      if (peek() == '}') break;
      const std::string key = string_literal("a key");
      expect(':');
      skip_ws();
      if (key == "descr") {
        if (peek() == '[') fail("structured dtypes (a 'descr' list) are not supported");
        h.descr = string_literal("'descr'");
        have_descr = true;
      } else if (key == "fortran_order") {
        h.fortran_order = boolean();
        have_order = true;
      } else if (key == "shape") {
        h.shape = tuple();
        have_shape = true;
      } else {
        fail(fmt::format("unexpected key '{}' in the header", key));
      }
      skip_ws();
      if (peek() == ',')
        ++pos_;
      else if (peek() != '}')
        fail("expected ',' or '}' in the header dict");
    }
    ++pos_;
    skip_ws();
    if (pos_ != s_.size()) fail("unexpected text after the header dict");
    if (!have_descr || !have_order || !have_shape)
      fail("the header dict must have 'descr', 'fortran_order' and 'shape'");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(fmt::format("'{}': not a valid .npy header: {}", source_, what));
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skip_ws() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\t' || s_[pos_] == '\r'))
      ++pos_;
  }
  void expect(char c) {
    skip_ws();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string string_literal(const char* what) {
    skip_ws();
    const char q = peek();
    if (q != '\'' && q != '"') fail(std::string("expected a quoted string for ") + what);
    const std::size_t end = s_.find(q, pos_ + 1);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string out(s_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return out;
  }
  bool boolean() {
    if (s_.substr(pos_, 4) == "True") {
      pos_ += 4;
      return true;
    }
    if (s_.substr(pos_, 5) == "False") {
      pos_ += 5;
      return false;
    }
    fail("'fortran_order' must be True or False");
  }
  std::vector<std::uint64_t> tuple() {
    std::vector<std::uint64_t> out;
    if (peek() != '(') fail("'shape' must be a tuple");
    ++pos_;
    for (;;) {
      skip_ws();
      if (peek() == ')') break;
      if (!std::isdigit(static_cast<unsigned char>(peek())))
        fail("'shape' must hold non-negative integers");
      std::uint64_t v = 0;
      while (std::isdigit(static_cast<unsigned char>(peek()))) {
        const std::uint64_t d = static_cast<std::uint64_t>(peek() - '0');
        if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) fail("'shape' overflows");
        v = v * 10 + d;
        ++pos_;
      }
      if (peek() == 'L') ++pos_;
      out.push_back(v);
      skip_ws();
      if (peek() == ',')
        ++pos_;
      else if (peek() != ')')
        fail("expected ',' or ')' in 'shape'");
    }
    ++pos_;
    return out;
  }

  std::string_view s_;
  std::string_view source_;
  std::size_t pos_ = 0;
};

std::uint32_t le32(const char* p) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(p[k]);
  return v;
}
}  // namespace

NpyHeader parse_npy_header(std::string_view bytes, std::string_view source) {
  if (bytes.size() < 10 || bytes.substr(0, kMagicLen) != std::string_view(kMagic, kMagicLen))
    throw Error(fmt::format("'{}': not a .npy file (no \\x93NUMPY magic at the start)", source));
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  if (major < 1 || major > 3 || minor != 0)
    throw Error(
        fmt::format("'{}': unsupported .npy format version {}.{} (1.0, 2.0 and 3.0 are "
                    "read)",
                    source, major, minor));
  std::size_t len = 0, pre = 0;
  if (major == 1) {
    len = static_cast<unsigned char>(bytes[8]) |
          (std::size_t{static_cast<unsigned char>(bytes[9])} << 8);
    pre = 10;
  } else {
    if (bytes.size() < 12)
      throw Error(fmt::format("'{}': file is truncated inside the .npy header", source));
    len = le32(bytes.data() + 8);
    pre = 12;
  }
  if (bytes.size() < pre + len)
    throw Error(fmt::format("'{}': file is truncated inside the .npy header", source));
  NpyHeader h = DictParser(bytes.substr(pre, len), source).parse();
  h.major = major;
  h.minor = minor;
  h.data_offset = pre + len;
  return h;
}

std::string shape_string(std::span<const std::uint64_t> shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) {
    if (k > 0) s += ", ";
    s += std::to_string(shape[k]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

std::string format_npy_header(std::string_view descr, std::span<const std::uint64_t> shape) {
  std::string dict = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", descr,
                                 shape_string(shape));
  // Pad with spaces and end with a newline so the data starts on a 64-byte boundary, as
  // NumPy does (it lets readers memory-map the array aligned).
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((kAlign - unpadded % kAlign) % kAlign, ' ');
  dict.push_back('\n');
  if (dict.size() > 0xFFFF) throw Error("array shape too long for a .npy 1.0 header");
  std::string out(kMagic, kMagicLen);
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(dict.size() & 0xFF));
  out.push_back(static_cast<char>(dict.size() >> 8));
  return out + dict;
}

}  // namespace mgcd::io
