// Named material sets in scenarios: seed 002 Tables 1 and 2 through `preset:`, keys next to a
// preset overriding it, the damping reading, and unknown presets listing the known ones.

#include "engine/scenario/material_library.hpp"
#include "io/input_error.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast::io {
namespace {

constexpr double degree = pi / 180.0;

std::string scenario(const std::string& contacts, const std::string& bonds, const std::string& top = "") {
  return "name: presets\n" + top +
         "domain: {lo: [0, 0, 0], hi: [1, 1, 1]}\n"
         "materials:\n"
         "  - {name: rock, preset: seed002.ballast}\n"
         "  - {name: cell, preset: seed002.hdpe}\n"
         "  - {name: steel, density: 0}\n"
         "contacts:\n" + contacts + "bonds:\n" + bonds +
         "stages:\n"
         "  - {name: s, steps: 1}\n";
}

// Table 1 and Table 2 of seed 002 (spec ballast-chamber.md sections 2, 3), written out here.
TEST(MaterialPresets, SeedTablesThroughTheSchema) {
  const std::string contacts =
      "  - {materials: [rock, rock], preset: seed002.ballast}\n"
      "  - {materials: [rock, cell], preset: seed002.geocell}\n";
  const std::string bonds =
      "  - {materials: [rock, rock], preset: seed002.ballast_bond}\n"
      "  - {materials: [cell, cell], preset: seed002.cell_wall_bond}\n"
      "  - {materials: [cell, steel], preset: seed002.junction_bond}\n";
  const spec::Scenario s = parse_scenario(scenario(contacts, bonds), "p.yaml");
  EXPECT_EQ(s.materials[0].density, 2500.0);
  EXPECT_EQ(s.materials[1].density, 950.0);
  const auto& c0 = s.contacts[0];
  EXPECT_EQ(*c0.emod, 1.2e9);
  EXPECT_EQ(c0.kratio, 1.0);
  EXPECT_EQ(c0.friction, 0.28);
  EXPECT_FALSE(c0.kn.has_value());
  const auto& c1 = s.contacts[1];
  EXPECT_EQ(*c1.emod, 1.5e6);
  EXPECT_EQ(c1.friction, 0.18);
  // Default reading: local damping 0.5, no dashpots.
  EXPECT_EQ(s.local_damping, 0.5);
  EXPECT_EQ(c0.damping_normal, 0.0);
  EXPECT_EQ(c0.damping_shear, 0.0);

  const auto& b0 = s.bonds[0];
  EXPECT_EQ(b0.gap, 2e-8);  // 2e-5 mm
  EXPECT_EQ(*b0.emod, 1.2e8);
  EXPECT_EQ(b0.tensile_strength, 1.7e7);
  EXPECT_EQ(b0.cohesion, 1.65e7);
  EXPECT_NEAR(b0.friction_angle, 55.0 * degree, 1e-15);
  EXPECT_TRUE(b0.same_body_only);
  const auto& b1 = s.bonds[1];
  EXPECT_EQ(b1.gap, 0.0);
  EXPECT_EQ(*b1.emod, 1.23e6);
  EXPECT_EQ(b1.tensile_strength, 8.7e6);
  EXPECT_EQ(b1.cohesion, 1.8e6);
  EXPECT_EQ(b1.friction_angle, 0.0);
  const auto& b2 = s.bonds[2];
  EXPECT_EQ(*b2.emod, 2.98e8);
  EXPECT_EQ(b2.tensile_strength, 8.0e6);
  EXPECT_EQ(b2.cohesion, 3.98e7);
  EXPECT_EQ(b2.friction_angle, 0.0);
}

TEST(MaterialPresets, KeysNextToAPresetOverrideIt) {
  const std::string contacts =
      "  - {materials: [rock, rock], preset: seed002.ballast, friction: 0.0}\n"
      "  - {materials: [rock, steel], preset: seed002.ballast, kn: 1e6, ks: 5e5}\n";
  const std::string bonds =
      "  - {materials: [rock, rock], preset: seed002.ballast_bond, tensile_strength: 2e7, friction_angle_deg: 30, "
      "same_body_only: false}\n";
  const spec::Scenario s = parse_scenario(scenario(contacts, bonds), "p.yaml");
  EXPECT_EQ(s.contacts[0].friction, 0.0);
  EXPECT_EQ(*s.contacts[0].emod, 1.2e9);
  // Direct stiffness replaces the preset's deformability.
  EXPECT_FALSE(s.contacts[1].emod.has_value());
  EXPECT_EQ(*s.contacts[1].kn, 1e6);
  EXPECT_EQ(*s.contacts[1].ks, 5e5);
  EXPECT_EQ(s.contacts[1].friction, 0.28);
  EXPECT_EQ(s.bonds[0].tensile_strength, 2e7);
  EXPECT_EQ(s.bonds[0].cohesion, 1.65e7);
  EXPECT_NEAR(s.bonds[0].friction_angle, 30.0 * degree, 1e-15);
  EXPECT_FALSE(s.bonds[0].same_body_only);
  // --set overrides reach a preset entry's keys too.
  const spec::Scenario o = parse_scenario(scenario(contacts, bonds), "p.yaml", {"bonds.0.emod=3e8"});
  EXPECT_EQ(*o.bonds[0].emod, 3e8);
}

TEST(MaterialPresets, DampingReadingLocalOrDashpot) {
  const std::string bonds = "  - {materials: [rock, rock], preset: seed002.ballast_bond}\n";
  const spec::Scenario d = parse_scenario(
      scenario("  - {materials: [rock, rock], preset: seed002.ballast, damping_reading: dashpot}\n", bonds), "p.yaml");
  EXPECT_EQ(d.contacts[0].damping_normal, 0.5);
  EXPECT_EQ(d.contacts[0].damping_shear, 0.5);
  EXPECT_EQ(d.local_damping, 0.0);
  // An explicit top-level local_damping wins over the preset's local reading.
  const spec::Scenario l = parse_scenario(
      scenario("  - {materials: [rock, rock], preset: seed002.ballast, damping_reading: local}\n", bonds,
               "local_damping: 0.7\n"),
      "p.yaml");
  EXPECT_EQ(l.local_damping, 0.7);
  EXPECT_EQ(l.contacts[0].damping_normal, 0.0);
}

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "p.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(MaterialPresets, UnknownPresetListsTheKnownOnes) {
  const std::string bonds = "  - {materials: [rock, rock], preset: seed002.ballast_bond}\n";
  const std::string msg =
      error_of(scenario("  - {materials: [rock, rock], preset: seed002.balast}\n", bonds));
  EXPECT_NE(msg.find("p.yaml:8:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("contacts[0].preset"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'seed002.ballast'"), std::string::npos) << msg;
  for (const auto& name : spec::contact_preset_names()) EXPECT_NE(msg.find(name), std::string::npos) << msg;
  const std::string bmsg = error_of(
      scenario("  - {materials: [rock, rock], preset: seed002.ballast}\n", "  - {materials: [rock, rock], preset: x}\n"));
  EXPECT_NE(bmsg.find("bonds[0].preset"), std::string::npos) << bmsg;
  for (const auto& name : spec::bond_preset_names()) EXPECT_NE(bmsg.find(name), std::string::npos) << bmsg;
  const std::string rmsg = error_of(
      scenario("  - {materials: [rock, rock], preset: seed002.ballast, damping_reading: viscous}\n", bonds));
  EXPECT_NE(rmsg.find("damping_reading"), std::string::npos) << rmsg;
  // damping_reading without a preset has nothing to read.
  const std::string nmsg =
      error_of(scenario("  - {materials: [rock, rock], emod: 1e9, friction: 0.3, damping_reading: local}\n", bonds));
  EXPECT_NE(nmsg.find("contacts[0].damping_reading"), std::string::npos) << nmsg;
  // A material preset is a material preset: bond names are not known there.
  std::string text = scenario("  - {materials: [rock, rock], preset: seed002.ballast}\n", bonds);
  text.replace(text.find("seed002.hdpe"), 12, "seed002.cell_wall_bond");
  const std::string mmsg = error_of(text);
  EXPECT_NE(mmsg.find("materials[1].preset"), std::string::npos) << mmsg;
  EXPECT_NE(mmsg.find("seed002.hdpe"), std::string::npos) << mmsg;
}

}  // namespace
}  // namespace ballast::io
