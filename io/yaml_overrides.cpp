#include "io/yaml_overrides.hpp"

#include "io/input_error.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstddef>
#include <optional>

namespace ballast::io {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::optional<std::size_t> parse_index(const std::string& s) {
  std::size_t index = 0;
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, index);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return index;
}

// Looks a key up by iterating, because subscripting a non-map node can throw or insert.
std::optional<YAML::Node> find_key(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return std::nullopt;
  for (const auto& entry : map) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) return entry.second;
  }
  return std::nullopt;
}

std::optional<std::size_t> find_element(const YAML::Node& list, const std::string& component) {
  if (const auto index = parse_index(component)) {
    if (*index < list.size()) return index;
    return std::nullopt;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto name = find_key(list[i], "name");
    if (name && name->IsScalar() && name->Scalar() == component) return i;
  }
  return std::nullopt;
}

// Records the inserted node and everything under it; the depth limit guards against alias cycles.
void collect(const YAML::Node& node, const std::string& text, std::vector<OverrideOrigin>& out,
             int depth) {
  if (depth > 64 || !node.IsDefined()) return;
  out.push_back({node, text});
  if (node.IsMap()) {
    for (const auto& entry : node) {
      collect(entry.first, text, out, depth + 1);
      collect(entry.second, text, out, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (const auto& element : node) collect(element, text, out, depth + 1);
  }
}

std::string join(const std::vector<std::string>& parts, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += (i ? "." : "") + parts[i];
  return out.empty() ? std::string("<top level>") : out;
}

void apply_one(YAML::Node& root, const Override& ov, const YAML::Node& value,
               const std::string& file_name, std::vector<OverrideOrigin>& origins) {
  const std::string dotted = join(ov.components, ov.components.size());
  auto fail = [&](const std::string& problem) {
    throw InputError(file_name, dotted, 0, 0, "override '" + ov.text + "': " + problem);
  };
  YAML::Node current;
  current.reset(root);  // reset rebinds; operator= would overwrite the tree
  for (std::size_t i = 0; i < ov.components.size(); ++i) {
    const std::string& comp = ov.components[i];
    const bool last = i + 1 == ov.components.size();
    const std::string parent = join(ov.components, i);
    if (current.IsMap()) {
      const auto child = find_key(current, comp);
      if (last) {
        current[comp] = value;
        if (!child) {
          for (const auto& entry : current) {
            if (entry.first.IsScalar() && entry.first.Scalar() == comp)
              origins.push_back({entry.first, ov.text});
          }
        }
      } else if (child) {
        current.reset(*child);
      } else {
        fail("no key '" + comp + "' in '" + parent + "'");
      }
    } else if (current.IsSequence()) {
      const auto index = find_element(current, comp);
      if (!index) {
        fail("no element '" + comp + "' in list '" + parent + "' of " +
                    std::to_string(current.size()) +
                    " (give an index from 0 or the name of an element)");
      }
      if (last) {
        current[*index] = value;
      } else {
        YAML::Node element = current[*index];
        current.reset(element);
      }
    } else {
      fail("'" + parent + "' is not a mapping or a list, so it has no '" + comp + "'");
    }
  }
  collect(value, ov.text, origins, 0);
}

}  // namespace

Override parse_override(const std::string& text, const std::string& file_name) {
  const auto eq = text.find('=');
  const std::string path = eq == std::string::npos ? trim(text) : trim(text.substr(0, eq));
  auto fail = [&](const std::string& problem) {
    throw InputError(file_name, path, 0, 0, "override '" + text + "': " + problem);
  };
  if (eq == std::string::npos) fail("expected key.path=value");
  if (path.empty()) fail("the key path before '=' is empty");
  Override ov;
  ov.text = text;
  ov.value = text.substr(eq + 1);
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    std::string comp = trim(path.substr(start, dot == std::string::npos ? dot : dot - start));
    if (comp.empty()) fail("empty component in key path '" + path + "'");
    ov.components.push_back(std::move(comp));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return ov;
}

std::vector<OverrideOrigin> apply_overrides(YAML::Node& root,
                                            const std::vector<std::string>& overrides,
                                            const std::string& file_name) {
  std::vector<OverrideOrigin> origins;
  for (const auto& text : overrides) {
    const Override ov = parse_override(text, file_name);
    YAML::Node value;
    try {
      value = YAML::Load(ov.value);
    } catch (const YAML::Exception& e) {
      throw InputError(file_name, join(ov.components, ov.components.size()), 0, 0,
                       "override '" + text + "': the value is not valid YAML: " + e.msg);
    }
    apply_one(root, ov, value, file_name, origins);
  }
  return origins;
}

}  // namespace ballast::io
