#pragma once
// Helpers shared by the verification tests: reading the reference CSVs of the shared folder and
// small closed forms that do not depend on the engine.

#include "engine/system/system.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ballast::verification {

/// Splits one CSV line, honouring double quotes ("a,b" is one field).
inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field.push_back(c);
    }
  }
  out.push_back(field);
  return out;
}

/// A reference table of `shared/reference/`: '#' lines are comments, the first other line is
/// the header.
class ReferenceCsv {
 public:
  explicit ReferenceCsv(const std::string& file_name) {
    const std::string path = std::string(BALLAST_SHARED_DIR) + "/reference/" + file_name;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open reference file " + path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (header_.empty()) {
        header_ = split_csv_line(line);
      } else {
        rows_.push_back(split_csv_line(line));
      }
    }
  }

  [[nodiscard]] std::size_t rows() const { return rows_.size(); }

  [[nodiscard]] const std::string& text(std::size_t row, const std::string& column) const {
    for (std::size_t c = 0; c < header_.size(); ++c) {
      if (header_[c] == column) return rows_.at(row).at(c);
    }
    throw std::runtime_error("no column " + column);
  }

  [[nodiscard]] double number(std::size_t row, const std::string& column) const {
    const std::string& s = text(row, column);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str()) throw std::runtime_error("not a number: " + s);
    return v;
  }

  /// Rows whose `column` equals `value`.
  [[nodiscard]] std::vector<std::size_t> select(const std::string& column, const std::string& value) const {
    std::vector<std::size_t> out;
    for (std::size_t r = 0; r < rows_.size(); ++r)
      if (text(r, column) == value) out.push_back(r);
    return out;
  }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// Every number in `s` after the first occurrence of `marker` (all of `s` if marker is empty),
/// e.g. "+-10 m/s each" -> {10}, "(e_in = 0.2 0.4 0.6)" after "e_in" -> {0.2, 0.4, 0.6}.
inline std::vector<double> numbers_in(const std::string& s, const std::string& marker = "") {
  std::vector<double> out;
  std::size_t pos = marker.empty() ? 0 : s.find(marker);
  if (pos == std::string::npos) return out;
  pos += marker.size();
  while (pos < s.size()) {
    const auto c = static_cast<unsigned char>(s[pos]);
    if (std::isdigit(c) != 0) {
      char* end = nullptr;
      out.push_back(std::strtod(s.c_str() + pos, &end));
      pos = static_cast<std::size_t>(end - s.c_str());
    } else {
      ++pos;
    }
  }
  return out;
}

/// Solid sphere mass rho 4/3 pi R^3, kg.
inline double ball_mass(double rho, double r) { return rho * 4.0 / 3.0 * pi * r * r * r; }

/// PFC deformability method, linear contact: kn = A E* / L, A = pi rmin^2, L = R1 + R2 (sphere
/// pair) or L = R (sphere on a wall), written out here independently of the engine.
inline double deformability_kn_pair(double emod, double r) { return pi * r * r * emod / (2.0 * r); }
inline double deformability_kn_wall(double emod, double r) { return pi * r * r * emod / r; }

/// Linear spring-dashpot restitution for damping ratio beta: e = exp(-beta pi / sqrt(1 - beta^2)).
inline double restitution_of_beta(double beta) {
  return std::exp(-beta * pi / std::sqrt(1.0 - beta * beta));
}
/// Inverse: beta = -ln e / sqrt(pi^2 + ln^2 e).
inline double beta_of_restitution(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(pi * pi + l * l);
}

/// Adds a plane wall through `point` with outward normal `normal` (into the spheres' side).
inline void add_plane(System& sys, MaterialIndex mat, const Vec3& point, const Vec3& normal,
                      const std::string& name = "plane") {
  sys.walls.emplace_back(name, mat, WallGeometry::plane(point, normal), 0.0);
}

/// Two spheres of radius `r` touching along x at (0.5, 0.5, 0.5), both held (a test moves them
/// by velocity), bonded with the material's bond law (set it first); returns the bonds installed.
inline std::int64_t add_held_bonded_pair(System& sys, MaterialIndex mat, double density, double r, double dt) {
  sys.settings.dt = dt;
  sys.settings.skin = 0.1 * r;
  const double m = ball_mass(density, r);
  sys.particles.add(1, Vec3(0.5, 0.5, 0.5), r, m, mat, 1);
  sys.particles.add(2, Vec3(0.5 + 2.0 * r, 0.5, 0.5), r, m, mat, 1);
  sys.particles.fixity[0] = fix_all;
  sys.particles.fixity[1] = fix_all;
  sys.initialize();
  return sys.install_bonds();
}

}  // namespace ballast::verification
