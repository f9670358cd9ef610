#include "io/report/vtk_writer.hpp"

#include <cstdio>
#include <stdexcept>

namespace ballast::io::report {
namespace {

std::FILE* open_vtk(const std::filesystem::path& file, const std::string& title, const std::vector<Vec3>& points) {
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (f == nullptr) throw std::runtime_error(file.string() + ": cannot open for writing");
  std::fprintf(f, "# vtk DataFile Version 3.0\n%s\nASCII\nDATASET POLYDATA\nPOINTS %zu double\n", title.c_str(), points.size());
  for (const Vec3& x : points) std::fprintf(f, "%.9g %.9g %.9g\n", x.x(), x.y(), x.z());
  return f;
}

void close_vtk(std::FILE* f, const std::filesystem::path& file) {
  if (std::fclose(f) != 0) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace

void write_vtk_points(const std::filesystem::path& file, const std::string& title, const std::vector<Vec3>& points,
                      const std::string& name, const std::vector<Vec3>& vectors) {
  if (vectors.size() != points.size()) throw std::invalid_argument(file.string() + ": one vector per point needed");
  std::FILE* f = open_vtk(file, title, points);
  const std::size_t n = points.size();
  std::fprintf(f, "VERTICES %zu %zu\n", n, 2 * n);
  for (std::size_t k = 0; k < n; ++k) std::fprintf(f, "1 %zu\n", k);
  std::fprintf(f, "POINT_DATA %zu\nVECTORS %s double\n", n, name.c_str());
  for (const Vec3& v : vectors) std::fprintf(f, "%.9g %.9g %.9g\n", v.x(), v.y(), v.z());
  std::fprintf(f, "SCALARS %s_magnitude double 1\nLOOKUP_TABLE default\n", name.c_str());
  for (const Vec3& v : vectors) std::fprintf(f, "%.9g\n", v.norm());
  close_vtk(f, file);
}

void write_vtk_lines(const std::filesystem::path& file, const std::string& title, const std::vector<Vec3>& points,
                     const std::vector<std::array<int, 2>>& lines, const std::string& name,
                     const std::vector<double>& values) {
  if (values.size() != lines.size()) throw std::invalid_argument(file.string() + ": one value per line needed");
  std::FILE* f = open_vtk(file, title, points);
  std::fprintf(f, "LINES %zu %zu\n", lines.size(), 3 * lines.size());
  for (const auto& l : lines) std::fprintf(f, "2 %d %d\n", l[0], l[1]);
  std::fprintf(f, "CELL_DATA %zu\nSCALARS %s double 1\nLOOKUP_TABLE default\n", lines.size(), name.c_str());
  for (const double v : values) std::fprintf(f, "%.9g\n", v);
  close_vtk(f, file);
}

}  // namespace ballast::io::report
