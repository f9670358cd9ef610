#pragma once
// A rigid wall: geometry, material, prescribed or servo-controlled motion, and the contact force
// the spheres exert on it (reduced over ranks, so every rank moves it the same way).

#include "engine/walls/cycle_servo.hpp"
#include "engine/walls/geometry.hpp"

#include <string>

namespace ballast {

/// How a wall's velocity is chosen each step.
struct WallDrive {
  enum class Kind { fixed, velocity, sinusoid, servo, cycle_servo };
  Kind kind = Kind::fixed;
  Vec3 velocity = Vec3::Zero();   ///< constant part, m/s
  Vec3 direction = Vec3::UnitZ();  ///< sinusoid and servo axis (unit)
  double amplitude = 0.0;          ///< sinusoid velocity amplitude, m/s
  double frequency = 0.0;          ///< Hz
  double phase = 0.0;              ///< rad
  double start_time = 0.0;         ///< time origin of sinusoids and cyclic targets, s
  // Servo: push along `direction` until the spheres push back with the target force.
  double target_force = 0.0;       ///< N (mean of the cyclic target)
  double cyclic_amplitude = 0.0;   ///< N
  double cyclic_frequency = 0.0;   ///< Hz
  double gain = 0.0;               ///< m/(N s); 0 = 0.5 / (k_contacts dt), PFC's servo form
  double max_speed = 0.0;          ///< m/s; 0 = unlimited
  // Cycle servo (cycle_servo.hpp): force target_force + cyclic_amplitude sin(2 pi f t) reached
  // by a sinusoidal travel corrected once per cycle; this is the first cycle's travel amplitude.
  double travel_amplitude = 0.0;   ///< m

  /// Target force of a servo at time t, N.
  [[nodiscard]] double target_at(double t) const;
};

/// A wall in the running system.
class Wall {
 public:
  Wall(std::string name, std::int32_t material, WallGeometry geometry, double area)
      : name_(std::move(name)), material_(material), geometry_(std::move(geometry)), area_(area) {}

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] std::int32_t material() const { return material_; }
  [[nodiscard]] const WallGeometry& geometry() const { return geometry_; }
  [[nodiscard]] double area() const { return area_; }
  [[nodiscard]] const Vec3& velocity() const { return velocity_; }
  [[nodiscard]] const Vec3& displacement() const { return displacement_; }
  [[nodiscard]] const WallDrive& drive() const { return drive_; }
  /// A new drive starts afresh (a cycle servo from its first cycle).
  void set_drive(const WallDrive& d) {
    drive_ = d;
    cycle_servo_ = CycleServoState{};
  }
  [[nodiscard]] const CycleServoState& cycle_servo() const { return cycle_servo_; }
  /// A restart puts back the cycle servo's state after set_drive().
  void restore_cycle_servo(const CycleServoState& s) { cycle_servo_ = s; }
  /// A disabled wall is skipped by the contact search (PFC's `wall delete`, undone by enabling it
  /// again); it still moves with its drive. Changing the flag needs a neighbour rebuild.
  [[nodiscard]] bool enabled() const { return enabled_; }
  void set_enabled(bool on) { enabled_ = on; }

  /// Force the spheres exert on the wall this step (after reduction), N.
  Vec3 force = Vec3::Zero();
  /// Sum of normal stiffnesses of the wall's contacts (after reduction), N/m, for the servo gain.
  double contact_stiffness = 0.0;

  /// Force along the drive direction with which the spheres resist the wall, N.
  [[nodiscard]] double resisting_force() const { return -force.dot(drive_.direction); }
  /// Unit vector from the wall into the spheres it loads (a plane's normal; otherwise set by the
  /// builder from the wall's motion). Stress reports use it.
  void set_axis(const Vec3& axis) { axis_ = axis.normalized(); }
  [[nodiscard]] const Vec3& axis() const { return axis_; }
  /// Compressive normal stress the spheres put on the wall along its axis, Pa (0 without area).
  [[nodiscard]] double stress() const { return area_ > 0.0 ? -force.dot(axis_) / area_ : 0.0; }

  /// Chooses the velocity for the coming step from the drive (uses `force` of the last step).
  void update_velocity(double time, double dt);
  /// Moves the wall by velocity * dt.
  void advance(double dt);
  /// Distance moved since the last neighbour rebuild, m.
  [[nodiscard]] double moved_since_rebuild() const { return (displacement_ - at_rebuild_).norm(); }
  void mark_rebuild() { at_rebuild_ = displacement_; }
  /// Puts the wall back where a snapshot found it (restart): placement, displacement, velocity.
  void restore_motion(const Vec3& offset, const Vec3& lo, const Vec3& hi, const Vec3& displacement,
                      const Vec3& velocity) {
    geometry_.restore_placement(offset, lo, hi);
    displacement_ = displacement;
    velocity_ = velocity;
  }

 private:
  std::string name_;
  std::int32_t material_;
  WallGeometry geometry_;
  double area_;
  WallDrive drive_;
  CycleServoState cycle_servo_;
  bool enabled_ = true;
  Vec3 axis_ = Vec3::UnitZ();
  Vec3 velocity_ = Vec3::Zero();
  Vec3 displacement_ = Vec3::Zero();
  Vec3 at_rebuild_ = Vec3::Zero();
};

}  // namespace ballast
