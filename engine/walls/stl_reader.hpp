#pragma once
// PLACEHOLDER until the walls branch lands.
#include "engine/core/types.hpp"
#include <array>
#include <string>
#include <vector>
namespace ballast {
inline std::vector<std::array<Vec3, 3>> read_stl(const std::string&, double = 1.0, const Vec3& = Vec3::Zero()) { throw 1; }
}
