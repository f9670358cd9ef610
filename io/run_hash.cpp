#include "io/run_hash.hpp"

#include <cstdio>

namespace ballast::io {

std::uint64_t fnv1a(const std::string& text, std::uint64_t h) {
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string run_hash(const std::string& tag, const std::string& scenario_text,
                     const std::vector<std::string>& overrides, int ranks) {
  std::uint64_t h = fnv1a(tag + "\n");
  h = fnv1a(scenario_text, h);
  for (const auto& o : overrides) h = fnv1a("\n--set " + o, h);
  h = fnv1a("\nranks " + std::to_string(ranks), h);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace ballast::io
