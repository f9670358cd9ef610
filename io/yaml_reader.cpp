#include "io/yaml_reader.hpp"

#include "io/input_error.hpp"
#include "engine/core/particles.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace ballast::io::yaml {
namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string range_words(Range range) {
  switch (range) {
    case Range::any: return "a number";
    case Range::positive: return "a positive number";
    case Range::non_negative: return "a non-negative number";
    case Range::fraction: return "a number in [0, 1]";
    case Range::fraction_open: return "a number in [0, 1)";
    case Range::open_fraction: return "a number in (0, 1)";
  }
  return "a number";
}

bool in_range(double x, Range range) {
  switch (range) {
    case Range::any: return true;
    case Range::positive: return x > 0.0;
    case Range::non_negative: return x >= 0.0;
    case Range::fraction: return x >= 0.0 && x <= 1.0;
    case Range::fraction_open: return x >= 0.0 && x < 1.0;
    case Range::open_fraction: return x > 0.0 && x < 1.0;
  }
  return false;
}

// A finite double from the whole scalar; YAML's leading '+' is allowed.
std::optional<double> to_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double x = 0.0;
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, x);
  if (s.empty() || ec != std::errc() || ptr != end || !std::isfinite(x)) return std::nullopt;
  return x;
}

// Integers may be written as 200000 or 2e5, but must be whole.
std::optional<std::int64_t> to_integer(std::string_view s) {
  std::string_view digits = s;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  std::int64_t n = 0;
  const auto* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, n);
  if (!digits.empty() && ec == std::errc() && ptr == end) return n;
  const auto x = to_double(s);
  if (!x || std::floor(*x) != *x || std::fabs(*x) > 9.0e18) return std::nullopt;
  return static_cast<std::int64_t>(*x);
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

std::string with_unit(std::string words, std::string_view unit) {
  if (!unit.empty()) words += " in " + std::string(unit);
  return words;
}

}  // namespace

Context::Context(std::string file, std::vector<OverrideOrigin> origins)
    : file_(std::move(file)), origins_(std::move(origins)) {}

void Context::fail(const YAML::Node& at, const std::string& path,
                   const std::string& problem) const {
  if (at.IsDefined()) {
    for (const auto& origin : origins_) {
      if (origin.node.IsDefined() && at.is(origin.node))
        throw InputError(file_, path, 0, 0, problem + " (value set by override '" + origin.text + "')");
    }
    const YAML::Mark mark = at.Mark();
    if (!mark.is_null()) throw InputError(file_, path, mark.line + 1, mark.column + 1, problem);
  }
  throw InputError(file_, path, 0, 0, problem);
}

std::string Context::resolve_path(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  const std::filesystem::path dir = std::filesystem::path(file_).parent_path();
  return (dir / p).lexically_normal().string();
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  std::string s = node.Scalar();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return "'" + s + "'";
}

std::string suggest(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = 0;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (!best || d < best_distance) {
      best = &c;
      best_distance = d;
    }
  }
  // Close means a typo, not a different word: at most a third of the letters changed.
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (!best || best_distance > limit) return {};
  return "; did you mean '" + *best + "'?";
}

double read_number(const Context& ctx, const YAML::Node& node, const std::string& path,
                   Range range, std::string_view unit) {
  const auto x = node.IsScalar() ? to_double(node.Scalar()) : std::nullopt;
  if (!x || !in_range(*x, range))
    ctx.fail(node, path, "expected " + with_unit(range_words(range), unit) + ", got " +
                             describe(node));
  return *x;
}

std::int64_t read_integer(const Context& ctx, const YAML::Node& node, const std::string& path,
                          std::int64_t min) {
  const auto n = node.IsScalar() ? to_integer(node.Scalar()) : std::nullopt;
  if (!n || *n < min)
    ctx.fail(node, path, "expected an integer >= " + std::to_string(min) + ", got " +
                             describe(node));
  return *n;
}

bool read_bool(const Context& ctx, const YAML::Node& node, const std::string& path) {
  static const std::vector<std::string> yes{"true", "True", "TRUE", "yes", "Yes", "on"};
  static const std::vector<std::string> no{"false", "False", "FALSE", "no", "No", "off"};
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (std::find(yes.begin(), yes.end(), s) != yes.end()) return true;
    if (std::find(no.begin(), no.end(), s) != no.end()) return false;
  }
  ctx.fail(node, path, "expected true or false, got " + describe(node));
}

std::string read_string(const Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar() || node.Scalar().empty())
    ctx.fail(node, path, "expected a non-empty string, got " + describe(node));
  return node.Scalar();
}

Vec3 read_vec3(const Context& ctx, const YAML::Node& node, const std::string& path,
               std::string_view unit) {
  if (!node.IsSequence() || node.size() != 3)
    ctx.fail(node, path, "expected a list of 3 numbers" + with_unit("", unit) + ", got " +
                             (node.IsSequence() ? "a list of " + std::to_string(node.size())
                                                : describe(node)));
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) {
    v[static_cast<Eigen::Index>(i)] =
        read_number(ctx, node[i], path + "[" + std::to_string(i) + "]", Range::any, unit);
  }
  return v;
}

Vec3 read_direction(const Context& ctx, const YAML::Node& node, const std::string& path) {
  const Vec3 v = read_vec3(ctx, node, path, "");
  const double length = v.norm();
  // Anything below this is a typo (or an underflow), not a direction.
  if (!(length > 1e-300) || !std::isfinite(length))
    ctx.fail(node, path, "expected a nonzero direction vector, got a zero vector");
  return v / length;
}

std::uint8_t read_fixity(const Context& ctx, const YAML::Node& node, const std::string& path) {
  static const std::vector<std::string> names{"vx", "vy", "vz", "wx", "wy", "wz", "all",
                                              "translation", "rotation", "none"};
  static const std::uint8_t bits[] = {fix_vx, fix_vy, fix_vz, fix_wx, fix_wy,
                                      fix_wz, fix_all, fix_translation, fix_rotation, fix_none};
  const std::string text = node.IsScalar() ? node.Scalar() : std::string();
  std::istringstream words(text);
  std::string word;
  std::uint8_t fixity = 0;
  bool any = false;
  while (words >> word) {
    const auto it = std::find(names.begin(), names.end(), word);
    if (it == names.end())
      ctx.fail(node, path, "unknown fixity '" + word + "'" + suggest(word, names) +
                               " (expected a space-separated subset of " + join_names(names) + ")");
    fixity = static_cast<std::uint8_t>(fixity | bits[it - names.begin()]);
    any = true;
  }
  if (!any)
    ctx.fail(node, path, "expected a fixity string such as \"vx vy vz\" or \"none\", got " +
                             describe(node));
  return fixity;
}

std::size_t read_choice(const Context& ctx, const YAML::Node& node, const std::string& path,
                        const std::vector<std::string>& names) {
  if (node.IsScalar()) {
    const auto it = std::find(names.begin(), names.end(), node.Scalar());
    if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
  }
  const std::string hint = node.IsScalar() ? suggest(node.Scalar(), names) : std::string();
  ctx.fail(node, path, "expected one of " + join_names(names) + ", got " + describe(node) + hint);
}

const YAML::Node& require_list(const Context& ctx, const YAML::Node& node,
                               const std::string& path, std::size_t min_size) {
  if (!node.IsSequence())
    ctx.fail(node, path, "expected a list, got " + describe(node));
  if (node.size() < min_size)
    ctx.fail(node, path, "expected a list of at least " + std::to_string(min_size) +
                             " elements, got " + std::to_string(node.size()));
  return node;
}

MapReader::MapReader(const Context& ctx, const YAML::Node& node, std::string map_path)
    : ctx_(ctx), node_(node), path_(std::move(map_path)) {
  if (!node.IsMap())
    ctx.fail(node, path_.empty() ? "<top level>" : path_,
             "expected a mapping (key: value), got " + describe(node));
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      ctx.fail(kv.first, path_, "keys must be plain names, got " + describe(kv.first));
    const std::string key = kv.first.Scalar();
    if (has(key)) ctx.fail(kv.first, path(key), "duplicate key '" + key + "'");
    entries_.push_back({key, kv.first, kv.second});
  }
}

void MapReader::allow(const std::vector<std::string_view>& known, std::string_view what) const {
  for (const auto& entry : entries_) {
    if (std::find(known.begin(), known.end(), entry.key) != known.end()) continue;
    const std::vector<std::string> names(known.begin(), known.end());
    const std::string where = what.empty() ? std::string() : " for " + std::string(what);
    ctx_.fail(entry.key_node, path(entry.key),
              "unknown key '" + entry.key + "'" + where + suggest(entry.key, names) +
                  " (known keys: " + join_names(names) + ")");
  }
}

const YAML::Node* MapReader::find(std::string_view key) const {
  for (const auto& entry : entries_) {
    if (entry.key == key) return &entry.value;
  }
  return nullptr;
}

const YAML::Node& MapReader::at(std::string_view key) const {
  const YAML::Node* value = find(key);
  if (!value)
    ctx_.fail(node_, path(key), "missing required key '" + std::string(key) + "'" +
                                    (path_.empty() ? std::string() : " in '" + path_ + "'"));
  return *value;
}

std::string MapReader::path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void MapReader::fail(std::string_view key, const std::string& problem) const {
  const YAML::Node* value = key.empty() ? nullptr : find(key);
  ctx_.fail(value ? *value : node_, key.empty() ? path_ : path(key), problem);
}

double MapReader::number(std::string_view key, Range range, std::string_view unit) const {
  return read_number(ctx_, at(key), path(key), range, unit);
}
double MapReader::number_or(std::string_view key, Range range, std::string_view unit,
                            double fallback) const {
  return has(key) ? number(key, range, unit) : fallback;
}
std::optional<double> MapReader::opt_number(std::string_view key, Range range,
                                            std::string_view unit) const {
  if (!has(key)) return std::nullopt;
  return number(key, range, unit);
}
std::int64_t MapReader::integer(std::string_view key, std::int64_t min) const {
  return read_integer(ctx_, at(key), path(key), min);
}
std::int64_t MapReader::integer_or(std::string_view key, std::int64_t min,
                                   std::int64_t fallback) const {
  return has(key) ? integer(key, min) : fallback;
}
std::optional<std::int64_t> MapReader::opt_integer(std::string_view key, std::int64_t min) const {
  if (!has(key)) return std::nullopt;
  return integer(key, min);
}
bool MapReader::boolean_or(std::string_view key, bool fallback) const {
  return has(key) ? read_bool(ctx_, at(key), path(key)) : fallback;
}
std::string MapReader::string(std::string_view key) const {
  return read_string(ctx_, at(key), path(key));
}
std::string MapReader::string_or(std::string_view key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}
Vec3 MapReader::vec3(std::string_view key, std::string_view unit) const {
  return read_vec3(ctx_, at(key), path(key), unit);
}
Vec3 MapReader::vec3_or(std::string_view key, std::string_view unit, const Vec3& fallback) const {
  return has(key) ? vec3(key, unit) : fallback;
}
Vec3 MapReader::direction(std::string_view key) const {
  return read_direction(ctx_, at(key), path(key));
}
Vec3 MapReader::direction_or(std::string_view key, const Vec3& fallback) const {
  return has(key) ? direction(key) : fallback;
}
std::uint8_t MapReader::fixity_or(std::string_view key, std::uint8_t fallback) const {
  return has(key) ? read_fixity(ctx_, at(key), path(key)) : fallback;
}
std::size_t MapReader::choice(std::string_view key, const std::vector<std::string>& names) const {
  return read_choice(ctx_, at(key), path(key), names);
}

}  // namespace ballast::io::yaml
