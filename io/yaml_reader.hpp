#pragma once
// Small typed readers over yaml-cpp nodes that report every problem as an InputError with the
// file, the full key path, the line and column, and what was expected.
//
// Internal to io (yaml-cpp is a private dependency).

#include "engine/core/types.hpp"
#include "io/yaml_overrides.hpp"

#include <yaml-cpp/node/node.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ballast::io::yaml {

/// Bounds a number must lie in.
enum class Range {
  any,
  positive,       ///< > 0
  non_negative,   ///< >= 0
  fraction,       ///< [0, 1]
  fraction_open,  ///< [0, 1)
  open_fraction,  ///< (0, 1)
};

/// What every reader needs to report an error and resolve a path.
class Context {
 public:
  Context(std::string file, std::vector<OverrideOrigin> origins);

  /// Throws InputError at `at` (its mark, or the override that inserted it).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& path,
                         const std::string& problem) const;
  [[nodiscard]] const std::string& file() const { return file_; }
  /// A path relative to the scenario file's directory (absolute paths are kept).
  [[nodiscard]] std::string resolve_path(const std::string& path) const;

 private:
  std::string file_;
  std::vector<OverrideOrigin> origins_;
};

/// How a node reads in a message: 'text' for a scalar, "a list", "a mapping", "nothing".
std::string describe(const YAML::Node& node);
/// "; did you mean 'x'?" for the candidate closest to `word`, or "" when none is close.
std::string suggest(std::string_view word, const std::vector<std::string>& candidates);

double read_number(const Context& ctx, const YAML::Node& node, const std::string& path,
                   Range range, std::string_view unit);
std::int64_t read_integer(const Context& ctx, const YAML::Node& node, const std::string& path,
                          std::int64_t min);
bool read_bool(const Context& ctx, const YAML::Node& node, const std::string& path);
/// A non-empty string.
std::string read_string(const Context& ctx, const YAML::Node& node, const std::string& path);
Vec3 read_vec3(const Context& ctx, const YAML::Node& node, const std::string& path,
               std::string_view unit);
/// A nonzero vector, normalised.
Vec3 read_direction(const Context& ctx, const YAML::Node& node, const std::string& path);
/// Space-separated subset of `vx vy vz wx wy wz`, or `all`, `translation`, `rotation`, `none`.
std::uint8_t read_fixity(const Context& ctx, const YAML::Node& node, const std::string& path);
/// Index of the scalar in `names`; an error lists the choices.
std::size_t read_choice(const Context& ctx, const YAML::Node& node, const std::string& path,
                        const std::vector<std::string>& names);
/// Checks the node is a list of at least `min_size` elements and returns it.
const YAML::Node& require_list(const Context& ctx, const YAML::Node& node,
                               const std::string& path, std::size_t min_size);

/// A mapping being read: rejects duplicate, non-scalar and unknown keys, builds key paths.
class MapReader {
 public:
  /// One key/value pair of the mapping.
  struct Entry {
    std::string key;
    YAML::Node key_node, value;
  };

  MapReader(const Context& ctx, const YAML::Node& node, std::string path);

  /// Rejects any key not in `known` (suggesting the closest); `what` names the kind of mapping.
  void allow(const std::vector<std::string_view>& known, std::string_view what = {}) const;

  [[nodiscard]] bool has(std::string_view key) const { return find(key) != nullptr; }
  [[nodiscard]] const YAML::Node* find(std::string_view key) const;
  /// The value of a required key; a missing key is an error at the mapping.
  [[nodiscard]] const YAML::Node& at(std::string_view key) const;
  [[nodiscard]] std::string path(std::string_view key) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }
  [[nodiscard]] const Context& ctx() const { return ctx_; }
  /// Throws at `key`'s value if present, else at the mapping.
  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;

  double number(std::string_view key, Range range, std::string_view unit) const;
  double number_or(std::string_view key, Range range, std::string_view unit, double fallback) const;
  std::optional<double> opt_number(std::string_view key, Range range, std::string_view unit) const;
  std::int64_t integer(std::string_view key, std::int64_t min) const;
  std::int64_t integer_or(std::string_view key, std::int64_t min, std::int64_t fallback) const;
  std::optional<std::int64_t> opt_integer(std::string_view key, std::int64_t min) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, const std::string& fallback) const;
  Vec3 vec3(std::string_view key, std::string_view unit) const;
  Vec3 vec3_or(std::string_view key, std::string_view unit, const Vec3& fallback) const;
  Vec3 direction(std::string_view key) const;
  Vec3 direction_or(std::string_view key, const Vec3& fallback) const;
  std::uint8_t fixity_or(std::string_view key, std::uint8_t fallback) const;
  /// Index into `names` of the (required) key's value.
  std::size_t choice(std::string_view key, const std::vector<std::string>& names) const;

 private:
  const Context& ctx_;
  YAML::Node node_;
  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace ballast::io::yaml
