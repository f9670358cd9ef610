// Deterministic mutation fuzzing of the scenario reader: every mutated text either parses into a
// valid scenario or throws an InputError that names the file; nothing else may escape.

#include "io/scenario_yaml.hpp"

#include "io/input_error.hpp"
#include "tests/io/scenario_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <sstream>

namespace ballast::io {
namespace {

const std::string file_name = "fuzz/chute.yaml";

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

/// Applies one random edit to the text.
class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(std::string text) {
    switch (pick(7)) {
      case 0: return edit_lines(text, 0);
      case 1: return edit_lines(text, 1);
      case 2: return edit_lines(text, 2);
      case 3: return flip_char(text);
      case 4: return change_number(text);
      case 5: return text.substr(0, pick(text.size() + 1));  // truncate
      default: return change_number(change_number(text));
    }
  }

 private:
  std::size_t pick(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }

  // 0: delete a line, 1: duplicate a line, 2: swap two lines.
  std::string edit_lines(const std::string& text, int op) {
    auto lines = split_lines(text);
    if (lines.empty()) return text;
    const std::size_t i = pick(lines.size());
    if (op == 0) {
      lines.erase(lines.begin() + static_cast<long>(i));
    } else if (op == 1) {
      lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
    } else {
      std::swap(lines[i], lines[pick(lines.size())]);
    }
    return join_lines(lines);
  }

  std::string flip_char(std::string text) {
    static const std::string alphabet = "{}[]:,-#&*!|>'\"% \t\nabz019.e+?@`\\";
    if (text.empty()) return text;
    text[pick(text.size())] = alphabet[pick(alphabet.size())];
    return text;
  }

  // Replaces one numeric token with an extreme or a non-number.
  std::string change_number(std::string text) {
    static const std::vector<std::string> values{
        "1e308", "-1e308", "1e999", "-1", "-0", "0", "nan", ".nan", ".inf", "-.inf", "abc", "",
        "[1, 2]", "{a: 1}", "9223372036854775808", "-9e18", "1e-320", "0x10", "~", "true", "1.5"};
    std::vector<std::size_t> starts;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const bool digit = std::isdigit(static_cast<unsigned char>(text[i])) != 0;
      if (digit && (i == 0 || !std::isalnum(static_cast<unsigned char>(text[i - 1])))) starts.push_back(i);
    }
    if (starts.empty()) return text;
    const std::size_t start = starts[pick(starts.size())];
    std::size_t end = start;
    while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) ||
                                 text[end] == '.' || text[end] == '-' || text[end] == '+'))
      ++end;
    return text.replace(start, end - start, values[pick(values.size())]);
  }

  std::mt19937_64 rng_;
};

// What a successful parse guarantees, whatever the text looked like.
void check_invariants(const spec::Scenario& s) {
  EXPECT_FALSE(s.name.empty());
  EXPECT_FALSE(s.materials.empty());
  EXPECT_FALSE(s.stages.empty());
  EXPECT_TRUE((s.domain_lo.array() < s.domain_hi.array()).all());
  EXPECT_GE(s.local_damping, 0.0);
  EXPECT_LT(s.local_damping, 1.0);
  auto known = [&](const std::string& name) {
    return std::any_of(s.materials.begin(), s.materials.end(),
                       [&](const spec::Material& m) { return m.name == name; });
  };
  for (const auto& m : s.materials) EXPECT_GE(m.density, 0.0);
  for (const auto& c : s.contacts) {
    EXPECT_TRUE(known(c.material_a) && known(c.material_b));
    EXPECT_NE(c.kn.has_value(), c.emod.has_value());
    EXPECT_GE(c.friction, 0.0);
    EXPECT_TRUE(c.damping_normal >= 0.0 && c.damping_normal <= 1.0);
  }
  for (const auto& w : s.walls) {
    EXPECT_TRUE(known(w.material));
    if (const auto* plane = std::get_if<spec::PlaneGeometry>(&w.geometry)) {
      EXPECT_NEAR(plane->normal.norm(), 1.0, 1e-12);
    }
  }
  for (const auto& st : s.stages)
    EXPECT_TRUE(st.steps || st.duration || st.solve_ratio || st.travel) << st.name;
}

TEST(ScenarioFuzz, MutationsParseOrThrowInputError) {
  constexpr int iterations = 3000;
  Mutator mutator(0x5eedba11a57ULL);
  int parsed = 0, rejected = 0;
  for (int i = 0; i < iterations; ++i) {
    std::string text = test::full_scenario;
    const int edits = 1 + i % 3;
    for (int e = 0; e < edits; ++e) text = mutator.mutate(text);
    try {
      check_invariants(parse_scenario(text, file_name));
      ++parsed;
    } catch (const InputError& err) {
      const std::string msg = err.what();
      EXPECT_FALSE(err.problem().empty()) << msg;
      EXPECT_EQ(msg.rfind(file_name, 0), 0u) << msg << "\n--- input ---\n" << text;
      ++rejected;
    } catch (const std::exception& err) {
      ADD_FAILURE() << "iteration " << i << ": " << err.what() << "\n--- input ---\n" << text;
    }
    if (HasFailure()) break;  // one reproducer is enough
  }
  // The mutations must exercise both outcomes, or the fuzzer tests nothing.
  EXPECT_GT(parsed, iterations / 50);
  EXPECT_GT(rejected, iterations / 2);
}

TEST(ScenarioFuzz, RandomOverridesParseOrThrowInputError) {
  static const std::vector<std::string> paths{
      "seed", "walls.top.motion.velocity", "stages.1.steps", "contacts.0", "materials.steel.density",
      "domain.lo", "walls.7.name", "stages.load.travel.wall", "particles.2.psd.1.size", "", "."};
  static const std::vector<std::string> values{"1", "-1", "[0,0,1]", "abc", "{type: fixed}", "",
                                               "[", "null", "true", "1e400"};
  std::mt19937_64 rng(7);
  int rejected = 0;
  for (int i = 0; i < 500; ++i) {
    const std::string ov = paths[rng() % paths.size()] + "=" + values[rng() % values.size()];
    try {
      parse_scenario(test::full_scenario, file_name, {ov});
    } catch (const InputError& err) {
      EXPECT_EQ(std::string(err.what()).rfind(file_name, 0), 0u) << err.what();
      ++rejected;
    } catch (const std::exception& err) {
      ADD_FAILURE() << ov << ": " << err.what();
    }
  }
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace ballast::io
