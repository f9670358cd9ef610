#pragma once
// Basic value types of the engine. SI units everywhere (m, kg, s, N, Pa, rad).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace ballast {

/// Three-component vector (position, velocity, force, ...).
using Vec3 = Eigen::Vector3d;
/// 3 x 3 matrix.
using Mat3 = Eigen::Matrix3d;
/// Unit quaternion for orientations.
using Quat = Eigen::Quaterniond;

/// Stable global identifier of a sphere; never reused, never changed by reordering or migration.
using ParticleId = std::int64_t;
/// Identifier of a body (cluster of bonded spheres); -1 means "no body".
using BodyId = std::int64_t;
/// Index into the material table.
using MaterialIndex = std::int32_t;

inline constexpr double pi = 3.14159265358979323846;

}  // namespace ballast
