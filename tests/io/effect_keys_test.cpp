// The effect catalogue (engine/effects/catalog.hpp) against the YAML schema: every override key
// template of every implemented effect, at both bounds and at its 'off' value, parses and lands
// in the spec; the effect keys' validation errors name the key.
#include "engine/bond/nonlinear_bond.hpp"
#include "engine/effects/catalog.hpp"
#include "engine/scenario/builder.hpp"
#include "io/input_error.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace ballast::io {
namespace {

const std::string base = R"(name: effects
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
materials:
  - {name: rock, density: 2600}
contacts:
  - {materials: [rock, rock], kn: 1e6, friction: 0.5}
bonds:
  - {materials: [rock, rock], kn: 1e9, tensile_strength: 1e6, cohesion: 1e6}
particles:
  - type: explicit
    material: rock
    spheres: [{position: [0.5, 0.5, 0.5], radius: 0.01}]
stages:
  - {name: run, steps: 1}
)";

// Entry 0 for the {contact} and {bond} placeholders.
std::string fill(const std::string& key) {
  for (const std::string placeholder : {"{contact}", "{bond}"}) {
    const auto at = key.find(placeholder);
    if (at != std::string::npos) return key.substr(0, at) + "0" + key.substr(at + placeholder.size());
  }
  return key;
}

// Whether the effect of `key` is on in the built law (contact effects or a bond effect).
bool effect_on(const System& sys, const std::string& key) {
  if (key.rfind("bonds.", 0) == 0) {
    const ParallelBondLaw& b = sys.laws.bond_laws.at(0);
    return b.psc_rate > 0.0 || b.damping_normal > 0.0 || b.damping_shear > 0.0 || NonlinearBondParams::of(b).on();
  }
  return sys.laws.contact_laws.at(0).effects.any();
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(EffectKeys, EveryImplementedCatalogueKeyParsesAtItsBoundsAndBuilds) {
  int checked = 0;
  for (const auto& effect : effects::implemented_effects()) {
    std::vector<std::string> on;
    for (const auto& sw : effect.switches) on.push_back(fill(sw.key) + "=" + sw.value);
    for (const auto& p : effect.parameters) {
      for (const double v : {p.lower, p.upper}) {
        // The switches, every other parameter at its upper bound, this one at v.
        std::vector<std::string> set = on;
        for (const auto& q : effect.parameters)
          if (q.key != p.key) set.push_back(fill(q.key) + "=" + number(q.upper));
        set.push_back(fill(p.key) + "=" + number(v));
        SCOPED_TRACE(effect.name + " " + set.back());
        spec::Scenario sc;
        ASSERT_NO_THROW(sc = parse_scenario(base, "effects.yaml", set));
        System sys;
        ASSERT_NO_THROW(build_system(sc, sys));
        // A bound that is the parameter's 'off' value (psc_rate 0, crack_density 0) switches it off.
        EXPECT_TRUE(effect_on(sys, p.key) || v == p.off);
        ++checked;
      }
    }
    if (!effect.switches.empty()) continue;
    // Unswitched effects: every parameter at its 'off' value is the base model.
    std::vector<std::string> off;
    for (const auto& p : effect.parameters) off.push_back(fill(p.key) + "=" + number(p.off));
    System sys;
    build_system(parse_scenario(base, "effects.yaml", off), sys);
    EXPECT_FALSE(effect_on(sys, effect.parameters.at(0).key)) << effect.name;
  }
  EXPECT_GE(checked, 16);
}

TEST(EffectKeys, ValuesReachTheLaw) {
  const spec::Scenario sc = parse_scenario(
      base, "effects.yaml",
      {"contacts.0.model=hertz_mindlin", "contacts.0.youngs_modulus=[7e10, rigid]", "contacts.0.poisson=0.3",
       "contacts.0.hertz_damping=restitution", "contacts.0.restitution=0.5", "contacts.0.rolling_friction=0.1",
       "contacts.0.twisting_friction=0.05", "contacts.0.adhesion=2", "contacts.0.fouling_index=0.5",
       "contacts.0.fouling_friction_loss=0.4"});
  System sys;
  build_system(sc, sys);
  const ContactEffects& fx = sys.laws.contact_laws[0].effects;
  // A rigid partner: E* = E / (1 - nu^2), G* = E / (2 (1 + nu)(2 - nu)).
  EXPECT_NEAR(fx.hertz.e_star, 7e10 / (1.0 - 0.09), 1.0);
  EXPECT_NEAR(fx.hertz.g_star, 7e10 / (2.0 * 1.3 * 1.7), 1.0);
  EXPECT_EQ(fx.hertz.damping, HertzDamping::restitution);
  EXPECT_DOUBLE_EQ(fx.rolling.mu_roll, 0.1);
  EXPECT_DOUBLE_EQ(fx.rolling.mu_twist, 0.05);
  EXPECT_DOUBLE_EQ(fx.fouling.adhesion, 2.0);
  EXPECT_DOUBLE_EQ(fx.friction(0.5), 0.5 * (1.0 - 0.4 * 0.5));
}

TEST(EffectKeys, NonlinearBondValuesReachTheLaw) {
  System plastic;
  build_system(parse_scenario(base, "effects.yaml", {"bonds.0.yield_stress=1e6", "bonds.0.hardening_ratio=0.25"}),
               plastic);
  const NonlinearBondParams p = NonlinearBondParams::of(plastic.laws.bond_laws.at(0));
  EXPECT_DOUBLE_EQ(p.yield_stress, 1e6);
  EXPECT_DOUBLE_EQ(p.hardening_ratio, 0.25);
  EXPECT_TRUE(p.plastic());
  EXPECT_FALSE(p.cracked());
  System cracked;
  build_system(parse_scenario(base, "effects.yaml", {"bonds.0.crack_density=0.4", "bonds.0.closure_strain=1e-3"}),
               cracked);
  const NonlinearBondParams c = NonlinearBondParams::of(cracked.laws.bond_laws.at(0));
  EXPECT_DOUBLE_EQ(c.crack_density, 0.4);
  EXPECT_DOUBLE_EQ(c.closure_strain, 1e-3);
  EXPECT_TRUE(c.cracked());
  EXPECT_FALSE(c.plastic());
}

TEST(EffectKeys, ErrorsNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"contacts.0.restitution=0.5", "restitution"},
      {"contacts.0.rolling_friction=-1", "rolling_friction"},
      {"contacts.0.fouling_index=2", "fouling_index"},
      {"bonds.0.hardening_ratio=1.5", "hardening_ratio"},
      {"bonds.0.crack_density=1", "crack_density"},
      {"bonds.0.closure_strain=-1e-3", "closure_strain"},
      {"bonds.0.yield_stress=-1", "yield_stress"},
  };
  for (const auto& [set, key] : cases) {
    try {
      parse_scenario(base, "effects.yaml", {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  try {
    parse_scenario(base, "effects.yaml", {"bonds.0.yield_stress=1e6", "bonds.0.crack_density=0.5"});
    ADD_FAILURE() << "an elasto-plastic, crack-closing bond accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("crack_density"), std::string::npos) << e.what();
  }
  try {
    parse_scenario(base, "effects.yaml", {"contacts.0.model=hertz_mindlin", "contacts.0.youngs_modulus=1e9",
                                          "contacts.0.poisson=0.6"});
    ADD_FAILURE() << "poisson 0.6 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poisson"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ballast::io
