#include "engine/walls/wall.hpp"

#include <algorithm>
#include <cmath>

namespace ballast {

double WallDrive::target_at(double t) const {
  const double s = cyclic_frequency > 0.0
                       ? std::sin(2.0 * pi * cyclic_frequency * (t - start_time))
                       : 0.0;
  return target_force + cyclic_amplitude * s;
}

void Wall::update_velocity(double time, double dt) {
  switch (drive_.kind) {
    case WallDrive::Kind::fixed:
      velocity_.setZero();
      break;
    case WallDrive::Kind::velocity:
      velocity_ = drive_.velocity;
      break;
    case WallDrive::Kind::sinusoid: {
      const double arg = 2.0 * pi * drive_.frequency * (time - drive_.start_time) + drive_.phase;
      velocity_ = drive_.velocity + drive_.amplitude * std::sin(arg) * drive_.direction;
      break;
    }
    case WallDrive::Kind::servo: {
      // PFC servo: v = G (F_target - F_measured); the default gain moves the wall so that half of
      // the force error is removed per step given the stiffness of its contacts.
      const double error = drive_.target_at(time) - resisting_force();
      double gain = drive_.gain;
      if (gain <= 0.0) gain = contact_stiffness > 0.0 ? 0.5 / (contact_stiffness * dt) : 0.0;
      double speed = gain * error;
      if (gain <= 0.0) speed = drive_.max_speed;  // no contacts yet: approach at the speed limit
      if (drive_.max_speed > 0.0) speed = std::clamp(speed, -drive_.max_speed, drive_.max_speed);
      velocity_ = speed * drive_.direction;
      break;
    }
    case WallDrive::Kind::cycle_servo:
      velocity_ = cycle_servo_speed(drive_, cycle_servo_, time, dt, displacement_.dot(drive_.direction),
                                    resisting_force()) *
                  drive_.direction;
      break;
  }
}

void Wall::advance(double dt) {
  const Vec3 step = velocity_ * dt;
  if (step.squaredNorm() == 0.0) return;
  geometry_.translate(step);
  displacement_ += step;
}

}  // namespace ballast
