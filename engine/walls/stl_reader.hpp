#pragma once
// Reader for STL triangle meshes (ASCII and binary) used to build mesh walls.

#include "engine/core/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace ballast {

/// Reads the triangles of an ASCII or binary STL file, mapping every vertex v to
/// scale * v + offset (e.g. scale 1e-3 for files in millimetres).
///
/// The format is detected by content: a file whose size is exactly 84 + 50 n bytes (n = the
/// triangle count in bytes 80..83) is binary even if its header starts with "solid"; a file that
/// starts with "solid" and contains only text characters is ASCII. Stored facet normals are
/// ignored (the vertices define the facet). Several `solid` blocks in one ASCII file are read in
/// order.
///
/// Throws std::runtime_error naming the file and the problem: missing/unreadable file, truncated
/// or oversized binary file, malformed ASCII (with the line number), non-finite coordinates, no
/// triangles, or degenerate (zero-area) triangles (with their count and the first one).
/// Throws std::invalid_argument if scale is not finite and > 0 or offset is not finite.
std::vector<std::array<Vec3, 3>> read_stl(const std::string& path, double scale = 1.0,
                                          const Vec3& offset = Vec3::Zero());

}  // namespace ballast
