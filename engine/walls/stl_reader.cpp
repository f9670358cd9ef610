#include "engine/walls/stl_reader.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace ballast {

namespace {

constexpr std::size_t header_bytes = 84;    // 80-byte header + uint32 triangle count
constexpr std::size_t triangle_bytes = 50;  // 12 floats + uint16 attribute

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("STL file '" + path + "': " + what);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file (missing or unreadable)");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(path, "read error");
  return std::move(s).str();
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool starts_with_solid(std::string_view data) {
  std::size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  return data.size() - i >= 5 && iequals(data.substr(i, 5), "solid");
}

/// True when no byte is a control character other than white space (binary floats almost
/// always contain some, e.g. zero bytes).
bool looks_like_text(std::string_view data) {
  return std::none_of(data.begin(), data.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return (u < 0x20 && u != '\t' && u != '\n' && u != '\r' && u != '\v' && u != '\f') || u == 0x7f;
  });
}

std::uint32_t load_u32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

/// Little-endian IEEE float, independent of the host byte order.
double load_f32(const char* p) { return static_cast<double>(std::bit_cast<float>(load_u32(p))); }

using Triangles = std::vector<std::array<Vec3, 3>>;

Triangles parse_binary(const std::string& path, std::string_view data) {
  const std::uint32_t n = load_u32(data.data() + 80);
  Triangles out;
  out.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* p = data.data() + header_bytes + static_cast<std::size_t>(t) * triangle_bytes + 12;
    std::array<Vec3, 3> tri;
    for (int v = 0; v < 3; ++v) {
      tri[v] = Vec3(load_f32(p), load_f32(p + 4), load_f32(p + 8));
      p += 12;
      if (!tri[v].allFinite()) {
        fail(path, "triangle " + std::to_string(t + 1) + " has a non-finite coordinate");
      }
    }
    out.push_back(tri);
  }
  return out;
}

/// Splits ASCII STL into white-space separated tokens, tracking line numbers for messages.
class Lexer {
 public:
  Lexer(const std::string& path, std::string_view data) : path_(path), data_(data) {}

  /// Next token, or an empty view at the end of the input.
  std::string_view next() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    return data_.substr(start, pos_ - start);
  }

  /// Skips the rest of the current line (solid names may contain spaces or be absent).
  void skip_line() {
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }

  void expect(std::string_view word) {
    const std::string_view tok = next();
    if (!iequals(tok, word)) error("expected '" + std::string(word) + "', found " + show(tok));
  }

  double number() {
    std::string_view tok = next();
    if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);  // from_chars rejects '+'
    double v = 0.0;
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (tok.empty() || ec != std::errc() || end != tok.data() + tok.size()) {
      error("expected a number, found " + show(tok));
    }
    if (!std::isfinite(v)) error("non-finite number " + show(tok));
    return v;
  }

  [[noreturn]] void error(const std::string& what) const {
    fail(path_, "line " + std::to_string(line_) + ": " + what);
  }

  static std::string show(std::string_view tok) {
    if (tok.empty()) return "end of file";
    std::string s(1, '\'');  // built by appending: GCC 12 warns falsely on "'" + string
    s.append(tok);
    s += '\'';
    return s;
  }

 private:
  const std::string& path_;
  std::string_view data_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

Triangles parse_ascii(const std::string& path, std::string_view data) {
  Lexer lex(path, data);
  Triangles out;
  for (std::string_view tok = lex.next(); !tok.empty(); tok = lex.next()) {
    if (!iequals(tok, "solid")) lex.error("expected 'solid', found " + Lexer::show(tok));
    lex.skip_line();
    for (;;) {
      tok = lex.next();
      if (iequals(tok, "endsolid")) {
        lex.skip_line();
        break;
      }
      if (!iequals(tok, "facet")) {
        lex.error("expected 'facet' or 'endsolid', found " + Lexer::show(tok));
      }
      lex.expect("normal");
      for (int k = 0; k < 3; ++k) lex.number();  // the stored normal is not trusted
      lex.expect("outer");
      lex.expect("loop");
      std::array<Vec3, 3> tri;
      for (Vec3& v : tri) {
        lex.expect("vertex");
        v.x() = lex.number();
        v.y() = lex.number();
        v.z() = lex.number();
      }
      lex.expect("endloop");
      lex.expect("endfacet");
      out.push_back(tri);
    }
  }
  return out;
}

}  // namespace

std::vector<std::array<Vec3, 3>> read_stl(const std::string& path, double scale,
                                          const Vec3& offset) {
  if (!std::isfinite(scale) || !(scale > 0.0)) {
    throw std::invalid_argument("read_stl: scale must be finite and > 0, got " +
                                std::to_string(scale));
  }
  if (!offset.allFinite()) throw std::invalid_argument("read_stl: offset must be finite");

  const std::string data = read_all(path);
  const std::size_t size = data.size();
  Triangles tris;
  const std::uint64_t declared = size >= header_bytes ? load_u32(data.data() + 80) : 0;
  const std::uint64_t expected = header_bytes + triangle_bytes * declared;
  if (size >= header_bytes && expected == size) {
    tris = parse_binary(path, data);
  } else if (starts_with_solid(data) && looks_like_text(data)) {
    tris = parse_ascii(path, data);
  } else if (size < header_bytes) {
    fail(path, "not an ASCII STL (no 'solid' keyword or binary content) and too short for a "
               "binary STL (" + std::to_string(size) + " bytes, need at least 84)");
  } else if (size < expected) {
    fail(path, "truncated binary STL: the header declares " + std::to_string(declared) +
                   " triangles (" + std::to_string(expected) + " bytes) but the file has " +
                   std::to_string(size) + " bytes");
  } else {
    fail(path, "binary STL size mismatch: the header declares " + std::to_string(declared) +
                   " triangles (" + std::to_string(expected) + " bytes) but the file has " +
                   std::to_string(size) + " bytes");
  }
  if (tris.empty()) fail(path, "contains no triangles");

  // Same zero-area criterion as WallGeometry::mesh, so every file read here builds a mesh.
  std::size_t degenerate = 0, first_degenerate = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    auto& tri = tris[t];
    for (Vec3& v : tri) v = scale * v + offset;
    const double longest = std::max({(tri[1] - tri[0]).squaredNorm(),
                                     (tri[2] - tri[1]).squaredNorm(),
                                     (tri[0] - tri[2]).squaredNorm()});
    if (!((tri[1] - tri[0]).cross(tri[2] - tri[0]).norm() > 1e-12 * longest)) {
      if (degenerate++ == 0) first_degenerate = t;
    }
  }
  if (degenerate > 0) {
    fail(path, std::to_string(degenerate) + " of " + std::to_string(tris.size()) +
                   " triangles are degenerate (zero area); the first is triangle " +
                   std::to_string(first_degenerate + 1));
  }
  return tris;
}

}  // namespace ballast
