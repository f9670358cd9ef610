#pragma once
// What a restart puts back into a System: everything a snapshot holds that the scenario does not
// (see io/snapshot.hpp for the files; System::restore applies it).

#include "engine/bond/bond_store.hpp"
#include "engine/contact/contact_history.hpp"
#include "engine/core/particles.hpp"
#include "engine/system/system.hpp"
#include "engine/walls/wall.hpp"

#include <string>
#include <vector>

namespace ballast {

/// Motion state of one wall at a snapshot.
struct RestoredWall {
  std::string name;
  Vec3 offset = Vec3::Zero();  ///< geometry placement (exact, not initial + displacement)
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  Vec3 displacement = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 force = Vec3::Zero();
  double contact_stiffness = 0.0;
  WallDrive drive;
  CycleServoState cycle_servo;  ///< a cycle servo's path and fit (default for other drives)
  bool enabled = true;
};

/// The dynamic state of one rank at a snapshot step.
struct RestoredState {
  Particles particles;  ///< owned spheres, in the order they were written
  BondStore bonds;      ///< with this rank's break log
  ContactHistory pair_history{3};
  ContactHistory wall_history{3};
  std::vector<RestoredWall> walls;
  std::int64_t step = 0;
  double time = 0.0;
  double dt = 0.0;
  EnergyLedger energy;
  std::int64_t rebuilds = 0;  ///< rebuild count after the snapshot step's (forced) rebuild
};

}  // namespace ballast
