#pragma once
// A minimal PNG encoder: 8-bit RGB, one IDAT chunk holding a zlib stream of stored (uncompressed)
// deflate blocks, so no compression library is needed (RFC 1950, 1951; PNG spec 1.2).

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace ballast::io::report {

/// An RGB raster, row-major from the top-left corner, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(3 * w * h), 255) {}
};

/// CRC-32 (ISO 3309, polynomial 0xEDB88320) of `data`, continuing from `crc` (0 to start).
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);
/// Adler-32 checksum of `data` (RFC 1950).
std::uint32_t adler32(std::span<const std::uint8_t> data);

/// The PNG file bytes of `image`.
std::vector<std::uint8_t> encode_png(const Image& image);
/// Writes `image` as a PNG file; throws std::runtime_error naming the file if it cannot.
void write_png(const std::filesystem::path& file, const Image& image);

}  // namespace ballast::io::report
