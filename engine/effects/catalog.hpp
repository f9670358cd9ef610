#pragma once
// The library of physical effects the base model (PFC linear contact + linear parallel bond)
// lacks, as `ballast loop` reads it: for each effect a name, a description with its source, the
// scenario override keys that switch it on with their bounds and 'off' value, and the residual
// signature it would explain (in words and as tags). No YAML here: the keys are templates the
// loop fills in and passes as `--set` overrides (scenarios/README.md).

#include <string>
#include <vector>

namespace ballast::effects {

/// One parameter of an effect, as a scenario override key template.
struct EffectParameter {
  /// e.g. "contacts.{contact}.rolling_friction"; {contact} is the index of an entry of
  /// `contacts:` (the loop picks the pairs), {bond} likewise of `bonds:`.
  std::string key;
  double lower = 0.0;      ///< bound for calibration
  double upper = 0.0;      ///< bound for calibration
  double off = 0.0;        ///< the value at which the effect is absent
  std::string unit;        ///< SI unit, "" if dimensionless
  bool log_scale = false;  ///< search on a logarithmic scale (spans decades)
  std::string meaning;
};

/// A key that must be set (to a fixed value, not calibrated) to switch the effect on.
struct EffectSwitch {
  std::string key;
  std::string value;  ///< YAML
};

/// One effect of the library.
struct Effect {
  std::string name;         ///< e.g. "rolling_resistance"
  std::string description;  ///< one paragraph, with the citation
  std::vector<EffectSwitch> switches;
  std::vector<EffectParameter> parameters;
  std::string signature;          ///< the residual it explains, in words
  std::vector<std::string> tags;  ///< the same as tags (see signature_tags())
  bool implemented = true;        ///< false: documented, not yet in the engine
};

/// Every effect, implemented or not (implemented first, in the order of engine/effects/README.md).
const std::vector<Effect>& catalog();
/// The implemented effects only.
std::vector<Effect> implemented_effects();
/// The effect named `name`, or nullptr.
const Effect* find_effect(const std::string& name);
/// The vocabulary of signature tags, each with its meaning (the loop's residual tests map to
/// these: a trend against strain, cycles, rate, a condition, a shape change at a point).
const std::vector<std::pair<std::string, std::string>>& signature_tags();

}  // namespace ballast::effects
