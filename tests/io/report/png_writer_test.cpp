// The PNG encoder against the published check values of CRC-32 and Adler-32, and its files
// decoded by hand: signature, chunk lengths and CRCs, the IHDR fields, and the stored deflate
// blocks inflated back to the pixels.
#include "io/report/png_writer.hpp"
#include "io/report/raster_plot.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ballast::io::report {
namespace {

std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}

TEST(PngWriter, ChecksumsMatchTheirCheckValues) {
  // CRC-32/ISO-HDLC and Adler-32 check values (RFC 1950 example "Wikipedia").
  EXPECT_EQ(crc32(bytes("123456789")), 0xCBF43926U);
  EXPECT_EQ(crc32(bytes("")), 0U);
  EXPECT_EQ(adler32(bytes("Wikipedia")), 0x11E60398U);
  EXPECT_EQ(adler32(bytes("")), 1U);
}

/// Decodes the chunks of `png`, checks each CRC, and inflates the stored blocks of IDAT.
std::vector<std::uint8_t> decode(const std::vector<std::uint8_t>& png, std::uint32_t& w, std::uint32_t& h) {
  const std::vector<std::uint8_t> sig = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_TRUE(std::equal(sig.begin(), sig.end(), png.begin()));
  std::size_t at = 8;
  std::vector<std::uint8_t> z;
  std::vector<std::string> types;
  while (at + 12 <= png.size()) {
    const std::uint32_t len = be32(png, at);
    const std::string type(png.begin() + static_cast<std::ptrdiff_t>(at + 4), png.begin() + static_cast<std::ptrdiff_t>(at + 8));
    types.push_back(type);
    const std::uint32_t crc = be32(png, at + 8 + len);
    EXPECT_EQ(crc, crc32(std::span<const std::uint8_t>(png.data() + at + 4, len + 4))) << type;
    if (type == "IHDR") {
      w = be32(png, at + 8);
      h = be32(png, at + 12);
      EXPECT_EQ(png[at + 16], 8);  // bit depth
      EXPECT_EQ(png[at + 17], 2);  // RGB
    }
    if (type == "IDAT") z.insert(z.end(), png.begin() + static_cast<std::ptrdiff_t>(at + 8), png.begin() + static_cast<std::ptrdiff_t>(at + 8 + len));
    at += 12 + len;
  }
  EXPECT_EQ(at, png.size());
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  // zlib header, stored blocks (LEN, ~LEN), Adler-32 of the raw data.
  EXPECT_EQ((z[0] * 256 + z[1]) % 31, 0);
  std::vector<std::uint8_t> raw;
  std::size_t p = 2;
  bool last = false;
  while (!last) {
    last = (z[p] & 1) != 0;
    EXPECT_EQ(z[p] & 6, 0);  // BTYPE 00
    const unsigned len = z[p + 1] | (z[p + 2] << 8), nlen = z[p + 3] | (z[p + 4] << 8);
    EXPECT_EQ(len ^ 0xFFFFU, nlen);
    raw.insert(raw.end(), z.begin() + static_cast<std::ptrdiff_t>(p + 5), z.begin() + static_cast<std::ptrdiff_t>(p + 5 + len));
    p += 5 + len;
  }
  EXPECT_EQ(p + 4, z.size());
  EXPECT_EQ(be32(z, p), adler32(raw));
  return raw;
}

TEST(PngWriter, SmallImageDecodesToItsPixels) {
  Image img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      for (int c = 0; c < 3; ++c) img.rgb[static_cast<std::size_t>(3 * (7 * y + x) + c)] = static_cast<std::uint8_t>(10 * x + 50 * c + y);
  const std::vector<std::uint8_t> png = encode_png(img);
  // 8 signature + IHDR (12 + 13) + IDAT (12 + 2 zlib + 5 block + 5 x (1 + 21) + 4 Adler) + IEND 12.
  EXPECT_EQ(png.size(), 8u + 25u + (12u + 2u + 5u + 110u + 4u) + 12u);
  std::uint32_t w = 0, h = 0;
  const std::vector<std::uint8_t> raw = decode(png, w, h);
  EXPECT_EQ(w, 7u);
  EXPECT_EQ(h, 5u);
  ASSERT_EQ(raw.size(), 5u * 22u);
  for (int y = 0; y < 5; ++y) {
    EXPECT_EQ(raw[static_cast<std::size_t>(22 * y)], 0);  // filter: none
    for (int k = 0; k < 21; ++k) EXPECT_EQ(raw[static_cast<std::size_t>(22 * y + 1 + k)], img.rgb[static_cast<std::size_t>(21 * y + k)]);
  }
}

TEST(PngWriter, LargeImageSpansSeveralStoredBlocks) {
  // 200 x 150 RGB = 150 x 601 bytes of scanlines = 90,150: two stored blocks (65,535 + 24,615).
  const Image img = render_plot(Plot{});
  Image big(200, 150);
  const std::vector<std::uint8_t> png = encode_png(big);
  EXPECT_EQ(png.size(), 8u + 25u + (12u + 2u + 2u * 5u + 90150u + 4u) + 12u);
  std::uint32_t w = 0, h = 0;
  EXPECT_EQ(decode(png, w, h).size(), 90150u);
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 560);
}

}  // namespace
}  // namespace ballast::io::report
