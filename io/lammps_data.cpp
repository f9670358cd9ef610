#include "io/lammps_data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "io/input_error.hpp"

namespace ballast::io {
namespace {

// Section keywords of the LAMMPS data format (read_data). Atoms and Velocities are read, the
// others are skipped; a line starting with a letter that is none of these is an error.
constexpr std::array<std::string_view, 30> section_keywords = {
    "Atoms",                    "Velocities",           "Masses",
    "Ellipsoids",               "Lines",                "Triangles",
    "Bodies",                   "Bonds",                "Angles",
    "Dihedrals",                "Impropers",            "Pair Coeffs",
    "PairIJ Coeffs",            "Bond Coeffs",          "Angle Coeffs",
    "Dihedral Coeffs",          "Improper Coeffs",      "BondBond Coeffs",
    "BondAngle Coeffs",         "MiddleBondTorsion Coeffs", "EndBondTorsion Coeffs",
    "AngleTorsion Coeffs",      "AngleAngleTorsion Coeffs", "BondBond13 Coeffs",
    "AngleAngle Coeffs",        "Atom Type Labels",     "Bond Type Labels",
    "Angle Type Labels",        "Dihedral Type Labels", "Improper Type Labels"};

constexpr std::size_t sphere_columns = 7;
constexpr std::size_t sphere_columns_with_image = 10;
constexpr std::size_t velocity_columns = 7;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits `line` at '#': returns the part before it, puts the trimmed part after it in `comment`.
std::string_view strip_comment(std::string_view line, std::string_view& comment) {
  const std::size_t hash = line.find('#');
  if (hash == std::string_view::npos) {
    comment = {};
    return line;
  }
  comment = trim(line.substr(hash + 1));
  return line.substr(0, hash);
}

/// Whitespace-separated tokens of one line; counts all of them but keeps only the first `capacity`.
struct Tokens {
  static constexpr std::size_t capacity = 16;
  std::array<std::string_view, capacity> token{};
  std::size_t count = 0;

  [[nodiscard]] std::string_view operator[](std::size_t i) const { return token[i]; }
};

Tokens split(std::string_view s) {
  Tokens t;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i == s.size()) break;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (t.count < Tokens::capacity) t.token[t.count] = s.substr(start, i - start);
    ++t.count;
  }
  return t;
}

bool is_section_keyword(std::string_view s) {
  return std::find(section_keywords.begin(), section_keywords.end(), s) != section_keywords.end();
}

template <class Int>
bool parse_integer(std::string_view s, Int& out) {
  if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

bool parse_real(std::string_view s, double& out) {
  if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out, std::chars_format::general);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

std::string quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  out.append(s);
  out.push_back('\'');
  return out;
}

/// Single pass over the file text; keeps the current line for error messages.
class Parser {
 public:
  Parser(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  LammpsData run() {
    std::string_view content;
    next_line();  // the first line is the title, always skipped (as in LAMMPS)
    bool at_section = false;
    while (next_line()) {
      content = trim(strip_comment(line_, comment_));
      if (content.empty()) continue;
      if (is_letter(content.front())) {
        at_section = true;
        break;
      }
      parse_header_line(content);
    }
    box_length_ = data_.hi - data_.lo;
    while (at_section) at_section = parse_section();

    if (!atoms_seen_ && data_.atom_count > 0) {
      fail_at(line_number_, "Atoms",
              "end of file without an Atoms section, but the header declares " +
                  std::to_string(data_.atom_count) + " atoms");
    }
    return std::move(data_);
  }

 private:
  // Advances to the next line; false at the end of the text.
  bool next_line() {
    if (pos_ >= text_.size()) return false;
    const std::size_t eol = text_.find('\n', pos_);
    const std::size_t end = eol == std::string::npos ? text_.size() : eol;
    line_ = std::string_view(text_).substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_number_;
    return true;
  }

  [[noreturn]] void fail_at(int line, const std::string& key, const std::string& problem) const {
    throw InputError(path_, key, line, 0, problem);
  }

  // Error on the current line; `token` (a view into it) gives the column.
  [[noreturn]] void fail(const std::string& key, std::string_view token,
                         const std::string& problem) const {
    int column = 0;
    if (!token.empty() && token.data() >= line_.data() &&
        token.data() < line_.data() + line_.size()) {
      column = static_cast<int>(token.data() - line_.data()) + 1;
    }
    throw InputError(path_, key, line_number_, column, problem);
  }

  template <class Int>
  Int integer(const std::string& key, std::string_view token, const char* what) const {
    Int value{};
    if (!parse_integer(token, value)) {
      fail(key, token, std::string(what) + " must be an integer, found " + quoted(token));
    }
    return value;
  }

  double real(const std::string& key, std::string_view token, const char* what) const {
    double value = 0.0;
    if (!parse_real(token, value)) {
      fail(key, token, std::string(what) + " must be a finite number, found " + quoted(token));
    }
    return value;
  }

  void parse_header_line(std::string_view content) {
    const Tokens t = split(content);
    std::size_t n_values = 0;
    while (n_values < t.count && n_values < Tokens::capacity && !is_letter(t[n_values].front())) {
      ++n_values;
    }
    if (n_values >= t.count || n_values >= Tokens::capacity) return;  // no keyword: ignore
    std::string keyword(t[n_values]);
    for (std::size_t i = n_values + 1; i < t.count && i < Tokens::capacity; ++i) {
      keyword += ' ';
      keyword += t[i];
    }
    const auto expect_values = [&](std::size_t n) {
      if (n_values != n) {
        fail(keyword, t[0], "expected " + std::to_string(n) + " value(s) before '" + keyword +
                                "', found " + std::to_string(n_values));
      }
    };
    if (keyword == "atoms") {
      expect_values(1);
      data_.atom_count = integer<std::int64_t>(keyword, t[0], "the atom count");
      if (data_.atom_count < 0) fail(keyword, t[0], "the atom count must not be negative");
    } else if (keyword == "atom types") {
      expect_values(1);
      data_.atom_types = integer<int>(keyword, t[0], "the number of atom types");
      if (data_.atom_types < 1) fail(keyword, t[0], "the number of atom types must be at least 1");
    } else if (keyword == "xlo xhi" || keyword == "ylo yhi" || keyword == "zlo zhi") {
      expect_values(2);
      const int axis = keyword[0] - 'x';
      const double lo = real(keyword, t[0], "the lower bound");
      const double hi = real(keyword, t[1], "the upper bound");
      if (!(lo < hi)) fail(keyword, t[0], "the lower bound must be below the upper bound");
      data_.lo[axis] = lo;
      data_.hi[axis] = hi;
    } else if (keyword == "xy xz yz") {
      expect_values(3);
      tilt_xy_ = real(keyword, t[0], "the tilt factor xy");
      tilt_xz_ = real(keyword, t[1], "the tilt factor xz");
      tilt_yz_ = real(keyword, t[2], "the tilt factor yz");
    }
    // Every other header line (bonds, ellipsoids, extra ... per atom, ...) is skipped.
  }

  // `line_` holds a section keyword line. Reads the section up to the next keyword line;
  // returns true when it stopped at one (left in `line_`), false at the end of the file.
  bool parse_section() {
    const std::string_view name = trim(strip_comment(line_, comment_));
    const std::string_view hint = comment_;
    const int keyword_line = line_number_;
    if (!is_section_keyword(name)) {
      fail(std::string(name), name,
           "unknown section " + quoted(name) + " (expected Atoms, Velocities or another " +
               "section of the LAMMPS data format)");
    }
    enum class Kind { atoms, velocities, skipped };
    Kind kind = Kind::skipped;
    const std::string key(name);
    if (name == "Atoms") {
      kind = Kind::atoms;
      const std::string_view style = hint.substr(0, hint.find_first_of(" \t"));
      if (!style.empty() && style != "sphere") {
        fail(key, hint,
             "atom style " + quoted(style) + " is not supported, expected 'Atoms # sphere'");
      }
      if (atoms_seen_) fail(key, name, "a second Atoms section");
      atoms_seen_ = true;
      data_.atoms.reserve(static_cast<std::size_t>(data_.atom_count));
      id_index_.reserve(static_cast<std::size_t>(data_.atom_count));
    } else if (name == "Velocities") {
      kind = Kind::velocities;
      if (!atoms_seen_) fail(key, name, "the Velocities section must come after the Atoms section");
      if (velocities_seen_) fail(key, name, "a second Velocities section");
      velocities_seen_ = true;
      has_velocity_.assign(data_.atoms.size(), false);
    }

    std::int64_t lines = 0;
    bool at_section = false;
    while (next_line()) {
      const std::string_view content = trim(strip_comment(line_, comment_));
      if (content.empty()) continue;
      if (is_letter(content.front())) {
        at_section = true;
        break;
      }
      ++lines;
      if (kind == Kind::atoms) {
        if (lines > data_.atom_count) {
          fail(key, content, "more Atoms lines than the " + std::to_string(data_.atom_count) +
                                 " atoms declared in the header");
        }
        parse_atom(key, content);
      } else if (kind == Kind::velocities) {
        parse_velocity(key, content);
      }
    }

    if (kind == Kind::atoms && lines != data_.atom_count) {
      fail_at(keyword_line, key,
              "the Atoms section has " + std::to_string(lines) +
                  " lines, but the header declares " + std::to_string(data_.atom_count) +
                  " atoms");
    }
    if (kind == Kind::velocities) {
      const auto missing = std::find(has_velocity_.begin(), has_velocity_.end(), false);
      if (missing != has_velocity_.end()) {
        const auto& atom = data_.atoms[static_cast<std::size_t>(missing - has_velocity_.begin())];
        fail_at(keyword_line, key,
                "the Velocities section has " + std::to_string(lines) + " lines for " +
                    std::to_string(data_.atoms.size()) + " atoms; atom " +
                    std::to_string(atom.id) + " has no velocity");
      }
      data_.has_velocities = true;
    }
    return at_section;
  }

  void parse_atom(const std::string& key, std::string_view content) {
    const Tokens t = split(content);
    if (t.count != sphere_columns && t.count != sphere_columns_with_image) {
      fail(key, content,
           "expected 7 or 10 columns (id type diameter density x y z [ix iy iz]), found " +
               std::to_string(t.count));
    }
    LammpsAtom atom;
    atom.id = integer<std::int64_t>(key, t[0], "the atom id");
    if (atom.id <= 0) fail(key, t[0], "the atom id must be positive, found " + quoted(t[0]));
    atom.type = integer<int>(key, t[1], "the atom type");
    if (atom.type < 1 || atom.type > data_.atom_types) {
      fail(key, t[1], "the atom type must be between 1 and " + std::to_string(data_.atom_types) +
                          " (atom types in the header), found " + quoted(t[1]));
    }
    atom.diameter = real(key, t[2], "the diameter");
    if (atom.diameter < 0.0) fail(key, t[2], "the diameter must not be negative");
    atom.density = real(key, t[3], "the density");
    if (atom.density <= 0.0) fail(key, t[3], "the density must be positive");
    Vec3 x;
    x.x() = real(key, t[4], "x");
    x.y() = real(key, t[5], "y");
    x.z() = real(key, t[6], "z");
    if (t.count == sphere_columns_with_image) {
      atom.image[0] = integer<int>(key, t[7], "the image flag ix");
      atom.image[1] = integer<int>(key, t[8], "the image flag iy");
      atom.image[2] = integer<int>(key, t[9], "the image flag iz");
    }
    const double ix = static_cast<double>(atom.image[0]);
    const double iy = static_cast<double>(atom.image[1]);
    const double iz = static_cast<double>(atom.image[2]);
    atom.x.x() = x.x() + ix * box_length_.x() + iy * tilt_xy_ + iz * tilt_xz_;
    atom.x.y() = x.y() + iy * box_length_.y() + iz * tilt_yz_;
    atom.x.z() = x.z() + iz * box_length_.z();

    const auto [it, inserted] = id_index_.try_emplace(atom.id, data_.atoms.size());
    if (!inserted) {
      fail(key, t[0], "duplicate atom id " + std::to_string(atom.id) + " (first on line " +
                          std::to_string(atom_line_[it->second]) + ")");
    }
    atom_line_.push_back(line_number_);
    data_.atoms.push_back(atom);
  }

  void parse_velocity(const std::string& key, std::string_view content) {
    const Tokens t = split(content);
    if (t.count != velocity_columns) {
      fail(key, content, "expected 7 columns (id vx vy vz wx wy wz), found " +
                             std::to_string(t.count));
    }
    const auto id = integer<std::int64_t>(key, t[0], "the atom id");
    const auto it = id_index_.find(id);
    if (it == id_index_.end()) {
      fail(key, t[0], "velocity for atom id " + std::to_string(id) +
                          ", which is not in the Atoms section");
    }
    const std::size_t index = it->second;
    if (has_velocity_[index]) {
      fail(key, t[0], "a second velocity for atom id " + std::to_string(id));
    }
    LammpsAtom& atom = data_.atoms[index];
    atom.v = Vec3(real(key, t[1], "vx"), real(key, t[2], "vy"), real(key, t[3], "vz"));
    atom.w = Vec3(real(key, t[4], "wx"), real(key, t[5], "wy"), real(key, t[6], "wz"));
    has_velocity_[index] = true;
  }

  std::string path_;
  std::string text_;
  std::size_t pos_ = 0;
  std::string_view line_;
  std::string_view comment_;
  int line_number_ = 0;

  LammpsData data_;
  Vec3 box_length_ = Vec3::Zero();
  double tilt_xy_ = 0.0, tilt_xz_ = 0.0, tilt_yz_ = 0.0;
  bool atoms_seen_ = false;
  bool velocities_seen_ = false;
  std::unordered_map<std::int64_t, std::size_t> id_index_;
  std::vector<int> atom_line_;
  std::vector<bool> has_velocity_;
};

std::string read_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(path, "", 0, 0, "LAMMPS data file not found");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(path, "", 0, 0, "not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", 0, 0, "cannot open the LAMMPS data file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "", 0, 0, "cannot read the size of the file: " + ec.message());
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.gcount() != static_cast<std::streamsize>(text.size())) {
    throw InputError(path, "", 0, 0, "cannot read the LAMMPS data file");
  }
  return text;
}

}  // namespace

LammpsData read_lammps_data(const std::string& path) {
  Parser parser(path, read_file(path));
  return parser.run();
}

}  // namespace ballast::io
