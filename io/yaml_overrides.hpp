#pragma once
// `--set key.path=value` overrides applied to a parsed YAML tree before the typed parse, so a
// calibration loop can vary any scenario value without editing the file.
//
// Internal to io: it works on yaml-cpp nodes, and io links yaml-cpp privately.

#include <yaml-cpp/node/node.h>

#include <string>
#include <vector>

namespace ballast::io {

/// One override split into its parts: `walls.top.motion.velocity=[0,0,-0.01]`.
struct Override {
  std::string text;                     ///< as given, for messages
  std::vector<std::string> components;  ///< the dotted path, split
  std::string value;                    ///< YAML text of the new value
};

/// A node an override put into the tree, so a later error in it can name the override (its
/// line and column refer to the override text, not to the file).
struct OverrideOrigin {
  YAML::Node node;
  std::string text;
};

/// Splits `key.path=value`; throws InputError naming `file_name` and the override if malformed.
Override parse_override(const std::string& text, const std::string& file_name);

/// Applies the overrides in order. A list element is addressed by index or, for lists of
/// mappings, by the value of its `name` key. The last component may create a new key in an
/// existing mapping (the typed parse rejects keys the schema does not know). Throws InputError
/// naming the override and the first component that does not exist. Returns every node the
/// overrides inserted.
std::vector<OverrideOrigin> apply_overrides(YAML::Node& root,
                                            const std::vector<std::string>& overrides,
                                            const std::string& file_name);

}  // namespace ballast::io
