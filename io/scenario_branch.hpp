#pragma once
// Whether a snapshot written under one scenario may be continued under another (`ballast run
// --restart SNAP --branch`): what has happened up to the snapshot must be the same, so every
// top-level key but `name`, `output`, `measure` and `stages`, and the stages up to and including
// the one the snapshot is in, must read the same after their overrides. Later stages may differ:
// a time-scaling study or a cyclic test starts from one prepared packing, as after PFC's
// `model restore`.

#include <cstddef>
#include <string>
#include <vector>

namespace ballast::io {

/// A scenario as written into a snapshot: its text and overrides.
struct ScenarioText {
  std::string text;
  std::vector<std::string> overrides;
  std::string file_name;  ///< for messages
};

/// Empty if `from` and `to` agree on everything but stages after `through_stage` and the keys
/// named above; otherwise what differs first ("contacts", "stages[3] 'seat'", "stage count").
/// Throws InputError if either text does not parse.
std::string branch_difference(const ScenarioText& from, const ScenarioText& to, std::size_t through_stage);

}  // namespace ballast::io
