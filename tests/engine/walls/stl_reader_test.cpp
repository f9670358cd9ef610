// STL reader: ASCII and binary round trips, detection by content, and error messages.

#include "engine/walls/stl_reader.hpp"

#include "engine/walls/geometry.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ballast {
namespace {

namespace fs = std::filesystem;
using Tri = std::array<Vec3, 3>;

/// Per-test scratch directory, removed afterwards.
class StlReader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / (std::string("ballast_stl_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = path(name);
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }

  fs::path dir_;
};

/// Exactly representable in float, so binary round trips compare exactly.
std::vector<Tri> sample() {
  return {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
          {Vec3(0.5, -0.25, 2), Vec3(1.5, 0.75, 2), Vec3(-3.125, 4, 8)},
          {Vec3(10, 10, 10), Vec3(11, 10, 10), Vec3(10, 10, 12.5)}};
}

std::string ascii_stl(const std::vector<Tri>& tris) {
  std::ostringstream s;
  s.precision(17);
  s << "solid test part\n";
  for (const Tri& t : tris) {
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    s << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (const Vec3& v : t) s << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid test part\n";
  return s.str();
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void put_f32(std::string& s, double v) { put_u32(s, std::bit_cast<std::uint32_t>(static_cast<float>(v))); }

/// Binary STL whose header starts with "solid", as many exporters write it.
std::string binary_stl(const std::vector<Tri>& tris) {
  std::string s = "solid binary file written by the test";
  s.resize(80, ' ');
  put_u32(s, static_cast<std::uint32_t>(tris.size()));
  for (const Tri& t : tris) {
    for (int k = 0; k < 3; ++k) put_f32(s, 0.0);  // normal, ignored by the reader
    for (const Vec3& v : t) {
      for (int k = 0; k < 3; ++k) put_f32(s, v[k]);
    }
    s.append(2, '\0');
  }
  return s;
}

void expect_same(const std::vector<Tri>& got, const std::vector<Tri>& want, double scale = 1.0,
                 const Vec3& offset = Vec3::Zero()) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t t = 0; t < got.size(); ++t) {
    for (int v = 0; v < 3; ++v) {
      EXPECT_NEAR((got[t][v] - (scale * want[t][v] + offset)).norm(), 0.0, 1e-12)
          << "triangle " << t << " vertex " << v;
    }
  }
}

std::string message_of(const std::string& p) {
  try {
    read_stl(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no exception";
}

TEST_F(StlReader, AsciiRoundTrip) {
  const auto p = write("part.stl", ascii_stl(sample()));
  expect_same(read_stl(p), sample());
  expect_same(read_stl(p, 1e-3, Vec3(1, 2, 3)), sample(), 1e-3, Vec3(1, 2, 3));
}

TEST_F(StlReader, BinaryRoundTripDespiteSolidHeader) {
  const auto p = write("part_bin.stl", binary_stl(sample()));
  expect_same(read_stl(p), sample());
  expect_same(read_stl(p, 2.0, Vec3(0, 0, -1)), sample(), 2.0, Vec3(0, 0, -1));
  // And the result builds a wall.
  const auto w = WallGeometry::mesh(read_stl(p));
  EXPECT_EQ(w.feature_count(), 3u);
}

TEST_F(StlReader, AsciiVariants) {
  // No solid name, upper case keywords, '+' signs and exponents, two solids in one file.
  const std::string text =
      "SOLID\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX +1e0 0 0\nVERTEX 0 1.0E+0 0\n"
      "ENDLOOP\nENDFACET\nENDSOLID\n"
      "solid second\nfacet normal 0 0 0 outer loop vertex 0 0 1 vertex 1 0 1 vertex 0 1 1 "
      "endloop endfacet endsolid second";
  const auto tris = read_stl(write("variants.stl", text));
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_EQ(tris[0][1], Vec3(1, 0, 0));
  EXPECT_EQ(tris[1][2], Vec3(0, 1, 1));
}

TEST_F(StlReader, AsciiWithWindowsLineEnds) {
  std::string text = ascii_stl(sample());
  std::string crlf;
  for (char ch : text) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  expect_same(read_stl(write("crlf.stl", crlf)), sample());
}

TEST_F(StlReader, MissingFile) {
  const std::string p = path("does_not_exist.stl");
  const std::string m = message_of(p);
  EXPECT_NE(m.find(p), std::string::npos) << m;
  EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
}

TEST_F(StlReader, TruncatedBinary) {
  std::string bytes = binary_stl(sample());
  bytes.resize(bytes.size() - 10);
  const auto p = write("truncated.stl", bytes);
  const std::string m = message_of(p);
  EXPECT_NE(m.find(p), std::string::npos) << m;
  EXPECT_NE(m.find("truncated binary STL"), std::string::npos) << m;
  EXPECT_NE(m.find("declares 3 triangles (234 bytes)"), std::string::npos) << m;
  EXPECT_NE(m.find("224 bytes"), std::string::npos) << m;
}

TEST_F(StlReader, MalformedAsciiReportsLine) {
  std::string text = ascii_stl(sample());
  // Line 5 is the second vertex of the first facet: break its y coordinate.
  const auto pos = text.find("vertex 1 0 0");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 12, "vertex 1 zero 0");
  const auto p = write("malformed.stl", text);
  const std::string m = message_of(p);
  EXPECT_NE(m.find(p), std::string::npos) << m;
  EXPECT_NE(m.find("line 5: expected a number, found 'zero'"), std::string::npos) << m;

  const auto q = write("no_endloop.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                         "vertex 1 0 0\nvertex 0 1 0\nendfacet\n");
  const std::string n = message_of(q);
  EXPECT_NE(n.find("line 7: expected 'endloop', found 'endfacet'"), std::string::npos) << n;

  const auto r = write("unterminated.stl", "solid x\nfacet normal 0 0 1\n");
  EXPECT_NE(message_of(r).find("found end of file"), std::string::npos) << message_of(r);
}

TEST_F(StlReader, ZeroTriangles) {
  const std::string a = message_of(write("empty_ascii.stl", "solid nothing\nendsolid nothing\n"));
  EXPECT_NE(a.find("no triangles"), std::string::npos) << a;
  const std::string b = message_of(write("empty_binary.stl", binary_stl({})));
  EXPECT_NE(b.find("no triangles"), std::string::npos) << b;
  const std::string c = message_of(write("empty.stl", ""));
  EXPECT_NE(c.find("too short"), std::string::npos) << c;
}

TEST_F(StlReader, DegenerateTrianglesCounted) {
  auto tris = sample();
  tris.push_back({Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)});  // collinear
  tris.push_back({Vec3(5, 5, 5), Vec3(5, 5, 5), Vec3(6, 5, 5)});  // repeated vertex
  const std::string m = message_of(write("degenerate.stl", binary_stl(tris)));
  EXPECT_NE(m.find("2 of 5 triangles are degenerate"), std::string::npos) << m;
  EXPECT_NE(m.find("first is triangle 4"), std::string::npos) << m;
}

TEST_F(StlReader, BinaryWithTrailingBytesIsRejected) {
  std::string bytes = binary_stl(sample());
  bytes.append(7, '\x01');
  const std::string m = message_of(write("trailing.stl", bytes));
  EXPECT_NE(m.find("size mismatch"), std::string::npos) << m;
}

TEST_F(StlReader, RejectsBadScale) {
  const auto p = write("part.stl", ascii_stl(sample()));
  EXPECT_THROW(read_stl(p, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace ballast
