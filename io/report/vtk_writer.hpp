#pragma once
// Legacy VTK (ASCII, "# vtk DataFile Version 3.0") polydata for ParaView: points with a vector
// per point, and lines with a scalar per line.

#include "engine/core/types.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace ballast::io::report {

/// Points (as vertices) with point data: a vector field `name` and its magnitude `name`_magnitude.
void write_vtk_points(const std::filesystem::path& file, const std::string& title, const std::vector<Vec3>& points,
                      const std::string& name, const std::vector<Vec3>& vectors);

/// Two-point lines between `points` with cell data: a scalar field `name` per line.
void write_vtk_lines(const std::filesystem::path& file, const std::string& title, const std::vector<Vec3>& points,
                     const std::vector<std::array<int, 2>>& lines, const std::string& name,
                     const std::vector<double>& values);

}  // namespace ballast::io::report
