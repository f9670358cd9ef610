#include "io/scenario_branch.hpp"

#include "io/input_error.hpp"
#include "io/yaml_overrides.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <set>

namespace ballast::io {
namespace {

/// One text for a YAML tree whatever its layout: flow or block style and key order do not count.
std::string canonical(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: {
      std::string s = "[";
      for (const auto& item : n) s += canonical(item) + ",";
      return s + "]";
    }
    case YAML::NodeType::Map: {
      std::map<std::string, std::string> items;
      for (const auto& kv : n) items[kv.first.Scalar()] = canonical(kv.second);
      std::string s = "{";
      for (const auto& [k, v] : items) s += k + ":" + v + ",";
      return s + "}";
    }
    default: return "~";
  }
}

YAML::Node tree(const ScenarioText& t) {
  YAML::Node root;
  try {
    root = YAML::Load(t.text);
  } catch (const YAML::Exception& e) {
    throw InputError(t.file_name, "", e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                     e.msg);
  }
  apply_overrides(root, t.overrides, t.file_name);
  return root;
}

}  // namespace

std::string branch_difference(const ScenarioText& from, const ScenarioText& to, std::size_t through_stage) {
  const YAML::Node a = tree(from);
  const YAML::Node b = tree(to);
  // The decomposition changes how the work is shared, not the model (results differ in roundoff).
  static const std::set<std::string> free_keys = {"name", "output", "measure", "stages", "decomposition"};
  std::set<std::string> keys;
  for (const YAML::Node* root : {&a, &b})
    if (root->IsMap())
      for (const auto& kv : *root) keys.insert(kv.first.Scalar());
  for (const std::string& key : keys) {
    if (free_keys.count(key) != 0) continue;
    if (canonical(a[key]) != canonical(b[key])) return "'" + key + "'";
  }
  const YAML::Node sa = a["stages"], sb = b["stages"];
  const std::size_t na = sa.IsSequence() ? sa.size() : 0, nb = sb.IsSequence() ? sb.size() : 0;
  if (through_stage >= na || through_stage >= nb)
    return "the stage count (the snapshot is in stage " + std::to_string(through_stage + 1) + ", and the scenarios have " +
           std::to_string(na) + " and " + std::to_string(nb) + ")";
  for (std::size_t k = 0; k <= through_stage; ++k) {
    if (canonical(sa[k]) == canonical(sb[k])) continue;
    const YAML::Node name = sb[k]["name"];
    return "'stages[" + std::to_string(k) + "]'" + (name.IsScalar() ? " ('" + name.Scalar() + "')" : std::string());
  }
  return {};
}

}  // namespace ballast::io
