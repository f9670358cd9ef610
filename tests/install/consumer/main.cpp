// Drops two spheres onto each other with the installed engine and checks they bounce apart.
#include "engine/system/system.hpp"

#include <cstdio>

int main() {
  ballast::System sys;
  const auto rock = sys.laws.add_material("rock", 2500.0);
  ballast::LinearContactLaw law;
  law.kn = 1e5;
  law.ks = 1e5;
  sys.laws.set_contact(rock, rock, law);
  const double m = ballast::sphere_mass(2500.0, 0.01);
  sys.particles.add(1, ballast::Vec3(0, 0, 0), 0.01, m, rock);
  sys.particles.add(2, ballast::Vec3(0.0201, 0, 0), 0.01, m, rock);
  sys.particles.v[1] = ballast::Vec3(-0.1, 0, 0);
  sys.settings.skin = 1e-3;
  sys.settings.dt = 1e-6;
  sys.run(20000);
  const bool ok = sys.particles.v[1].x() > 0.0 && sys.particles.v[0].x() < 0.0;
  std::printf("consumer: v = %g %g -> %s\n", sys.particles.v[0].x(), sys.particles.v[1].x(), ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
